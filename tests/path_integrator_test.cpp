// The reference path tracer against closed forms, its MIS against each strategy alone, and its
// determinism.
#include "render/path_integrator.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/sampling.h"
#include "io/scene_json.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "test_scenes.h"

namespace pm {
namespace {

SceneDescription pathScene(const std::string& name) {
    SceneDescription desc = test::shippedScene(name);
    desc.render.integrator = Integrator::Path;
    return desc;
}

/// Furnace (scenes/furnace.json): L = ρΦ / (4π²R²(1 − ρ)) = 1 everywhere on the sphere.
TEST(PathIntegrator, FurnaceIsOne) {
    SceneDescription desc = pathScene("furnace.json");
    desc.render.spp = 16;
    Scene scene(std::move(desc));
    RenderResult r = render(scene, Progress::Style::Quiet);
    // No photons are traced for the path tracer.
    EXPECT_EQ(r.stats.globalMapPhotons, 0);
    EXPECT_EQ(r.stats.causticMapPhotons, 0);
    // Each path adds ρ^(n+1) exactly by its shadow rays (the light is at the centre: cos θ = 1);
    // only Russian roulette past bounce 3 adds noise: with probability ρ⁴ a tail of mean 1 and
    // second moment 1.5, so σ ≈ 0.3 per path. The image mean averages 64² × 16 paths: σ ≈
    // 0.12%, and the 1% of the issue is 8σ. A 16×16 block: σ ≈ 0.47%; 2% is 4σ.
    EXPECT_NEAR(test::imageMean(r.image), 1.0, 0.01);
    for (int by = 0; by < r.image.height / 16; ++by)
        for (int bx = 0; bx < r.image.width / 16; ++bx)
            EXPECT_NEAR(test::blockMean(r.image, bx, by), 1.0, 0.02)
                << "block (" << bx << ", " << by << ")";
}

/// A point light of power Φ at height h over a diffuse plane of albedo ρ
/// (scenes/point-light-plane.json): L = ρΦh / (4π²d³).
TEST(PathIntegrator, PointLightPlaneProfile) {
    Scene scene(pathScene("point-light-plane.json"));
    PathIntegrator integrator(scene, scene.settings());
    const float phi = 100, h = 1, rho = 0.6f;
    Rng rng(5, 5);
    for (float x = 0.0f; x <= 2.0f; x += 0.25f) {
        Ray ray{Vec3{x, 0.3f * x, 0.5f}, Vec3{0, 0, -1}, 0.0f};
        double d = std::sqrt(x * x + 0.09 * x * x + h * h);
        double expected = rho * phi * h / (4 * kPi * kPi * d * d * d);
        // The shadow ray is exact and the bounced ray escapes (nothing above the plane): the
        // estimate has no variance, so one sample must match to float precision, far inside the
        // 1% of the issue.
        EXPECT_NEAR(integrator.Li(ray, rng).average() / expected, 1.0, 1e-4) << "at x = " << x;
    }
}

/// Form factor from a point to a rectangle [0, X] × [0, Y] in a parallel plane at height c above
/// it, signed by the quadrant of (X, Y) (Howell's catalogue, case B-3): sums of these give any
/// axis-aligned rectangle.
double cornerFormFactor(double X, double Y, double c) {
    double a = std::abs(X) / c, b = std::abs(Y) / c;
    double sa = std::sqrt(1 + a * a), sb = std::sqrt(1 + b * b);
    double f = (a / sa * std::atan(b / sa) + b / sb * std::atan(a / sb)) / (2 * kPi);
    return std::copysign(1.0, X) * std::copysign(1.0, Y) * f;
}

struct RectLight {
    double x0, x1, y0, y1, height, radiance;
    /// Radiance of a plane of albedo rho at (px, py, 0) lit by this light: ρ L_e F.
    double reflected(double px, double py, double rho) const {
        double f = cornerFormFactor(x1 - px, y1 - py, height) -
                   cornerFormFactor(x0 - px, y1 - py, height) -
                   cornerFormFactor(x1 - px, y0 - py, height) +
                   cornerFormFactor(x0 - px, y0 - py, height);
        return rho * radiance * f;
    }
};

// A diffuse plane (ρ = 0.5) under a small, bright light (0.2 × 0.2 at height 1, where light
// sampling is nearly exact and cosine sampling rarely finds it) and a large, dim one (2 × 2 at
// height 0.5, where cosine sampling does well and uniform area sampling is noisy near its edge).
// Both face down; the lights are black absorbers and nothing else is in the scene, so the
// plane's radiance is direct light alone (where the large light does not hide the small one).
constexpr const char* kTwoLightsScene = R"({
  "camera": {"position": [0, -4, 3], "look_at": [0, 0, 0], "up": [0, 0, 1], "width": 16,
             "height": 16},
  "materials": {"grey": {"diffuse": [0.5, 0.5, 0.5]}},
  "shapes": [{"type": "quad", "corner": [-10, -10, 0], "edge1": [20, 0, 0], "edge2": [0, 20, 0],
              "material": "grey"}],
  "lights": [
    {"type": "area", "corner": [-1.1, -0.1, 1], "edge1": [0, 0.2, 0], "edge2": [0.2, 0, 0],
     "radiance": [25, 25, 25]},
    {"type": "area", "corner": [0, -1, 0.5], "edge1": [0, 2, 0], "edge2": [2, 0, 0],
     "radiance": [1, 1, 1]}
  ]
})";
const RectLight kSmall{-1.1, -0.9, -0.1, 0.1, 1.0, 25.0};
const RectLight kLarge{0.0, 2.0, -1.0, 1.0, 0.5, 1.0};

struct Estimate {
    double mean, sigma;  ///< sample mean and its standard error
};

Estimate estimateAt(const PathIntegrator& integrator, double px, double py, int n, Rng& rng) {
    double sum = 0, sum2 = 0;
    Ray ray{Vec3{static_cast<float>(px), static_cast<float>(py), 0.05f}, Vec3{0, 0, -1}, 0.0f};
    for (int i = 0; i < n; ++i) {
        double v = integrator.Li(ray, rng).average();
        sum += v;
        sum2 += v * v;
    }
    double mean = sum / n;
    return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n)};
}

TEST(PathIntegrator, AreaLightsMisMatchesClosedFormAndEachStrategy) {
    Scene scene(parseScene(kTwoLightsScene, "two-lights", ".", nullptr));
    const PathIntegrator mis(scene, scene.settings(), DirectLighting::Mis);
    const PathIntegrator light(scene, scene.settings(), DirectLighting::LightSampling);
    const PathIntegrator bsdf(scene, scene.settings(), DirectLighting::BsdfSampling);
    const int n = 32768;
    Rng rng(11, 3);
    double sigmaMis = 0, sigmaLight = 0, sigmaBsdf = 0;
    for (double px : {-2.0, -1.0, -0.85, -0.4, 0.0, 0.3, 0.8, 1.9, 2.6})
        for (double py : {0.0, 0.7}) {
            // Seen from x ≥ 1.1 the small light lies wholly behind the large one (the segment
            // to it crosses z = 0.5 at x = (px + x_l) / 2 ∈ [0, 2]), below 0.9 never.
            const bool hidden = px >= 1.1;
            double expected =
                (hidden ? 0.0 : kSmall.reflected(px, py, 0.5)) + kLarge.reflected(px, py, 0.5);
            // Each strategy is unbiased: its mean lies within 4 standard errors (measured from
            // the same samples) of the closed form; the second term allows float rounding.
            for (auto [integrator, sigmaSum] :
                 {std::pair{&mis, &sigmaMis}, {&light, &sigmaLight}, {&bsdf, &sigmaBsdf}}) {
                Estimate e = estimateAt(*integrator, px, py, n, rng);
                EXPECT_NEAR(e.mean, expected, 4 * e.sigma + 1e-4 * expected)
                    << "at (" << px << ", " << py << "), strategy "
                    << (integrator == &mis     ? "mis"
                        : integrator == &light ? "light"
                                               : "bsdf");
                *sigmaSum += e.sigma / expected;
            }
        }
    // The MIS estimate is tight enough for the check above to mean something (its relative
    // standard error averages well below 1%), and it is better than either strategy alone over
    // this mix of lights; cosine sampling alone is far noisier near the small light.
    const double points = 18;
    EXPECT_LT(sigmaMis / points, 0.005);
    EXPECT_LT(sigmaMis, sigmaLight);
    EXPECT_LT(sigmaMis, sigmaBsdf);
    EXPECT_LT(sigmaLight, sigmaBsdf);
}

TEST(PathIntegrator, MaxDepthOneIsAllOfTheDirectLight) {
    // pbrt-v4's maxdepth 1: one scattering event, its light sample and the emitter its BSDF
    // sample finds. The plane's radiance is direct light alone, so each strategy, MIS too,
    // still gives the closed form (a last bounce that dropped the BSDF strategy's share would
    // leave MIS short by it and cosine sampling black). Tolerance as above.
    Scene scene(parseScene(kTwoLightsScene, "two-lights", ".", nullptr));
    RenderSettings settings = scene.settings();
    settings.maxDepth = 1;
    const PathIntegrator mis(scene, settings, DirectLighting::Mis);
    const PathIntegrator bsdf(scene, settings, DirectLighting::BsdfSampling);
    Rng rng(12, 3);
    for (double px : {-1.0, 0.3, 0.8})
        for (const PathIntegrator* integrator : {&mis, &bsdf}) {
            const double expected = kSmall.reflected(px, 0.0, 0.5) + kLarge.reflected(px, 0.0, 0.5);
            Estimate e = estimateAt(*integrator, px, 0.0, 32768, rng);
            EXPECT_NEAR(e.mean, expected, 4 * e.sigma + 1e-4 * expected)
                << "at x = " << px << (integrator == &mis ? ", mis" : ", bsdf");
        }
}

/// The image as render() makes it, on the Cornell box (area light, mirror, glass): smaller
/// and with fewer samples than shipped.
Image renderCornell(uint64_t seed) {
    SceneDescription desc = pathScene("cornell-box.json");
    desc.camera.width = desc.camera.height = 48;
    desc.render.spp = 2;
    desc.render.seed = seed;
    Scene scene(std::move(desc));
    return render(scene, Progress::Style::Quiet).image;
}

TEST(PathIntegrator, DeterministicPerSeedAndThreadCount) {
    Image a = renderCornell(7);
    Image b = renderCornell(7);
    Image c = renderCornell(8);
    Image single;
    {
        tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        single = renderCornell(7);
    }
    ASSERT_EQ(a.pixels.size(), 48u * 48u);
    EXPECT_TRUE(a.pixels == b.pixels);
    EXPECT_TRUE(a.pixels == single.pixels);
    EXPECT_FALSE(a.pixels == c.pixels);
    // Not black, and no NaN or infinity reaches the image.
    double sum = 0;
    for (const RGB& p : a.pixels) {
        EXPECT_TRUE(p.isFinite());
        sum += p.average();
    }
    EXPECT_GT(sum, 0);
}

TEST(PathIntegrator, SceneFileChoosesIntegrator) {
    auto parse = [](const std::string& integrator) {
        std::string text = R"({"camera": {"position": [0, 0, 1], "look_at": [0, 0, 0]},
            "render": {"integrator": ")" +
                           integrator + R"("}, "materials": {"grey": {"diffuse": [0.5, 0.5, 0.5]}},
            "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "grey"}],
            "lights": [{"type": "point", "position": [0, 0, 2], "power": [1, 1, 1]}]})";
        return parseScene(text, "s.json", ".", nullptr).render.integrator;
    };
    EXPECT_EQ(parse("path"), Integrator::Path);
    EXPECT_EQ(parse("photonmap"), Integrator::PhotonMap);
    EXPECT_EQ(RenderSettings().integrator, Integrator::Sppm);
    EXPECT_THROW(parse("bidir"), Error);
}

// Without "integrator", a setting that only the photon mapper reads selects it; SPPM's own
// settings and the shared ones leave the default.
TEST(PathIntegrator, PhotonMapperSettingsWithoutAnIntegratorSelectThePhotonMapper) {
    auto parse = [](const std::string& render) {
        std::string text = R"({"camera": {"position": [0, 0, 1], "look_at": [0, 0, 0]},
            "render": )" + render +
                           R"(, "materials": {"grey": {"diffuse": [0.5, 0.5, 0.5]}},
            "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "grey"}],
            "lights": [{"type": "point", "position": [0, 0, 2], "power": [1, 1, 1]}]})";
        return parseScene(text, "s.json", ".", nullptr).render.integrator;
    };
    EXPECT_EQ(parse("{}"), Integrator::Sppm);
    EXPECT_EQ(parse(R"({"photons_per_pass": 1000, "alpha": 0.5, "seed": 3})"), Integrator::Sppm);
    EXPECT_EQ(parse(R"({"mode": "photons"})"), Integrator::PhotonMap);
    EXPECT_EQ(parse(R"({"gather_rays": 8})"), Integrator::PhotonMap);
    EXPECT_EQ(parse(R"({"photons": 1000})"), Integrator::PhotonMap);
    EXPECT_EQ(parse(R"({"integrator": "sppm", "k": 50})"), Integrator::Sppm);
    EXPECT_EQ(parse(R"({"integrator": "path", "mode": "photons"})"), Integrator::Path);
}

}  // namespace
}  // namespace pm
