// Glossy surfaces (normalised modified Phong): energy in a furnace across the photon mapper's
// modes and the path tracer, and a glossy floor under a point light against its closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/sampling.h"
#include "io/scene_json.h"
#include "render/path_integrator.h"
#include "render/photon_integrator.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "test_scenes.h"

namespace pm {
namespace {

/// scenes/furnace.json with a diffuse + glossy sphere: d 0.3, g 0.2, n 20.
SceneDescription glossyFurnace(Integrator integrator, RenderMode mode, int spp) {
    SceneDescription desc = test::shippedScene("furnace.json");
    JensenModel& m = test::jensen(desc.materials.at(0));
    m.diffuse = RGB(0.3f);
    m.glossy = RGB(0.2f);
    m.exponent = 20.0f;
    desc.render.integrator = integrator;
    desc.render.mode = mode;
    desc.render.spp = spp;
    return desc;
}

double furnaceMean(SceneDescription desc) {
    Scene scene(std::move(desc));
    return test::imageMean(render(scene, Progress::Style::Quiet).image);
}

/// Camera and light at the centre of the sphere: every pixel sees its point at normal
/// incidence, and by symmetry every pixel has the same expectation, the outgoing radiance along
/// the normal with all orders of interreflection through the angle-dependent albedo of the
/// glossy lobe. There is no closed form for that (the albedo is not constant), but the image
/// mean is exactly the quantity whose energy any error in the glossy roulette, weights, stored
/// photons or per-photon BRDF would change; the unbiased path tracer is the reference.
TEST(Glossy, FurnaceEnergyAgreesAcrossIntegrators) {
    // Path tracer: measured pixel σ 0.135 over 64² × 16 paths, σ of the mean 0.07%.
    const double path = furnaceMean(glossyFurnace(Integrator::Path, RenderMode::Full, 16));
    // Photons mode, the furnace's 1M photons, k = 100: the box estimate's known bias 1/(k − 1)
    // plus noise, measured σ 0.3% of the mean over seeds 1-4; 2% = bias + 3σ.
    const double photons =
        furnaceMean(glossyFurnace(Integrator::PhotonMap, RenderMode::Photons, 1));
    // Full mode estimates only the indirect part (less bias). To stay fast (glossy hits cannot
    // use precomputed irradiance, and each glossy ray gathers again): 250k photons, 16 gather
    // rays, 32² pixels; pixel σ 0.16 (measured), σ of the mean 0.16 / 32 / 3.18 = 0.16%.
    SceneDescription fullDesc = glossyFurnace(Integrator::PhotonMap, RenderMode::Full, 1);
    fullDesc.render.photons = 250000;
    fullDesc.render.gatherRays = 16;
    fullDesc.camera.width = fullDesc.camera.height = 32;
    const double full = furnaceMean(std::move(fullDesc));
    const double bias = 1.0 / (100 - 1);
    EXPECT_NEAR(photons / path, 1.0 + bias, 0.02 - bias);
    EXPECT_NEAR(full / path, 1.0, 0.02);
}

/// A glossy floor (d 0.3, g 0.5, n 10) under a point light of power Φ = 100 at height 1
/// (scenes/point-light-plane.json): nothing else to reflect, so the radiance is direct light
/// alone, L(x, wo) = Φ / (4π |x − l|²) · cos θ_i · (d/π + g (n + 2)/(2π) cos^n α). Seen from an
/// eye at (0, −2, 1), the highlight is at y = −1.
class GlossyFloor : public ::testing::Test {
  protected:
    static SceneDescription floorScene(Integrator integrator, RenderMode mode) {
        SceneDescription desc = test::shippedScene("point-light-plane.json");
        JensenModel& m = test::jensen(desc.materials.at(0));
        m.diffuse = RGB(0.3f);
        m.glossy = RGB(0.5f);
        m.exponent = 10.0f;
        desc.render.integrator = integrator;
        desc.render.mode = mode;
        return desc;
    }
    static double closedForm(const JensenModel& m, Vec3 eye, Vec3 x) {
        const Vec3 light{0, 0, 1};
        Vec3 wi = normalize(light - x), wo = normalize(eye - x);
        double d2 = dot(light - x, light - x);
        // The floor's normal is +z: world directions are the lobe's local ones.
        double f = m.diffuse.value.g * kInvPi +
                   PhongLobe{m.glossy.value, m.exponent.value}.f(wo, wi, TransportMode::Radiance).g;
        return 100.0 / (4 * kPi * d2) * wi.z * f;
    }
    const Vec3 eye{0, -2, 1};
};

TEST_F(GlossyFloor, FullModeAndPathTracerMatchClosedForm) {
    // Both compute this light exactly by a shadow ray, and every other ray escapes: no variance,
    // so they must match the closed form (and each other) to float precision.
    SceneDescription fullDesc = floorScene(Integrator::PhotonMap, RenderMode::Full);
    fullDesc.render.photons = 10000;  // unused: every estimate would be of escaping rays
    Scene full(std::move(fullDesc));
    Scene path(floorScene(Integrator::Path, RenderMode::Full));
    Stats stats;
    PhotonMaps maps = buildPhotonMaps(full, stats);
    PhotonIntegrator photonmap(full, maps.global, maps.caustic, maps.irradiance, full.settings());
    PathIntegrator tracer(path, path.settings());
    Rng rng(5, 6);
    EstimateScratch scratch;
    const JensenModel& m = test::jensen(full.materials()[0]);
    for (float y = -1.75f; y <= 1.0f; y += 0.125f) {
        Vec3 x{0.1f, y, 0};
        Ray ray{eye, normalize(x - eye), 0.0f};
        double expected = closedForm(m, eye, x);
        EXPECT_NEAR(photonmap.Li(ray, rng, scratch).g / expected, 1.0, 1e-3) << "y " << y;
        EXPECT_NEAR(tracer.Li(ray, rng).g / expected, 1.0, 1e-3) << "y " << y;
    }
}

TEST_F(GlossyFloor, PhotonsModeEstimateWithGlossyBrdfMatchesClosedForm) {
    // Mode photons evaluates f_r(x, w_p, w) per photon (eq. 6). One estimate of k = 100 photons
    // has relative σ ≈ 1/√k = 10%; the profile value at each y averages 128 estimates 0.03
    // apart across the profile (each against its own closed form), farther apart than their
    // radius (~0.015): σ ≈ 0.9%. Tolerance: the known bias 1/(k − 1) plus 4σ, 5% in all.
    Scene scene(floorScene(Integrator::PhotonMap, RenderMode::Photons));
    Stats stats;
    PhotonMaps maps = buildPhotonMaps(scene, stats);
    PhotonIntegrator integrator(scene, maps.global, maps.caustic, maps.irradiance,
                                scene.settings());
    Rng rng(5, 7);
    EstimateScratch scratch;
    const JensenModel& m = test::jensen(scene.materials()[0]);
    const double bias = 1.0 / (scene.settings().k - 1);
    const int points = 128;
    for (float y = -1.75f; y <= 1.0f; y += 0.25f) {
        double sum = 0;
        for (int i = 0; i < points; ++i) {
            Vec3 x{0.03f * (static_cast<float>(i) - 0.5f * points), y, 0};
            Ray ray{eye, normalize(x - eye), 0.0f};
            sum += integrator.Li(ray, rng, scratch).g / closedForm(m, eye, x);
        }
        EXPECT_NEAR(sum / points, 1.0 + bias, 0.05 - bias) << "y " << y;
    }
}

/// A glossy plane (d 0.2, g 0.5, n 20) under a small bright and a large dim area light, facing
/// down; nothing else, so the radiance is direct light alone. Light sampling is unbiased
/// whatever the BSDF pdf, and BSDF sampling is unbiased whatever the light pdf; MIS is
/// unbiased only if it weighs by the true pdf of the diffuse + glossy mixture. So MIS must
/// agree with each single strategy.
constexpr const char* kGlossyTwoLights = R"({
  "camera": {"position": [0, -4, 3], "look_at": [0, 0, 0], "up": [0, 0, 1], "width": 16,
             "height": 16},
  "materials": {"shiny": {"diffuse": [0.2, 0.2, 0.2], "glossy": [0.5, 0.5, 0.5], "exponent": 20}},
  "shapes": [{"type": "quad", "corner": [-10, -10, 0], "edge1": [20, 0, 0], "edge2": [0, 20, 0],
              "material": "shiny"}],
  "lights": [
    {"type": "area", "corner": [-1.1, -0.1, 1], "edge1": [0, 0.2, 0], "edge2": [0.2, 0, 0],
     "radiance": [25, 25, 25]},
    {"type": "area", "corner": [0, -1, 0.5], "edge1": [0, 2, 0], "edge2": [2, 0, 0],
     "radiance": [1, 1, 1]}
  ]
})";

TEST(Glossy, PathTracerMisAgreesWithEachStrategy) {
    Scene scene(parseScene(kGlossyTwoLights, "glossy-two-lights", ".", nullptr));
    const PathIntegrator mis(scene, scene.settings(), DirectLighting::Mis);
    const PathIntegrator light(scene, scene.settings(), DirectLighting::LightSampling);
    const PathIntegrator bsdf(scene, scene.settings(), DirectLighting::BsdfSampling);
    const int n = 16384;
    Rng rng(13, 4);
    auto estimate = [&](const PathIntegrator& integrator, const Ray& ray, double& sigma) {
        double sum = 0, sum2 = 0;
        for (int i = 0; i < n; ++i) {
            double v = integrator.Li(ray, rng).average();
            sum += v;
            sum2 += v * v;
        }
        double mean = sum / n;
        sigma = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
        return mean;
    };
    const Vec3 smallLight{-1, 0, 1};
    for (float px : {-1.6f, -0.6f, 0.3f, 1.0f}) {
        Vec3 x{px, 0.2f, 0};
        // Viewed along the mirror direction of the small light (its highlight) and obliquely.
        Vec3 toLight = normalize(smallLight - x);
        for (Vec3 wo : {Vec3{-toLight.x, -toLight.y, toLight.z}, normalize(Vec3{0, -1, 1})}) {
            Ray ray{x + wo * 0.05f, -wo, 0.0f};
            double sm, sl, sb;
            double m = estimate(mis, ray, sm), l = estimate(light, ray, sl),
                   b = estimate(bsdf, ray, sb);
            // Independent estimates: their difference has σ = √(σ_a² + σ_b²); 4 of them, and
            // a float-rounding term.
            EXPECT_NEAR(m, l, 4 * std::sqrt(sm * sm + sl * sl) + 1e-4 * l) << "x " << px;
            EXPECT_NEAR(m, b, 4 * std::sqrt(sm * sm + sb * sb) + 1e-4 * b) << "x " << px;
            EXPECT_LT(sm, 0.02 * m) << "x " << px;  // tight enough to mean something
        }
    }
}

TEST(Glossy, SceneKeysAndEnergyRule) {
    auto scene = [](const std::string& material) {
        return std::string(R"({"camera": {"position": [0, 0, 1], "look_at": [0, 0, 0]},
          "materials": {"m": )") +
               material + R"(},
          "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}],
          "lights": [{"type": "point", "position": [0, 0, 0], "power": [1, 1, 1]}]})";
    };
    SceneDescription desc = parseScene(
        scene(R"({"diffuse": [0.3, 0.3, 0.3], "glossy": [0.2, 0.5, 0.7], "exponent": 40})"), "ok",
        ".", nullptr);
    EXPECT_FLOAT_EQ(test::jensen(desc.materials.at(0)).glossy.value.b, 0.7f);
    EXPECT_FLOAT_EQ(test::jensen(desc.materials.at(0)).exponent.value, 40.0f);
    // d + g = 1.1 in the blue channel; an exponent must be > 0.
    EXPECT_THROW(parseScene(scene(R"({"diffuse": [0.3, 0.3, 0.4], "glossy": [0.2, 0.5, 0.7]})"),
                            "bright", ".", nullptr),
                 Error);
    EXPECT_THROW(
        parseScene(scene(R"({"glossy": [0.2, 0.2, 0.2], "exponent": 0})"), "zero", ".", nullptr),
        Error);
}

}  // namespace
}  // namespace pm
