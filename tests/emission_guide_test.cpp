// Importance-driven emission (photon/emission_guide.h, photon/emission_pilot.h): each cell's
// probability times its photons' weight is the uniform 1 / n, so the photons' power stays
// exact; on a room lit by the sky through a window, the guided pass deposits the same power
// and puts many more of its photons where the camera looks.
#include "photon/emission_guide.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "io/scene_json.h"
#include "photon/emission_pilot.h"
#include "photon/photon_tracer.h"
#include "scene/scene.h"
#include "test_scenes.h"

namespace pm {
namespace {

TEST(EmissionGuide, EachCellsProbabilityTimesItsWeightIsUniform) {
    const ProjectionMap map = ProjectionMap::all(4);
    EmissionGuide guide(map, 2);
    ASSERT_EQ(guide.cells(), 64u);
    std::vector<double> w(64, 0.0);
    for (size_t c = 0; c < w.size(); c += 3) w[c] = static_cast<double>(c % 7);
    double total = 0;
    for (double x : w) total += x;
    guide.setImportance(w, 0.25);
    // u0 on a fine even grid: each cell is chosen for the fraction of it its probability is.
    const int n = 1 << 20;
    std::vector<int> chosen(64, 0);
    for (int i = 0; i < n; ++i) {
        const float u0 = (static_cast<float>(i) + 0.5f) / static_cast<float>(n);
        const EmissionGuide::Sample s = guide.sample(u0, 0.5f, 0.5f, 0.5f, 0.5f);
        const double p = 0.25 / 64 + 0.75 * w[s.cell] / total;
        ASSERT_NEAR(s.weight * p * 64, 1.0, 1e-5) << "cell " << s.cell;
        ++chosen[s.cell];
    }
    for (size_t c = 0; c < 64; ++c)
        EXPECT_NEAR(chosen[c] / static_cast<double>(n), 0.25 / 64 + 0.75 * w[c] / total, 2.0 / n)
            << "cell " << c;
    // Samples stay in their cell: cell 63 is the last u cell (3, 3) and v cell (1, 1).
    const EmissionGuide::Sample last = guide.sample(0.9999999f, 0.5f, 0.5f, 0.5f, 0.5f);
    EXPECT_EQ(last.cell, 63u);
    EXPECT_FLOAT_EQ(last.s1, 0.875f);
    EXPECT_FLOAT_EQ(last.v2, 0.75f);
}

struct FloorPower {
    double sum = 0, sumSquares = 0;
};

/// Σ of the power of the photons stored on the room's floor (and of its squares).
FloorPower floorPower(const std::vector<Photon>& photons) {
    FloorPower f;
    for (const Photon& p : photons)
        if (std::abs(p.position.z) < 1e-3f && p.position.x > 0 && p.position.x < 4 &&
            p.position.y > 0 && p.position.y < 4) {
            const double a = p.power.average();
            f.sum += a;
            f.sumSquares += a * a;
        }
    return f;
}

/// The room's tracing: 400k global photons, seed 3, where the camera looks as `index` says.
PhotonTracingOptions roomOptions(const ImportanceIndex& index) {
    PhotonTracingOptions opt;
    opt.globalPhotons = 400000;
    opt.importance = &index;
    opt.seed = 3;
    return opt;
}

TEST(EmissionGuide, GuidedPhotonsKeepThePowerAndGoWhereTheCameraLooks) {
    const Scene scene(parseScene(test::kWindowRoom, "room.json", ".", nullptr));
    const ImportanceIndex index(scene, 4096, 0.2f, 1, false);
    PhotonTracingOptions opt = roomOptions(index);
    const PhotonTracingResult uniform = tracePhotons(scene, opt);
    opt.guideEmission = true;
    const PhotonTracingResult guided = tracePhotons(scene, opt);
    const FloorPower a = floorPower(uniform.global), b = floorPower(guided.global);
    // The floor's power is a sum of photon powers, each photon a rare event: its variance is
    // about Σ power² (compound Poisson); 4σ of the difference of the two independent sums.
    const double sigma = std::sqrt(a.sumSquares + b.sumSquares);
    ASSERT_GT(a.sum, 0);
    EXPECT_NEAR(b.sum, a.sum, 4 * sigma) << "σ " << sigma;
    EXPECT_LT(4 * sigma, 0.25 * a.sum) << a.sum;  // the comparison means something
    // With less variance: Σ power² estimates the sum's variance.
    EXPECT_LT(b.sumSquares, a.sumSquares) << b.sum << " " << a.sumSquares << " " << b.sumSquares;
    // Many more of the stored photons lie where the camera looks.
    const double before = static_cast<double>(uniform.globalNearCamera) / uniform.global.size();
    const double after = static_cast<double>(guided.globalNearCamera) / guided.global.size();
    EXPECT_GT(after, 3 * before) << before << " → " << after;
}

TEST(EmissionGuide, APlanServesLaterCallsWithItsGuidesAndKeepsThePower) {
    // A progressive render plans (and pilots) once: the second call reuses the first call's
    // maps and guides with another seed, its photons as unbiased as a fresh plan's.
    const Scene scene(parseScene(test::kWindowRoom, "room.json", ".", nullptr));
    const ImportanceIndex index(scene, 4096, 0.2f, 1, false);
    PhotonTracingOptions opt = roomOptions(index);
    opt.guideEmission = true;
    EmissionPlan plan;
    opt.plan = &plan;
    const PhotonTracingResult first = tracePhotons(scene, opt);
    ASSERT_TRUE(plan.passes[0].ready);
    ASSERT_EQ(plan.passes[0].guides.size(), 1u);
    const EmissionGuide* guide = plan.passes[0].guides.data();
    EXPECT_EQ(plan.passes[0].emitters.at(0).guide, guide);
    opt.seed = 4;
    const PhotonTracingResult second = tracePhotons(scene, opt);
    EXPECT_EQ(plan.passes[0].guides.data(), guide);  // not planned again
    EXPECT_EQ(second.lights.at(0).global.photonsEmitted, first.lights.at(0).global.photonsEmitted);
    EXPECT_EQ(second.lights.at(0).global.photonPower, first.lights.at(0).global.photonPower);
    EXPECT_NE(second.global.size(), 0u);
    // The reused guide's photons against a fresh plan's at the same seed: the same floor power
    // within 4σ of the two sums (σ² ≈ Σ power², as above); and not the first call's photons.
    opt.plan = nullptr;
    const PhotonTracingResult fresh = tracePhotons(scene, opt);
    const FloorPower a = floorPower(fresh.global), b = floorPower(second.global);
    EXPECT_NEAR(b.sum, a.sum, 4 * std::sqrt(a.sumSquares + b.sumSquares));
    EXPECT_NE(floorPower(first.global).sum, b.sum);
}

}  // namespace
}  // namespace pm
