// The texture module (src/texture/): MIP levels, bilinear lookups and wrap modes on known
// images, code decoding, the filters' choice of level (point, bilinear, trilinear, EWA), the
// pyramid's memory, the mappings, Perlin noise, and each procedural texture against its
// definition (pbrt-v4's textures.h).
#include "texture/texture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "texture/noise.h"

namespace pm {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

/// A w × h one-channel float image of `v` (row by row from the top).
TexelImage floats(int w, int h, std::vector<float> v, int channels = 1) {
    TexelImage t;
    t.format = TexelImage::Format::F32;
    t.width = w;
    t.height = h;
    t.channels = channels;
    t.f32 = std::move(v);
    return t;
}

ColorEncoding linear() {
    ColorEncoding e;
    e.kind = ColorEncoding::Kind::Linear;
    return e;
}

/// An n × n one-channel image of 0 and 1 texels in a checker (texel (0, 0) is 1).
MipMap checker(int n) {
    std::vector<float> v(size_t(n) * n);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) v[size_t(y) * n + x] = float((x + y + 1) % 2);
    return MipMap(floats(n, n, v), linear());
}

TEST(MipMap, LevelsAreBoxFilteredHalvings) {
    // 4 × 4 → 2 × 2 (means of the 2 × 2 blocks) → 1 × 1 (the mean).
    std::vector<float> v(16);
    for (int i = 0; i < 16; ++i) v[size_t(i)] = float(i);
    MipMap m(floats(4, 4, v), linear());
    ASSERT_EQ(m.levels(), 3);
    EXPECT_EQ(m.width(1), 2);
    EXPECT_EQ(m.height(2), 1);
    EXPECT_FLOAT_EQ(m.texel<float>(1, 0, 0, WrapMode::Clamp), (0 + 1 + 4 + 5) / 4.0f);
    EXPECT_FLOAT_EQ(m.texel<float>(1, 1, 1, WrapMode::Clamp), (10 + 11 + 14 + 15) / 4.0f);
    EXPECT_FLOAT_EQ(m.texel<float>(2, 0, 0, WrapMode::Clamp), 7.5f);
    // Odd sizes lose nothing: 3 × 1 ... a 5 × 2 image's 2 × 1 level weighs column 2 half into
    // each texel (texel 0 covers columns [0, 2.5)).
    MipMap odd(floats(5, 2, {1, 2, 3, 4, 5, 1, 2, 3, 4, 5}), linear());
    ASSERT_EQ(odd.levels(), 2);
    EXPECT_FLOAT_EQ(odd.texel<float>(1, 0, 0, WrapMode::Clamp), (1 + 2 + 0.5f * 3) / 2.5f);
    EXPECT_FLOAT_EQ(odd.texel<float>(1, 1, 0, WrapMode::Clamp), (0.5f * 3 + 4 + 5) / 2.5f);
    MipMap three(floats(3, 3, {1, 2, 3, 4, 5, 6, 7, 8, 9}), linear());
    EXPECT_FLOAT_EQ(three.texel<float>(1, 0, 0, WrapMode::Clamp), 5.0f);
}

TEST(MipMap, EightBitCodesAreDecodedAndLevelsKeepTheirPrecision) {
    TexelImage t;
    t.format = TexelImage::Format::U8;
    t.width = 2;
    t.height = 2;
    t.channels = 3;
    t.u8 = {0, 128, 255, 0, 128, 255, 0, 128, 255, 255, 255, 255};
    MipMap srgb(t, ColorEncoding{});  // sRGB by default
    const RGB c = srgb.texel<RGB>(0, 0, 0, WrapMode::Clamp);
    EXPECT_FLOAT_EQ(c.r, 0);
    EXPECT_NEAR(c.g, std::pow((128 / 255.0 + 0.055) / 1.055, 2.4), 1e-6);  // 0.2158605
    EXPECT_FLOAT_EQ(c.b, 1);
    ColorEncoding gamma;
    gamma.kind = ColorEncoding::Kind::Gamma;
    gamma.gamma = 2.2f;
    EXPECT_NEAR(MipMap(t, gamma).texel<RGB>(0, 0, 0, WrapMode::Clamp).g, std::pow(128 / 255.0, 2.2),
                1e-6);
    // The 1 × 1 level: the mean of the linear values, stored back as an 8-bit sRGB code (its
    // error at most half a code step of the curve there).
    const float mean = (3 * 0.2158605f + 1) / 4;
    EXPECT_NEAR(srgb.texel<RGB>(1, 0, 0, WrapMode::Clamp).g, mean, 0.003f);
    // Float reads the first channel; a grey image is grey in RGB.
    EXPECT_FLOAT_EQ(srgb.texel<float>(0, 1, 1, WrapMode::Clamp), 1);
    MipMap grey(floats(1, 1, {0.25f}), linear());
    EXPECT_EQ(grey.texel<RGB>(0, 0, 0, WrapMode::Clamp), RGB(0.25f));
}

TEST(MipMap, BilinearAndWrapModes) {
    // 2 × 1: texel centres at s = 1/4 and 3/4.
    MipMap m(floats(2, 1, {1, 3}), linear());
    EXPECT_FLOAT_EQ(m.bilerp<float>(0, Vec2(0.25f, 0.5f), WrapMode::Clamp), 1);
    EXPECT_FLOAT_EQ(m.bilerp<float>(0, Vec2(0.5f, 0.5f), WrapMode::Clamp), 2);
    EXPECT_FLOAT_EQ(m.bilerp<float>(0, Vec2(0.375f, 0.5f), WrapMode::Clamp), 1.5f);
    // At s = 0 the lookup is half texel −1, half texel 0: the other edge's texel (repeat),
    // texel 0 again (clamp), or black.
    EXPECT_FLOAT_EQ(m.bilerp<float>(0, Vec2(0, 0.5f), WrapMode::Repeat), 2);
    EXPECT_FLOAT_EQ(m.bilerp<float>(0, Vec2(0, 0.5f), WrapMode::Clamp), 1);
    EXPECT_FLOAT_EQ(m.bilerp<float>(0, Vec2(0, 0.5f), WrapMode::Black), 0.5f);
    // Repeat is periodic, far out too.
    EXPECT_FLOAT_EQ(m.bilerp<float>(0, Vec2(1000.375f, -7.5f), WrapMode::Repeat), 1.5f);
    EXPECT_FLOAT_EQ(m.bilerp<float>(0, Vec2(3.0f, 0.5f), WrapMode::Black), 0);
    EXPECT_FLOAT_EQ(m.texel<float>(0, -1, 0, WrapMode::Repeat), 3);
    EXPECT_FLOAT_EQ(m.texel<float>(0, 5, 0, WrapMode::Clamp), 3);
}

TEST(MipMap, FiltersPickTheLevelOfTheFootprint) {
    // An 8 × 8 checker of single texels: 1 or 0 at level 0, 0.5 on every coarser level.
    const MipMap m = checker(8);
    const Vec2 st(0.5f / 8, 0.5f / 8);  // the centre of texel (0, 0), a 1
    MipFilterOptions o;
    auto filter = [&](FilterFunction f, float level) {
        // A footprint of width 2^level level-0 texels: level = log2(width · 8).
        o.filter = f;
        const float width = std::exp2(level) / 8;
        return m.filter<float>(st, Vec2(width / 2, 0), Vec2(0, width / 2), o, WrapMode::Repeat);
    };
    EXPECT_FLOAT_EQ(filter(FilterFunction::Bilinear, -3), 1);    // finer than a texel
    EXPECT_FLOAT_EQ(filter(FilterFunction::Bilinear, 0.7f), 1);  // level ⌊0.7⌋ = 0
    EXPECT_FLOAT_EQ(filter(FilterFunction::Bilinear, 1.2f), 0.5f);
    EXPECT_FLOAT_EQ(filter(FilterFunction::Point, 0.7f), 1);
    // Trilinear blends levels 0 and 1 by the fraction: 1 · 0.75 + 0.5 · 0.25.
    EXPECT_FLOAT_EQ(filter(FilterFunction::Trilinear, 0.25f), 0.875f);
    EXPECT_FLOAT_EQ(filter(FilterFunction::Trilinear, 2.5f), 0.5f);
    // Wider than the image: the 1 × 1 level.
    EXPECT_FLOAT_EQ(filter(FilterFunction::Trilinear, 10), 0.5f);
    EXPECT_FLOAT_EQ(filter(FilterFunction::Ewa, 10), 0.5f);
}

TEST(MipMap, EwaFiltersAlongTheFootprintOnly) {
    // Vertical stripes: columns alternate 1, 0; constant down each column.
    const int n = 64;
    std::vector<float> v(size_t(n) * n);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) v[size_t(y) * n + x] = float((x + 1) % 2);
    MipMap m(floats(n, n, v), linear());
    MipFilterOptions o;
    o.filter = FilterFunction::Ewa;
    const Vec2 st(0.5f / n, 0.5f);  // on a column of 1
    // A footprint 8 texels long down the column and a tenth of a texel across: EWA keeps the
    // column (only the ellipse's widening by a texel reaches the neighbours, at weight
    // exp(−2 r²) − exp(−2) ≤ 0.34 of the centre's), where trilinear, by the longer axis,
    // blurs across to the mean.
    const Vec2 along(0, 8.0f / n), across(0.1f / n, 0);
    const float ewa = m.filter<float>(st, along, across, o, WrapMode::Repeat);
    EXPECT_GT(ewa, 0.6f);
    o.filter = FilterFunction::Trilinear;
    EXPECT_NEAR(m.filter<float>(st, along, across, o, WrapMode::Repeat), 0.5f, 1e-6f);
    // Across the stripes, EWA averages them: 4 columns of 1 among 8.
    o.filter = FilterFunction::Ewa;
    EXPECT_NEAR(m.filter<float>(st, Vec2(8.0f / n, 0), Vec2(0, 1.0f / n), o, WrapMode::Repeat),
                0.5f, 0.1f);
    // A constant image stays constant under any footprint.
    MipMap flat(floats(16, 16, std::vector<float>(256, 0.3f)), linear());
    EXPECT_NEAR(flat.filter<float>(Vec2(0.3f, 0.6f), Vec2(0.05f, 0.02f), Vec2(-0.01f, 0.03f), o,
                                   WrapMode::Repeat),
                0.3f, 1e-6f);
}

TEST(MipMap, ThePyramidTakesAtMostAThirdMore) {
    for (auto [w, h] : {std::pair{1000, 600}, {1024, 1024}, {999, 3}, {7, 513}}) {
        TexelImage t;
        t.format = TexelImage::Format::U8;
        t.width = w;
        t.height = h;
        t.channels = 3;
        t.u8.assign(size_t(w) * h * 3, 100);
        const double decoded = double(t.u8.size());
        MipMap m(t, ColorEncoding{});
        EXPECT_LE(double(m.bytes() - 256 * sizeof(float)), decoded * 4 / 3) << w << " x " << h;
    }
}

TEST(Mapping, UvSphericalCylindricalPlanar) {
    TextureContext ctx;
    ctx.uv = Vec2(0.25f, 0.5f);
    ctx.dudx = 0.01f;
    ctx.dvdy = 0.02f;
    TexCoord2D c = UVMapping{2, 3, 0.5f, -1}.map(ctx);
    EXPECT_FLOAT_EQ(c.st.x, 1);
    EXPECT_FLOAT_EQ(c.st.y, 0.5f);
    EXPECT_FLOAT_EQ(c.dsdx, 0.02f);
    EXPECT_FLOAT_EQ(c.dtdy, 0.06f);
    // Spherical: s = θ / π, t = φ / 2π about the texture space's origin (here shifted by 1 in
    // z: the world point (0, 1, 1) is (0, 1, 0) there, θ = π/2, φ = π/2).
    Affine3 shift;
    shift.m[2][3] = -1;
    ctx.p = Vec3(0, 1, 1);
    ctx.dpdx = Vec3(1e-3f, 0, 2e-3f);
    c = SphericalMapping{shift}.map(ctx);
    EXPECT_NEAR(c.st.x, 0.5f, 1e-6f);
    EXPECT_NEAR(c.st.y, 0.25f, 1e-6f);
    // Its derivatives against finite differences along the footprint ∂p/∂x.
    TextureContext moved = ctx;
    moved.p = ctx.p + ctx.dpdx;
    const TexCoord2D c2 = SphericalMapping{shift}.map(moved);
    EXPECT_NEAR(c.dsdx, c2.st.x - c.st.x, 2e-5f);
    EXPECT_NEAR(c.dtdx, c2.st.y - c.st.y, 2e-5f);
    // Cylindrical: s = (π + atan2(y, x)) / 2π, t = z.
    ctx.p = Vec3(-1, 0, 0.7f);
    c = CylindricalMapping{}.map(ctx);
    EXPECT_NEAR(c.st.x, 1.0f, 1e-6f);
    EXPECT_FLOAT_EQ(c.st.y, 0.7f);
    // Planar: s = ds + p · vs, t = dt + p · vt.
    ctx.p = Vec3(1, 2, 3);
    c = PlanarMapping{Affine3{}, Vec3(1, 0, 0), Vec3(0, 0, 0.5f), 0.25f, 1}.map(ctx);
    EXPECT_FLOAT_EQ(c.st.x, 1.25f);
    EXPECT_FLOAT_EQ(c.st.y, 2.5f);
    EXPECT_FLOAT_EQ(c.dsdx, 1e-3f);
    EXPECT_FLOAT_EQ(c.dtdx, 1e-3f);
}

TEST(Noise, PerlinAsPbrtV4) {
    // Zero on the lattice; values elsewhere from the definition (pbrt-v4's Noise: Perlin's
    // permutation, its gradient choice, the quintic fade), evaluated independently in double.
    EXPECT_EQ(perlinNoise(3, 7, -2), 0);
    EXPECT_NEAR(perlinNoise(0.5f, 0.5f, 0.5f), -0.125f, 1e-6f);
    EXPECT_NEAR(perlinNoise(1.25f, 2.5f, 0.75f), 0.47278166f, 1e-5f);
    EXPECT_NEAR(perlinNoise(-3.3f, 7.1f), 0.13109607f, 1e-5f);
    EXPECT_NEAR(perlinNoise(0.3f, 0.7f, 0.2f), -0.05700725f, 1e-5f);
    // fbm with a footprint that resolves no octave is 0; one octave is the noise itself.
    const Vec3 p(1.25f, 2.5f, 0.75f);
    EXPECT_EQ(fbm(p, Vec3(10, 0, 0), Vec3(0, 10, 0), 0.5f, 8), 0);
    // −1 − log2(len²)/2 = 1 exactly for |∂p| = 1/4: one whole octave, the next faded out.
    EXPECT_NEAR(fbm(p, Vec3(0.25f, 0, 0), Vec3(0, 0.25f, 0), 0.5f, 8), 0.47278166f, 1e-5f);
}

/// Evaluates a texture of one type through a set holding it (and what it refers to).
struct Eval {
    TextureSet set;
    template <class T>
    auto operator()(const T& texture, const TextureContext& ctx) {
        const int i = set.add(texture);
        if constexpr (std::is_same_v<decltype(texture.evaluate(ctx, set)), float>)
            return set.evaluate(FloatParam(0, i), ctx);
        else
            return set.evaluate(RGBParam(RGB(0), i), ctx);
    }
};

TextureContext atUv(float u, float v) {
    TextureContext c;
    c.uv = Vec2(u, v);
    return c;
}

TEST(ProceduralTextures, CheckerboardAsItsDefinition) {
    Eval eval;
    CheckerboardTexture<float> c;
    c.mapping = UVMapping{4, 4, 0, 0};
    c.tex1 = 0.1f;
    c.tex2 = 0.9f;
    // Point lookups: tex1 where ⌊s⌋ + ⌊t⌋ is even.
    EXPECT_FLOAT_EQ(eval(c, atUv(0.1f, 0.1f)), 0.1f);
    EXPECT_FLOAT_EQ(eval(c, atUv(0.3f, 0.1f)), 0.9f);
    EXPECT_FLOAT_EQ(eval(c, atUv(0.3f, 0.3f)), 0.1f);
    EXPECT_FLOAT_EQ(eval(c, atUv(-0.1f, 0.1f)), 0.9f);
    // Filtered: the 1-D checker ±1 under a triangle filter of radius 1.5 |∂s/∂x| (pbrt-v4),
    // here by quadrature; the weight of tex2 is (1 − c̄(s) c̄(t)) / 2.
    auto filtered = [](float x, float r) {
        double sum = 0;
        const int n = 20000;
        for (int i = 0; i < n; ++i) {
            const double t = -r + (i + 0.5) * 2 * r / n;
            sum += (std::fmod(std::floor(x + t), 2.0) == 0 ? 1 : -1) * (r - std::abs(t)) / (r * r);
        }
        return sum * 2 * r / n;
    };
    for (auto [s, t] : {std::pair{0.95f, 0.5f}, {1.1f, 0.4f}, {0.9f, 1.05f}}) {
        TextureContext ctx = atUv(s / 4, t / 4);
        ctx.dudx = 0.2f / 4;  // ∂s/∂x = 0.2: radius 0.3 in s
        ctx.dvdy = 0.1f / 4;  // radius 0.15 in t
        const double w = 0.5 - filtered(s, 0.3f) * filtered(t, 0.15f) / 2;
        EXPECT_NEAR(eval(c, ctx), 0.1 * (1 - w) + 0.9 * w, 1e-4) << s << ", " << t;
    }
    // 3-D: by ⌊x⌋ + ⌊y⌋ + ⌊z⌋ of the point.
    CheckerboardTexture<RGB> c3;
    c3.mapping3D = Mapping3D{};
    c3.tex1 = RGB(1, 0, 0);
    c3.tex2 = RGB(0, 0, 1);
    TextureContext p;
    p.p = Vec3(0.5f, 1.5f, 1.5f);
    EXPECT_EQ(eval(c3, p), RGB(1, 0, 0));
    p.p = Vec3(0.5f, 1.5f, -1.5f);  // 0 + 1 − 2: odd
    EXPECT_EQ(eval(c3, p), RGB(0, 0, 1));
}

TEST(ProceduralTextures, DotsScaleMixDirectionMixBilerp) {
    Eval eval;
    // Dots: (sCell, tCell) = (0, 1) has a dot (noise at its centre > 0), (0, 0) has none.
    DotsTexture<float> dots{UVMapping{}, 1.0f, 0.0f};
    EXPECT_FLOAT_EQ(eval(dots, atUv(0, 1)), 1);
    EXPECT_FLOAT_EQ(eval(dots, atUv(0, 0)), 0);
    EXPECT_FLOAT_EQ(eval(dots, atUv(0.45f, 1.45f)), 0);  // the cell's corner: outside its dot
    // scale: tex · scale, both may be textures.
    const int half = eval.set.add(FloatTexture(MixTexture<float>{0.25f, 0.75f, 0.5f}));
    EXPECT_EQ(eval(ScaleTexture<RGB>{RGB(0.2f, 0.4f, 0.8f), FloatParam(0, half)}, atUv(0, 0)),
              RGB(0.1f, 0.2f, 0.4f));
    // mix: (1 − a) tex1 + a tex2.
    EXPECT_FLOAT_EQ(eval(MixTexture<float>{1.0f, 3.0f, 0.25f}, atUv(0, 0)), 1.5f);
    // directionmix: |n · dir| of tex1.
    TextureContext tilted;
    tilted.n = normalize(Vec3(0, 1, 1));
    EXPECT_NEAR(eval(DirectionMixTexture<float>{1.0f, 0.0f, Vec3(0, 1, 0)}, tilted),
                std::sqrt(0.5f), 1e-6f);
    // bilerp: the corners' bilinear blend.
    // v00 = 0, v01 = 1, v10 = 2, v11 = 3 at (s, t) = (0.5, 0.25):
    // 2 · 0.5 · 0.75 + 1 · 0.5 · 0.25 + 3 · 0.5 · 0.25.
    EXPECT_FLOAT_EQ(eval(BilerpTexture<float>{UVMapping{}, 0, 1, 2, 3}, atUv(0.5f, 0.25f)), 1.25f);
}

TEST(ImageTextures, TopOfTheImageIsVOneScaleAndInvert) {
    // Red top row, blue bottom row: v = 1 is the top (pbrt-v4 flips t for images).
    TexelImage t = floats(1, 2, {1, 0, 0, 0, 0, 1}, 3);
    auto image = std::make_shared<const MipMap>(t, linear());
    Eval eval;
    ImageTexture<RGB> tex;
    tex.image = image;
    EXPECT_EQ(eval(tex, atUv(0.5f, 0.75f)), RGB(1, 0, 0));
    EXPECT_EQ(eval(tex, atUv(0.5f, 0.25f)), RGB(0, 0, 1));
    tex.scale = 0.5f;
    tex.invert = true;
    EXPECT_EQ(eval(tex, atUv(0.5f, 0.75f)), RGB(0.5f, 1, 1));  // 1 − 0.5 · (1, 0, 0)
    ImageTexture<float> f;
    f.image = image;
    f.scale = 3;
    f.invert = true;
    EXPECT_FLOAT_EQ(eval(f, atUv(0.5f, 0.75f)), 0);  // max(0, 1 − 3)
    // Two textures of one image count it once.
    EXPECT_EQ(eval.set.imageBytes(), image->bytes());
}

}  // namespace
}  // namespace pm
