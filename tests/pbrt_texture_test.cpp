// pbrt-v4 image textures: PNG, TGA and HDR files written here with known pixels, each texel
// decoded by the texture's encoding (sRGB, linear, gamma), scale and invert as pbrt-v4
// applies them, float textures reading the first channel, and unreadable images as errors at
// their place.
#include <gtest/gtest.h>
#include <stb/stb_image_write.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "expect_error.h"
#include "io/pbrt/pbrt_scene.h"
#include "temp_dir.h"

namespace pm {
namespace {

namespace fs = std::filesystem;

/// 8-bit codes of a 2 × 2 RGB image: the primaries, a mid grey and a mixed colour.
const std::vector<unsigned char> kCodes = {255, 0, 0, 0, 255, 0, 128, 128, 128, 10, 200, 60};

double srgbToLinear(double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

/// Per channel: the mean over the four pixels of f(code / 255).
template <typename F>
RGB meanOf(F f) {
    double sum[3] = {0, 0, 0};
    for (size_t i = 0; i < kCodes.size(); ++i) sum[i % 3] += f(kCodes[i] / 255.0);
    return RGB(float(sum[0] / 4), float(sum[1] / 4), float(sum[2] / 4));
}

/// f(code / 255) of texel i (0 … 3, row by row from the top left) per channel.
template <typename F>
RGB texelOf(int i, F f) {
    return RGB(float(f(kCodes[3 * i] / 255.0)), float(f(kCodes[3 * i + 1] / 255.0)),
               float(f(kCodes[3 * i + 2] / 255.0)));
}

/// Where texel i's centre is in (u, v): images start at the top, v at the bottom.
TextureContext atTexel(int i) {
    TextureContext c;
    c.uv = Vec2((i % 2 + 0.5f) / 2, 1 - (i / 2 + 0.5f) / 2);
    return c;
}

class PbrtImageTexture : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = pm::test::freshTestDirectory("pm-pbrt-tex");
        ASSERT_TRUE(stbi_write_png((dir_ / "tex.png").c_str(), 2, 2, 3, kCodes.data(), 6));
        ASSERT_TRUE(stbi_write_tga((dir_ / "tex.tga").c_str(), 2, 2, 3, kCodes.data()));
    }
    void TearDown() override { fs::remove_all(dir_); }

    /// The scene's sphere material under a texture of `params` (line 3 of t.pbrt).
    SceneDescription parse(const std::string& params, const std::string& materialParam,
                           std::vector<std::string>* warnings = nullptr) {
        std::string text =
            "WorldBegin\nLightSource \"point\"\n"
            "Texture \"t\" " +
            params + "\nMaterial \"conductor\" " + materialParam + "\nShape \"sphere\"\n";
        return parsePbrtScene(text, "t.pbrt", dir_, warnings, false);
    }
    /// The texture's value at the centre of texel i as the conductor's reflectance.
    RGB reflectance(const std::string& params, int i = 0,
                    std::vector<std::string>* warnings = nullptr) {
        SceneDescription d =
            parse("\"spectrum\" \"imagemap\" " + params, "\"texture reflectance\" \"t\"", warnings);
        const RGBParam& p =
            *std::get<ConductorModel>(d.materials.at(size_t(d.spheres.at(0).material)).model)
                 .reflectance;
        EXPECT_FALSE(p.isConstant());
        return d.textures.evaluate(p, atTexel(i));
    }
    std::string errorOf(const std::string& params) {
        return test::errorMessage([&] { reflectance(params); });
    }

    fs::path dir_;
};

void expectNear(RGB a, RGB b, float tol) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], tol) << "channel " << c;
}

TEST_F(PbrtImageTexture, PngTexelsAreDecodedFromSrgb) {
    std::vector<std::string> w;
    // pbrt-v4's default for .png is sRGB; every texel where it is, no warning.
    for (int i = 0; i < 4; ++i)
        expectNear(reflectance("\"string filename\" \"tex.png\"", i, &w), texelOf(i, srgbToLinear),
                   1e-6f);
    EXPECT_TRUE(w.empty()) << w[0];
}

TEST_F(PbrtImageTexture, LinearAndGammaEncodings) {
    for (int i = 0; i < 4; ++i) {
        expectNear(reflectance("\"string filename\" \"tex.png\" \"string encoding\" \"linear\"", i),
                   texelOf(i, [](double c) { return c; }), 1e-6f);
        expectNear(
            reflectance("\"string filename\" \"tex.png\" \"string encoding\" \"gamma 2.2\"", i),
            texelOf(i, [](double c) { return std::pow(c, 2.2); }), 1e-6f);
    }
}

TEST_F(PbrtImageTexture, OtherFormatsThanPngAreDecodedFromSrgbAsPbrtV4Does) {
    // pbrt-v4's textures default to "linear" for files other than PNG, but its Image::Read
    // decodes every 8-bit format but PNG from sRGB whatever it is asked: a TGA is sRGB.
    std::vector<std::string> w;
    for (int i = 0; i < 4; ++i) {
        expectNear(reflectance("\"string filename\" \"tex.tga\"", i, &w), texelOf(i, srgbToLinear),
                   1e-6f);
        expectNear(
            reflectance("\"string filename\" \"tex.tga\" \"string encoding\" \"sRGB\"", i, &w),
            texelOf(i, srgbToLinear), 1e-6f);
    }
    EXPECT_TRUE(w.empty()) << w[0];
    // An encoding it would ignore is ignored with a warning at its place.
    expectNear(reflectance("\"string filename\" \"tex.tga\" \"string encoding\" \"linear\"", 1, &w),
               texelOf(1, srgbToLinear), 1e-6f);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("t.pbrt:3:"), std::string::npos) << w[0];
    EXPECT_NE(w[0].find("\"encoding\" of \"tex.tga\""), std::string::npos) << w[0];
}

TEST_F(PbrtImageTexture, ScaleAndInvertPerTexel) {
    // pbrt-v4: v = scale · texel, inverted as max(0, 1 − v).
    for (int i = 0; i < 4; ++i) {
        expectNear(reflectance("\"string filename\" \"tex.png\" \"float scale\" 0.5", i),
                   texelOf(i, [](double c) { return 0.5 * srgbToLinear(c); }), 1e-6f);
        expectNear(reflectance(
                       "\"string filename\" \"tex.png\" \"float scale\" 2 \"bool invert\" true", i),
                   texelOf(i, [](double c) { return std::max(0.0, 1 - 2 * srgbToLinear(c)); }),
                   1e-6f);
    }
}

TEST_F(PbrtImageTexture, FloatTexturesReadTheFirstChannel) {
    // A float image texture: pbrt-v4 reads channel 0 (red) of an RGB image.
    SceneDescription d = parse(
        "\"float\" \"imagemap\" \"string filename\" \"tex.png\" \"string encoding\" \"linear\"",
        "\"rgb reflectance\" [1 1 1] \"texture roughness\" \"t\" \"bool remaproughness\" false");
    const Material& m = d.materials.at(size_t(d.spheres.at(0).material));
    const Roughness& r = std::get<ConductorModel>(m.model).roughness;
    EXPECT_EQ(r.u, FloatParam(0, 0));  // the texture, α = red, not remapped
    EXPECT_EQ(r.v, FloatParam(0, 0));
    EXPECT_FALSE(r.remap);
    ASSERT_EQ(d.textures.floatCount(), 1u);
    for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(d.textures.evaluate(FloatParam(0, 0), atTexel(i)), kCodes[3 * i] / 255.0f,
                    1e-6f);
}

TEST_F(PbrtImageTexture, HdrIsLinear) {
    // Powers of two, exact in RGBE. The encoding applies to 8- and 16-bit codes only, as in
    // pbrt-v4.
    const float px[6] = {0.25f, 0.5f, 0.125f, 0.5f, 0.25f, 0.0625f};
    ASSERT_TRUE(stbi_write_hdr((dir_ / "sky.hdr").c_str(), 2, 1, 3, px));
    SceneDescription d = parse(
        "\"spectrum\" \"imagemap\" \"string filename\" \"sky.hdr\" "
        "\"string encoding\" \"sRGB\"",
        "\"texture reflectance\" \"t\"");
    TextureContext c;
    c.uv = Vec2(0.25f, 0.5f);
    expectNear(d.textures.evaluate(RGBParam(RGB(0), 0), c), RGB(0.25f, 0.5f, 0.125f), 1e-6f);
    c.uv = Vec2(0.75f, 0.5f);
    expectNear(d.textures.evaluate(RGBParam(RGB(0), 0), c), RGB(0.5f, 0.25f, 0.0625f), 1e-6f);
}

TEST_F(PbrtImageTexture, EnvironmentMapPngIsAnImage) {
    // Looked up by texel (tests/environment_light_test.cpp): +z is the square's centre, the
    // pixel (1, 1) of 2 × 2, decoded from sRGB.
    std::string text =
        "WorldBegin\nLightSource \"infinite\" \"string filename\" \"tex.png\"\n"
        "Shape \"sphere\"\n";
    std::vector<std::string> w;
    SceneDescription d = parsePbrtScene(text, "t.pbrt", dir_, &w, false);
    ASSERT_EQ(d.lights.size(), 1u);
    expectNear(d.lights[0].emittedRadiance({0, 0, 1}, {0, 0, 1}),
               RGB(float(srgbToLinear(10 / 255.0)), float(srgbToLinear(200 / 255.0)),
                   float(srgbToLinear(60 / 255.0))),
               1e-6f);
    EXPECT_TRUE(w.empty());
}

TEST_F(PbrtImageTexture, UnreadableImagesAreErrorsAtTheTexture) {
    // Truncated: the header and half of the data.
    auto size = fs::file_size(dir_ / "tex.png");
    fs::copy_file(dir_ / "tex.png", dir_ / "cut.png");
    fs::resize_file(dir_ / "cut.png", size / 2);
    std::string cut = errorOf("\"string filename\" \"cut.png\"");
    EXPECT_EQ(cut.rfind("t.pbrt:3:35: image texture \"cut.png\": " + (dir_ / "cut.png").string() +
                            ": cannot read the image: ",
                        0),
              0u)
        << cut;
    EXPECT_EQ(errorOf("\"string filename\" \"none.png\""),
              "t.pbrt:3:35: image texture \"none.png\": " + (dir_ / "none.png").string() +
                  ": no such file");
    // Not an image at all, and a missing .exr: at the file name, with the image's name.
    std::ofstream(dir_ / "text.jpg") << "not a JPEG";
    EXPECT_NE(errorOf("\"string filename\" \"text.jpg\"").find("cannot read the image"),
              std::string::npos);
    std::string exr = errorOf("\"string filename\" \"none.exr\"");
    EXPECT_EQ(
        exr.rfind("t.pbrt:3:35: image texture \"none.exr\": " + (dir_ / "none.exr").string(), 0),
        0u)
        << exr;
    EXPECT_EQ(errorOf("\"string filename\" \"tex.png\" \"string encoding\" \"gamma x\""),
              "t.pbrt:3:63: encoding \"gamma x\": the gamma must be a number > 0");
    EXPECT_EQ(errorOf("\"string filename\" \"tex.png\" \"string encoding\" \"bt709\""),
              "t.pbrt:3:63: unknown encoding \"bt709\" (expected \"linear\", \"sRGB\" or \"gamma "
              "<value>\")");
    EXPECT_EQ(errorOf(""), "t.pbrt:3:1: imagemap texture \"t\" needs \"string filename\"");
    EXPECT_EQ(errorOf("\"string filename\" \"tex.png\" \"string wrap\" \"mirror\""),
              "t.pbrt:3:63: unknown wrap mode \"mirror\" (expected \"repeat\", \"black\", "
              "\"clamp\" or \"octahedralsphere\")");
    EXPECT_EQ(errorOf("\"string filename\" \"tex.png\" \"string filter\" \"gauss\""),
              "t.pbrt:3:63: unknown filter \"gauss\" (expected \"point\", \"bilinear\", "
              "\"trilinear\" or \"ewa\")");
}

}  // namespace
}  // namespace pm
