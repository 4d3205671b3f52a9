// Area lights with an image (src/scene/emission_image.h, Light::meshArea with an image, pbrt's
// area light "filename"): the radiance as pbrt-v4 looks it up, the power π ∫L dA, photons
// leaving in proportion to the radiance (their powers adding up region by region), direct
// light by area sampling against a quadrature, the same on a sphere, and the pbrt reader.
#include "scene/emission_image.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "io/image_io.h"
#include "io/pbrt/pbrt_scene.h"
#include "scene/light.h"
#include "temp_dir.h"

namespace pm {
namespace {

namespace fs = std::filesystem;

/// The unit square z = 0 facing +z, uv (0, 0) at the origin, u along x, v along y.
TriangleMesh square() {
    TriangleMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    return m;
}

/// 32 × 32: a dim gradient and a bright block in the top-left quarter of the image (v > 0.5,
/// u < 0.5 on the surface: pbrt's v runs up, the image's rows down).
std::shared_ptr<const Image> testImage() {
    auto image = std::make_shared<Image>(32, 32);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) image->at(x, y) = RGB(0.1f + 0.02f * x, 0.2f, 0.05f * y / 32);
    for (int y = 4; y < 12; ++y)
        for (int x = 4; x < 12; ++x) image->at(x, y) = RGB(5, 4, 3);
    return image;
}

/// ∫ L dA over the region [u0, u1] × [v0, v1] of the unit square, midpoint rule on 400².
RGB integral(const EmissionImage& e, float u0, float u1, float v0, float v1) {
    const int n = 400;
    double sum[3] = {0, 0, 0};
    const double du = (u1 - u0) / n, dv = (v1 - v0) / n;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const RGB L = e.radiance({float(u0 + (i + 0.5) * du), float(v0 + (j + 0.5) * dv)});
            for (int c = 0; c < 3; ++c) sum[c] += L[c] * du * dv;
        }
    return RGB(float(sum[0]), float(sum[1]), float(sum[2]));
}

struct Estimate {
    double mean, sigma;  ///< the sample mean and its standard error
};

/// The green irradiance at x (normal n) by n light samples of `light`: mean of max(0, ω·n) L / p.
Estimate irradianceBySampling(const Light& light, Vec3 x, Vec3 n, int samples, uint64_t seed) {
    Rng rng(seed, seed + 1);
    double sum = 0, sum2 = 0;
    for (int i = 0; i < samples; ++i) {
        LightSample ls;
        double v = 0;
        if (light.sampleLi(x, rng.uniform(), rng.uniform(), ls))
            v = std::max(0.0f, dot(ls.wi, n)) * ls.radiance.g;
        sum += v;
        sum2 += v * v;
    }
    const double mean = sum / samples;
    return {mean, std::sqrt((sum2 / samples - mean * mean) / samples)};
}

TEST(EmissionImage, RadianceIsPbrtsBilinearLookup) {
    auto image = std::make_shared<Image>(2, 2);
    image->at(0, 0) = RGB(1, 0, 0);  // top left
    image->at(1, 0) = RGB(0, 1, 0);
    image->at(0, 1) = RGB(0, 0, 1);   // bottom left
    image->at(1, 1) = RGB(-1, 0, 0);  // negative: counts as 0 where it dominates
    const EmissionImage e(image, RGB(2), {});
    EXPECT_EQ(e.radiance({0.25f, 0.75f}), RGB(2, 0, 0));  // the top-left texel's centre
    EXPECT_EQ(e.radiance({0.1f, 0.1f}), RGB(0, 0, 2));    // bottom left, clamped border
    const RGB mid = e.radiance({0.5f, 0.5f});
    EXPECT_NEAR(mid.r, 0.0f, 1e-6f);  // (1 − 1) / 4
    EXPECT_NEAR(mid.g, 0.5f, 1e-6f);
    EXPECT_NEAR(mid.b, 0.5f, 1e-6f);
    EXPECT_EQ(e.radiance({0.9f, 0.1f}), RGB(0, 0, 0));
}

TEST(EmissionImage, PowerIsPiTimesTheIntegral) {
    const TriangleMesh m = square();
    const Light light = Light::meshArea(m, RGB(3), false, testImage());
    ASSERT_NE(light.emissionImage(), nullptr);
    // ∫ over [0, 1]² of a bilinear image with clamped borders is the mean of its texels.
    RGB mean;
    const std::shared_ptr<const Image> image = testImage();
    for (const RGB& p : image->pixels) mean += p;
    mean = mean / 1024.0f * 3.0f;
    // The cells' midpoint rule (≈ 1 cell per texel): the block's edges cut cells, ~0.3%.
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(light.power()[c], kPi * mean[c], 5e-3f * kPi * mean[c]);
    // Two-sided: twice.
    const Light both = Light::meshArea(m, RGB(3), true, testImage());
    EXPECT_NEAR(both.power().g, 2 * light.power().g, 1e-5f * light.power().g);
}

TEST(EmissionImage, PhotonsLeaveInProportionToTheRadiance) {
    const Light light = Light::meshArea(square(), RGB(1), false, testImage());
    const EmissionImage& e = *light.emissionImage();
    // Each photon carries w Φ / n_e; the sum of w over a region is n ∫_region L dA / ∫ L dA
    // per channel. 4 × 4 regions; σ of a region's sum from the samples' spread.
    const int n = 200000, k = 4;
    std::vector<double> sum(k * k * 3, 0), sum2(k * k * 3, 0);
    double total2 = 0;  // Σ t², t a photon's power over Φ / n_e summed over channels
    const RGB phi = light.power();
    Rng rng(23, 24);
    for (int i = 0; i < n; ++i) {
        const EmittedPhoton p =
            light.emit(rng.uniform(), rng.uniform(), rng.uniform(), rng.uniform());
        ASSERT_NEAR(p.origin.z, 0.0f, 1e-6f);
        ASSERT_GT(p.direction.z, 0.0f);
        const int region =
            std::min(k - 1, int(p.origin.x * k)) + k * std::min(k - 1, int(p.origin.y * k));
        for (int c = 0; c < 3; ++c) {
            sum[size_t(region * 3 + c)] += p.weight[c];
            sum2[size_t(region * 3 + c)] += double(p.weight[c]) * p.weight[c];
        }
        const double t =
            (double(p.weight.r) * phi.r + double(p.weight.g) * phi.g + double(p.weight.b) * phi.b) /
            (double(phi.r) + phi.g + phi.b);
        total2 += t * t;
    }
    const RGB total = integral(e, 0, 1, 0, 1);
    for (int r = 0; r < k * k; ++r) {
        const float u0 = float(r % k) / k, v0 = float(r / k) / k;
        const RGB part = integral(e, u0, u0 + 1.0f / k, v0, v0 + 1.0f / k);
        for (int c = 0; c < 3; ++c) {
            const double s = sum[size_t(r * 3 + c)], s2 = sum2[size_t(r * 3 + c)];
            const double sigma = std::sqrt(std::max(0.0, s2 - s * s / n));
            EXPECT_NEAR(s, n * part[c] / total[c], 4 * sigma + 1e-3 * n * part[c] / total[c])
                << "region " << r << " channel " << c;
        }
    }
    // Nearly equal powers: the cells follow the channel mean, so a photon's power summed over
    // the channels, t, is 1 but where a cell straddles the block's sharp edge (there t runs
    // from 0.1 to 9). E[t²] − 1 is the variance the uneven powers add to an estimate: 2.1% on
    // this image; equal powers would make it 0, sampling by area alone 410% (the image's
    // E[L̄²]/E[L̄]² − 1).
    EXPECT_LT(total2 / n, 1.05);
}

TEST(EmissionImage, DirectLightByAreaSamplingMatchesQuadrature) {
    const Light light = Light::meshArea(square(), RGB(1), false, testImage());
    const Vec3 x(0.3f, 0.6f, 0.8f);
    // E = ∫ L cos θ_x cos θ_l / d² dA over the square, on a 400² grid (an upward normal at x
    // sees the light's underside: take the downward normal).
    const int g = 400;
    double quad = 0;
    for (int i = 0; i < g; ++i)
        for (int j = 0; j < g; ++j) {
            const Vec3 p((i + 0.5f) / g, (j + 0.5f) / g, 0);
            const Vec3 d = p - x;
            const float d2 = lengthSquared(d), cosX = -d.z / std::sqrt(d2), cosL = cosX;
            quad += light.emissionImage()->radiance({p.x, p.y}).g * cosX * cosL / d2 / (g * g);
        }
    const Estimate e = irradianceBySampling(light, x, Vec3(0, 0, -1), 100000, 25);
    EXPECT_NEAR(e.mean, quad, 4 * e.sigma + 1e-4 * quad);
}

/// A sphere of radius 0.5 at (1, 2, 3) whose axes are turned (its pole along world x).
Sphere turnedSphere() {
    Sphere s;
    s.center = Vec3(1, 2, 3);
    s.radius = 0.5f;
    s.axes = {Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 0, 0)};
    return s;
}

/// The point of `s` at (u, cos θ) in its axes, its outward normal n and its radiance.
struct SphereSpot {
    Vec3 p, n;
    RGB L;
};
SphereSpot sphereSpot(const Sphere& s, const EmissionImage& e, double u, double z) {
    const double r = std::sqrt(std::max(0.0, 1 - z * z)), phi = 2 * std::numbers::pi * u;
    const Vec3 local(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
    const Vec3 n = s.axes[0] * local.x + s.axes[1] * local.y + s.axes[2] * local.z;
    return {s.center + n * s.radius, n, e.radiance(sphereUv(local, s.radius).uv)};
}

/// ∫ L dA over u ∈ [u0, u1], cos θ ∈ [z0, z1] of the sphere (dA = 2π r² du dz), midpoint rule
/// on 400².
RGB sphereIntegral(const Sphere& s, const EmissionImage& e, double u0, double u1, double z0,
                   double z1) {
    const int n = 400;
    const double du = (u1 - u0) / n, dz = (z1 - z0) / n;
    const double dA = 2 * std::numbers::pi * s.radius * s.radius * du * dz;
    double sum[3] = {0, 0, 0};
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const RGB L = sphereSpot(s, e, u0 + (i + 0.5) * du, z0 + (j + 0.5) * dz).L;
            for (int c = 0; c < 3; ++c) sum[c] += L[c] * dA;
        }
    return RGB(float(sum[0]), float(sum[1]), float(sum[2]));
}

TEST(EmissionImage, OnASphereThePowerIsPiTimesTheIntegral) {
    const Sphere s = turnedSphere();
    const Light light = Light::sphereArea(s, RGB(3), testImage());
    ASSERT_NE(light.emissionImage(), nullptr);
    const RGB integral = sphereIntegral(s, *light.emissionImage(), 0, 1, -1, 1);
    // The cells' midpoint rule (about two cells per texel along each axis): ~0.3% at the
    // block's edges.
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(light.power()[c], kPi * integral[c], 5e-3f * kPi * integral[c]);
    // Radiance at the sphere's own texture coordinates: the bright block's texel (8, 8), at
    // u = 8.5 / 32 and v = 1 − 8.5 / 32, is 3 × (5, 4, 3).
    EXPECT_EQ(light.emittedRadiance(Vec3(1, 0, 0), Vec3(1, 0, 0), Vec2(8.5f / 32, 23.5f / 32)),
              RGB(15, 12, 9));
}

TEST(EmissionImage, OnASpherePhotonsLeaveInProportionToTheRadiance) {
    const Sphere s = turnedSphere();
    const Light light = Light::sphereArea(s, RGB(1), testImage());
    const EmissionImage& e = *light.emissionImage();
    // As for the square: the sum of w over a region of 4 × 4 in (u, cos θ) is
    // n ∫_region L dA / ∫ L dA per channel, within 4σ of the samples' spread.
    const int n = 200000, k = 4;
    std::vector<double> sum(k * k * 3, 0), sum2(k * k * 3, 0);
    Rng rng(27, 28);
    for (int i = 0; i < n; ++i) {
        const EmittedPhoton p =
            light.emit(rng.uniform(), rng.uniform(), rng.uniform(), rng.uniform());
        const Vec3 n0 = (p.origin - s.center) / s.radius;
        ASSERT_NEAR(length(n0), 1.0f, 1e-4f);
        ASSERT_GT(dot(p.direction, n0), 0.0f);  // outward
        const Vec3 local(dot(n0, s.axes[0]), dot(n0, s.axes[1]), dot(n0, s.axes[2]));
        const float u = sphereUv(local, s.radius).uv.x;
        const int region =
            std::min(k - 1, int(u * k)) + k * std::clamp(int((local.z + 1) / 2 * k), 0, k - 1);
        for (int c = 0; c < 3; ++c) {
            sum[size_t(region * 3 + c)] += p.weight[c];
            sum2[size_t(region * 3 + c)] += double(p.weight[c]) * p.weight[c];
        }
    }
    const RGB total = sphereIntegral(s, e, 0, 1, -1, 1);
    for (int r = 0; r < k * k; ++r) {
        const double u0 = double(r % k) / k, z0 = -1 + 2.0 * (r / k) / k;
        const RGB part = sphereIntegral(s, e, u0, u0 + 1.0 / k, z0, z0 + 2.0 / k);
        for (int c = 0; c < 3; ++c) {
            const double sm = sum[size_t(r * 3 + c)], s2 = sum2[size_t(r * 3 + c)];
            const double sigma = std::sqrt(std::max(0.0, s2 - sm * sm / n));
            EXPECT_NEAR(sm, n * part[c] / total[c], 4 * sigma + 1e-3 * n * part[c] / total[c])
                << "region " << r << " channel " << c;
        }
    }
}

TEST(EmissionImage, OnASphereDirectLightMatchesQuadrature) {
    const Sphere s = turnedSphere();
    const Light light = Light::sphereArea(s, RGB(1), testImage());
    // A point 0.3 from the surface, its normal toward the centre: E = ∫ L cos θ_x cos θ_l / d²
    // dA over the part of the sphere it sees (cos θ_l > 0), by quadrature on 800².
    const Vec3 x = s.center + normalize(Vec3(0.3f, -0.8f, 0.5f)) * 0.8f;
    const Vec3 nx = normalize(s.center - x);
    const int g = 800;
    double quad = 0;
    for (int i = 0; i < g; ++i)
        for (int j = 0; j < g; ++j) {
            const SphereSpot sp =
                sphereSpot(s, *light.emissionImage(), (i + 0.5) / g, -1 + 2 * (j + 0.5) / g);
            const Vec3 d = sp.p - x;
            const double d2 = lengthSquared(d), dist = std::sqrt(d2);
            const double cosL = -dot(d, sp.n) / dist, cosX = dot(d, nx) / dist;
            if (cosL <= 0 || cosX <= 0) continue;
            quad += sp.L.g * cosX * cosL / d2 * (4 * std::numbers::pi * s.radius * s.radius) /
                    (double(g) * g);
        }
    const Estimate e = irradianceBySampling(light, x, nx, 200000, 29);
    EXPECT_NEAR(e.mean, quad, 4 * e.sigma + 2e-3 * quad);
}

class PbrtAreaLightImage : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = test::freshTestDirectory("pm-area-image");
        Image image(4, 2);
        for (int x = 0; x < 4; ++x) image.at(x, 0) = RGB(float(x + 1));
        writeImage(dir_ / "lamp.pfm", image);
    }
    void TearDown() override { fs::remove_all(dir_); }
    SceneDescription parse(const std::string& light) {
        return parsePbrtScene(
            "WorldBegin\nAttributeBegin\n" + light +
                "\nShape \"trianglemesh\" \"point3 P\" [0 0 0 2 0 0 2 1 0 0 1 0] "
                "\"integer indices\" [0 1 2 0 2 3] \"point2 uv\" [0 0 1 0 1 1 0 1]\n"
                "AttributeEnd\n",
            "t.pbrt", dir_, nullptr);
    }
    fs::path dir_;
};

TEST_F(PbrtAreaLightImage, FilenameScaleAndPower) {
    SceneDescription d =
        parse(R"(AreaLightSource "diffuse" "string filename" "lamp.pfm" "float scale" 2)");
    ASSERT_EQ(d.lights.size(), 1u);
    const Light& l = d.lights[0];
    ASSERT_NE(l.emissionImage(), nullptr);
    // The image's top row is v = 1 (pbrt flips v): at (u, v) = (7/8, 3/4) the texel (3, 0).
    EXPECT_EQ(l.emissionImage()->radiance({7 / 8.0f, 3 / 4.0f}), RGB(8));
    // Φ = π A · scale · the texels' mean (2.5 over the top row, 0 below: 1.25), A = 2.
    EXPECT_NEAR(l.power().g, kPi * 2 * 2 * 1.25f, 0.01f * kPi * 5);

    // pbrt-v4's "power": k_e = π A · the image's mean luminance; Φ comes out as asked.
    d = parse(R"(AreaLightSource "diffuse" "string filename" "lamp.pfm" "float power" 30)");
    EXPECT_NEAR(d.lights[0].power().g, 30, 0.3f);

    auto error = [&](const std::string& light) {
        try {
            parse(light);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    // On a sphere: the image at the sphere's texture coordinates, not its mean colour.
    std::vector<std::string> warnings;
    d = parsePbrtScene(
        "WorldBegin\nAttributeBegin\nAreaLightSource \"diffuse\" \"string filename\" "
        "\"lamp.pfm\"\nShape \"sphere\" \"float radius\" 2\nAttributeEnd\n",
        "t.pbrt", dir_, &warnings);
    EXPECT_TRUE(warnings.empty()) << warnings[0];
    ASSERT_EQ(d.lights.size(), 1u);
    ASSERT_NE(d.lights[0].emissionImage(), nullptr);
    EXPECT_EQ(d.lights[0].emittedRadiance(Vec3(0, 0, 1), Vec3(0, 0, 1), Vec2(7 / 8.0f, 3 / 4.0f)),
              RGB(4));
    // Φ = π ∫ L dA: the top row (v > 1/2) is the upper hemisphere, mean 2.5 there, 2π r² each.
    EXPECT_NEAR(d.lights[0].power().g, kPi * 2.5f * 8 * kPi, 0.01f * kPi * 2.5f * 8 * kPi);

    EXPECT_EQ(error(R"(AreaLightSource "diffuse" "string filename" "lamp.pfm" "rgb L" [1 1 1])"),
              "t.pbrt:3:56: AreaLightSource \"diffuse\": give either \"L\" or \"filename\", not "
              "both (as pbrt-v4)");
    EXPECT_EQ(error(R"(AreaLightSource "diffuse" "string filename" "none.pfm")"),
              "t.pbrt:3:27: area light image \"none.pfm\": " + (dir_ / "none.pfm").string() +
                  ": cannot open: No such file or directory");
}

}  // namespace
}  // namespace pm
