// Photon emission (eqs. 1, 2), projection maps and the caustic map, against closed forms.
#include "photon/photon_tracer.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "core/sampling.h"
#include "photon/emission.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "test_scenes.h"

namespace pm {
namespace {

/// Solid angle of an a×b rectangle seen from distance d on its central axis.
double rectangleSolidAngle(double a, double b, double d) {
    return 4.0 * std::atan(a * b / (4.0 * d * std::sqrt(a * a / 4 + b * b / 4 + d * d)));
}

PhotonTracingOptions optionsFor(const Scene& scene) {
    PhotonTracingOptions o;
    o.globalPhotons = scene.settings().photons;
    o.causticPhotons = scene.settings().causticPhotons;
    o.projectionMaps = scene.settings().projectionMaps;
    o.seed = 1;
    return o;
}

TEST(Emission, BudgetSplitIsProportionalAndExact) {
    std::vector<int64_t> c = splitPhotonBudget(1000, {3.0, 1.0, 0.0});
    EXPECT_EQ(c, (std::vector<int64_t>{750, 250, 0}));
    std::vector<int64_t> r = splitPhotonBudget(10, {1.0, 1.0, 1.0});
    EXPECT_EQ(r[0] + r[1] + r[2], 10);
    EXPECT_EQ(splitPhotonBudget(10, {0.0, 0.0}), (std::vector<int64_t>{0, 0}));
}

TEST(Emission, BrighterLightsEmitProportionallyMoreWithEqualPhotonPower) {
    // Two point lights of power 3 : 1 inside a closed sphere: every projection cell is occupied,
    // so counts follow the powers and every photon carries P_light / n_e (eq. 1).
    SceneDescription desc = test::shippedScene("furnace.json");
    desc.lights = {Light::point({0.1f, 0, 0}, RGB(30.0f)), Light::point({-0.1f, 0, 0}, RGB(10.0f))};
    desc.render.photons = 100000;
    Scene scene(std::move(desc));
    PhotonTracingResult r = tracePhotons(scene, optionsFor(scene));
    const EmissionStats& a = r.lights[0].global;
    const EmissionStats& b = r.lights[1].global;
    EXPECT_EQ(a.photonsEmitted + b.photonsEmitted, 100000);
    EXPECT_NEAR(static_cast<double>(a.photonsEmitted) / b.photonsEmitted, 3.0, 0.03);
    EXPECT_EQ(a.cellsOccupied, a.cellsTotal);
    EXPECT_FLOAT_EQ(a.photonPower.r, 30.0f / a.photonsEmitted);
    EXPECT_FLOAT_EQ(b.photonPower.r, 10.0f / b.photonsEmitted);
    EXPECT_NEAR(a.photonPower.r / b.photonPower.r, 1.0, 0.01);
}

TEST(Emission, EmittedCountIncludesMissesAndPowerIsConserved) {
    // A point light and a 2×2 quad at distance 3, no projection map: n_e counts every photon,
    // most miss, and the first-hit photons carry Φ Ω / 4π in total. The quad cannot see itself,
    // so every stored photon is a first hit. The count of hits is binomial: relative σ =
    // sqrt((1 − p) / (N p)), p = Ω / 4π; the tolerance is 5σ.
    SceneDescription desc = test::shippedScene("projection-map.json");
    desc.render.photons = 1000000;
    desc.render.projectionMaps = false;
    Scene scene(std::move(desc));
    PhotonTracingResult r = tracePhotons(scene, optionsFor(scene));
    const EmissionStats& e = r.lights[0].global;
    EXPECT_EQ(e.photonsEmitted, 1000000);
    EXPECT_FLOAT_EQ(e.photonPower.g, 100.0f / 1000000);
    double total = 0;
    for (const Photon& p : r.global) total += p.power.g;
    double pHit = rectangleSolidAngle(2, 2, 3) / (4 * kPi);
    double expected = 100.0 * pHit;
    double sigma = expected * std::sqrt((1 - pHit) / (1e6 * pHit));
    EXPECT_NEAR(total, expected, 5 * sigma);
}

TEST(ProjectionMap, RaisesStoredPerEmittedTenfoldAndKeepsTheImage) {
    // Photons mode: the image is the global map seen directly. With projection maps each photon
    // carries Φ / n_e · cells_objects / cells_total (eq. 2). The map-less run stores ~1e5
    // photons, so its image mean has a relative σ of about 1/sqrt(6e4) (the part in view) ≈
    // 0.4%; the 2% tolerance is 5σ.
    SceneDescription with = test::shippedScene("projection-map.json");
    SceneDescription without = with;
    without.render.projectionMaps = false;
    Scene sceneWith(std::move(with)), sceneWithout(std::move(without));
    RenderResult a = render(sceneWith, Progress::Style::Quiet);
    RenderResult b = render(sceneWithout, Progress::Style::Quiet);
    const EmissionStats& ea = a.stats.lights[0].global;
    const EmissionStats& eb = b.stats.lights[0].global;
    EXPECT_EQ(ea.cellsTotal, 64 * 64);
    EXPECT_LT(ea.cellsOccupied, ea.cellsTotal / 10);
    EXPECT_FLOAT_EQ(ea.photonPower.r, 100.0f / ea.photonsEmitted * ea.cellsOccupied /
                                          static_cast<float>(ea.cellsTotal));
    double rateWith = static_cast<double>(a.stats.globalMapPhotons) / ea.photonsEmitted;
    double rateWithout = static_cast<double>(b.stats.globalMapPhotons) / eb.photonsEmitted;
    EXPECT_GE(rateWith, 10 * rateWithout);
    EXPECT_NEAR(test::imageMean(a.image) / test::imageMean(b.image), 1.0, 0.02);
}

TEST(CausticMap, HoldsThePowerTheMirrorReflectsOntoTheFloorAndNothingElse) {
    // scenes/caustic-mirror.json: a point light (Φ = 100 W) 1 m below a 1×1 m mirror
    // (s = 0.9, 0.8, 0.7) that reflects onto a floor 2 m below the light. The mirror receives
    // Φ Ω / 4π and sends s of it down: the caustic map must total Φ s Ω / 4π per channel, all of
    // it inside the 4×4 m footprint of the mirror seen from the light's mirror image (z = 4).
    SceneDescription desc = test::shippedScene("caustic-mirror.json");
    Scene scene(std::move(desc));
    PhotonTracingResult r = tracePhotons(scene, optionsFor(scene));
    const EmissionStats& e = r.lights[0].caustic;
    ASSERT_GT(e.photonsEmitted, 0);
    ASSERT_FALSE(r.caustic.empty());
    RGB total;
    const Vec3 image{0, 0, 4};
    for (const Photon& p : r.caustic) {
        total += p.power;
        ASSERT_NEAR(p.position.z, 0.0f, 1e-4f);
        ASSERT_LE(std::abs(p.position.x), 2.0f + 1e-3f);
        ASSERT_LE(std::abs(p.position.y), 2.0f + 1e-3f);
        // It arrives from the mirror image of the light.
        ASSERT_GT(dot(p.direction(), normalize(image - p.position)), 0.9999f);
    }
    // Each emitted caustic photon survives with q = P(mirror | occupied cells) · P_s; the count
    // is binomial, relative σ = sqrt((1 − q) / (n_e q)); tolerance 5σ.
    double omega = rectangleSolidAngle(1, 1, 1);
    double frac = static_cast<double>(e.cellsOccupied) / e.cellsTotal;
    double q = omega / (4 * kPi) / frac * 0.9;
    double relSigma = std::sqrt((1 - q) / (e.photonsEmitted * q));
    const RGB s{0.9f, 0.8f, 0.7f};
    for (int c = 0; c < 3; ++c) {
        double expected = 100.0 * s[c] * omega / (4 * kPi);
        EXPECT_NEAR(total[c], expected, 5 * relSigma * expected) << "channel " << c;
    }
}

TEST(CausticMap, EmptyWithoutSpecularObjects) {
    Scene scene(test::shippedScene("furnace.json"));
    PhotonTracingOptions o = optionsFor(scene);
    o.globalPhotons = 1000;
    o.causticPhotons = 10000;
    PhotonTracingResult r = tracePhotons(scene, o);
    EXPECT_TRUE(r.caustic.empty());
    EXPECT_EQ(r.lights[0].caustic.photonsEmitted, 0);
}

TEST(PhotonTracer, SameSeedSameMapsWhateverTheThreads) {
    Scene scene(test::shippedScene("caustic-mirror.json"));
    PhotonTracingOptions o = optionsFor(scene);
    o.globalPhotons = 20000;
    o.causticPhotons = 20000;
    PhotonTracingResult a = tracePhotons(scene, o);
    PhotonTracingResult b;
    {
        tbb::global_control oneThread(tbb::global_control::max_allowed_parallelism, 1);
        b = tracePhotons(scene, o);
    }
    ASSERT_EQ(a.global.size(), b.global.size());
    for (size_t i = 0; i < a.global.size(); ++i) {
        ASSERT_EQ(a.global[i].position, b.global[i].position);
        ASSERT_EQ(a.global[i].power, b.global[i].power);
    }
    o.seed = 2;
    PhotonTracingResult c = tracePhotons(scene, o);
    EXPECT_NE(a.global[0].position, c.global[0].position);
}

}  // namespace
}  // namespace pm
