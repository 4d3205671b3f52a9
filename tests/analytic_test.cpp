// Closed-form scenes: the renderer against their analytic radiance.
#include <gtest/gtest.h>

#include <cmath>

#include "core/sampling.h"
#include "render/photon_integrator.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "test_scenes.h"

namespace pm {
namespace {

// Jensen's estimate (eq. 7) divides the n photons found by the area of the disc through the
// farthest one. For photons of uniform density that photon sits on the boundary, so the mean
// estimate is n / (n - 1) times the density (the n-th nearest of a Poisson process: E[1/r²] =
// πλ / (n - 1)). The tests allow that known bias explicitly on top of the noise.
double knownBias(int k) { return 1.0 / (k - 1); }

/// The variants of the renderer the analytic scenes are checked in.
struct Variant {
    const char* name;
    RenderMode mode;
    bool precompute;      ///< final gathering from precomputed irradiance (Christensen)
    bool guided = false;  ///< final-gather rays importance-sampled from the photons
    int bounces = 0;      ///< vertices a gather ray path-traces before its estimate
};
void PrintTo(const Variant& v, std::ostream* os) { *os << v.name; }
const Variant kVariants[] = {{"Photons", RenderMode::Photons, false},
                             {"Full", RenderMode::Full, true},
                             {"FullExactGather", RenderMode::Full, false},
                             {"FullGuidedGather", RenderMode::Full, true, true},
                             {"FullPathTracedGather", RenderMode::Full, true, false, 2}};
std::string variantName(const ::testing::TestParamInfo<Variant>& info) { return info.param.name; }

/// Furnace: a point light of power Φ at the centre of a closed diffuse sphere of radius R and
/// albedo ρ has radiance L = ρΦ / (4π²R²(1 − ρ)) everywhere on it; scenes/furnace.json has
/// Φ = 4π², R = 1, ρ = 0.5, so L = 1.
class Furnace : public ::testing::TestWithParam<Variant> {};

TEST_P(Furnace, RadianceMatchesClosedForm) {
    SceneDescription desc = test::shippedScene("furnace.json");
    desc.render.mode = GetParam().mode;
    desc.render.precomputeIrradiance = GetParam().precompute;
    desc.render.gatherImportance = GetParam().guided;
    desc.render.gatherBounces = GetParam().bounces;
    Scene scene(std::move(desc));
    RenderResult r = render(scene, Progress::Style::Quiet);
    const double expected = 1.0;
    const int k = scene.settings().k;
    // Noise: 1M paths store ~2M photons (1 + ρ + ρ² ...), ~8% of them in view, so the image
    // mean averages ~1.6e5 photons of equal power: σ ≈ 0.25%; the 2% tolerance is the known
    // bias (mode photons: 1/(k-1); mode full: ρ^(1+b) of it, b the gather ray's path-traced
    // vertices: only light of 2 + b bounces and more is estimated, a fraction ρ^(1+b) of L)
    // plus 4σ. A 16×16 block sees 1/16 of that: σ ≈ 1%, and the 5% tolerance allows 4σ.
    const double rho = 0.5;
    double bias = GetParam().mode == RenderMode::Photons
                      ? knownBias(k)
                      : std::pow(rho, 1 + GetParam().bounces) * knownBias(k);
    EXPECT_NEAR(test::imageMean(r.image), expected * (1 + bias), 0.02 - bias);
    for (int by = 0; by < r.image.height / 16; ++by)
        for (int bx = 0; bx < r.image.width / 16; ++bx)
            EXPECT_NEAR(test::blockMean(r.image, bx, by), expected, 0.05)
                << "block (" << bx << ", " << by << ")";
}

INSTANTIATE_TEST_SUITE_P(Variants, Furnace, ::testing::ValuesIn(kVariants), variantName);

TEST(Furnace, PathTracedGatherAtCoarseSettings) {
    // The furnace's path-traced gather vertices at a size the sanitizer builds run (the full
    // variants above are Release only): 32 × 32 pixels, 100k photons, two path-traced
    // vertices. The map estimates 1/8 of L, so eq. 7's bias is 1/8 of 1/(k − 1) = +0.13%.
    // Measured over seeds 1 to 4: 1.0012 to 1.0015 (σ ≈ 0.01%; the image mean averages the
    // whole sphere's photons, and each pixel sees the same closed form); the 0.5% tolerance is
    // that noise's 4σ with room for the curved surface's plane-distance filter.
    SceneDescription desc = test::shippedScene("furnace.json");
    desc.camera.width = desc.camera.height = 32;
    desc.render.photons = 100000;
    desc.render.gatherBounces = 2;
    Scene scene(std::move(desc));
    const double bias = std::pow(0.5, 3) * knownBias(scene.settings().k);
    EXPECT_NEAR(test::imageMean(render(scene, Progress::Style::Quiet).image), 1.0 + bias, 0.005);
}

/// One integrator's configuration for FurnaceAtMaxDepth.
struct DepthCase {
    const char* name;
    Integrator integrator;
    RenderMode mode = RenderMode::Full;
    bool precompute = true;
    int bounces = 0;
};
void PrintTo(const DepthCase& c, std::ostream* os) { *os << c.name; }
class FurnaceAtMaxDepth : public ::testing::TestWithParam<DepthCase> {};

TEST_P(FurnaceAtMaxDepth, KeepsPathsOfAtMostMaxDepthEvents) {
    // pbrt-v4's maxdepth: paths of at most N scattering events. In the furnace each event
    // takes a factor ρ, so L = Σ_{n=1..N} ρⁿ Φ / (4π²R²) = 1 − 0.5^N here: 0.75 for N = 2.
    // The photon mapper and SPPM count the camera's events and the photon's together (without
    // that, full mode gave paths of a camera hit and a gather ray's photon of two: 0.875).
    // Coarse settings, as PathTracedGatherAtCoarseSettings above; the estimates' 1/(k − 1)
    // bias applies to their share of L (all of it in photons mode, the gathered ρ² = 0.25 in
    // full mode). Measured over seeds 0 to 4: σ ≈ 0.005 for the light tracer and photons mode
    // (100k photons, each pixel a few of them), 0.001 for SPPM, 0.0001 for full mode, and the
    // path tracer and the path-traced gather are exact (shadow rays to the centre); the
    // tolerances are 4σ.
    const DepthCase& c = GetParam();
    SceneDescription desc = test::shippedScene("furnace.json");
    desc.camera.width = desc.camera.height = 32;
    desc.render.photons = 100000;
    desc.render.photonsPerPass = 100000;
    desc.render.passes = c.integrator == Integrator::Sppm ? 8 : 1;
    desc.render.maxDepth = 2;
    desc.render.integrator = c.integrator;
    desc.render.mode = c.mode;
    desc.render.precomputeIrradiance = c.precompute;
    desc.render.gatherBounces = c.bounces;
    desc.render.spp = c.integrator == Integrator::Path ? 16 : 1;
    Scene scene(std::move(desc));
    const double k = scene.settings().k;
    const double estimated = c.integrator != Integrator::PhotonMap ? 0.0
                             : c.mode == RenderMode::Photons       ? 0.75
                                                                   : 0.25;
    const bool noisy = c.integrator == Integrator::Light || c.mode == RenderMode::Photons;
    EXPECT_NEAR(test::imageMean(render(scene, Progress::Style::Quiet).image),
                0.75 + estimated / (k - 1), noisy ? 0.02 : 0.004);
}

INSTANTIATE_TEST_SUITE_P(
    Integrators, FurnaceAtMaxDepth,
    ::testing::Values(DepthCase{"Path", Integrator::Path}, DepthCase{"Light", Integrator::Light},
                      DepthCase{"Sppm", Integrator::Sppm},
                      DepthCase{"Photons", Integrator::PhotonMap, RenderMode::Photons},
                      DepthCase{"Full", Integrator::PhotonMap},
                      DepthCase{"FullExactGather", Integrator::PhotonMap, RenderMode::Full, false},
                      DepthCase{"FullPathTracedGather", Integrator::PhotonMap, RenderMode::Full,
                                true, 1}),
    [](const ::testing::TestParamInfo<DepthCase>& info) { return info.param.name; });

/// A point light of power Φ at height h over a diffuse plane of albedo ρ: L = ρΦh / (4π²d³),
/// d the distance from the point to the light (scenes/point-light-plane.json: Φ = 100, h = 1,
/// ρ = 0.6). The profile is sampled along rings around the foot of the light, so that each
/// profile value averages estimates over disjoint sets of photons.
class PointLightPlane : public ::testing::TestWithParam<Variant> {};

TEST_P(PointLightPlane, ProfileMatchesClosedForm) {
    SceneDescription desc = test::shippedScene("point-light-plane.json");
    desc.render.mode = GetParam().mode;
    desc.render.precomputeIrradiance = GetParam().precompute;
    desc.render.gatherBounces = GetParam().bounces;
    Scene scene(std::move(desc));
    Stats stats;
    PhotonMaps maps = buildPhotonMaps(scene, stats);
    PhotonIntegrator integrator(scene, maps.global, maps.caustic, maps.irradiance,
                                scene.settings());
    const float phi = 100, h = 1, rho = 0.6f;
    const int k = scene.settings().k;
    const int ringPoints = 128;
    Rng rng(5, 5);
    EstimateScratch scratch;
    for (float x = 0.0f; x <= 2.0f; x += 0.25f) {
        double sum = 0;
        for (int i = 0; i < ringPoints; ++i) {
            float a = 2 * kPi * (i + 0.5f) / ringPoints;
            Vec3 target{x * std::cos(a), x * std::sin(a), 0};
            Ray ray{target + Vec3{0, 0, 0.5f}, Vec3{0, 0, -1}, 0.0f};
            sum += integrator.Li(ray, rng, scratch).average();
        }
        double d = std::sqrt(x * x + h * h);
        double expected = rho * phi * h / (4 * kPi * kPi * d * d * d);
        double mean = sum / ringPoints;
        // One estimate of k = 100 photons has relative σ ≈ 1/√k = 10%; 128 disjoint ones on a
        // ring give σ ≈ 0.9%. The 5% tolerance of the issue is the known bias (photons mode)
        // plus 4σ; full mode computes this light exactly by shadow rays.
        double bias = GetParam().mode == RenderMode::Photons ? knownBias(k) : 0.0;
        EXPECT_NEAR(mean / expected, 1.0 + bias, 0.05 - bias) << "at distance " << x;
    }
}

INSTANTIATE_TEST_SUITE_P(Variants, PointLightPlane, ::testing::ValuesIn(kVariants), variantName);

}  // namespace
}  // namespace pm
