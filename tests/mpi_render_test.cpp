// The renderer on several MPI ranks (run by ctest under mpirun -np 2 and -np 3): the cluster's
// collectives, and photon tracing, the photon mapper and SPPM giving, on every rank count, what
// one process gives. The photons are shared out in whole blocks of fixed random streams and
// gathered in rank order, the camera tiles are each rendered by one rank, and SPPM's deposits
// are integers: so the results are not merely close but equal, and the tests assert equality.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>

#include "distributed/agreement.h"
#include "mpi_test_cluster.h"
#include "photon/photon_tracer.h"
#include "render/renderer.h"
#include "render/sppm.h"
#include "scene/scene.h"
#include "test_scenes.h"

namespace pm {
namespace {

/// The Cornell box (area light, mirror and glass sphere: both maps, irradiance sites), small.
/// 30000 global photons are 8 blocks of 4096: 3 ranks get 3, 3 and 2.
SceneDescription smallCornell() {
    SceneDescription desc = test::shippedScene("cornell-box.json");
    desc.render.integrator = Integrator::PhotonMap;
    desc.camera.width = 48;
    desc.camera.height = 40;
    desc.render.photons = 30000;
    desc.render.causticPhotons = 10000;
    desc.render.spp = 1;
    desc.render.gatherRays = 4;
    desc.render.seed = 7;
    return desc;
}

template <typename T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

TEST(MpiCluster, AllgatherJoinsUnevenSharesInRankOrder) {
    const Cluster& c = test::cluster();
    ASSERT_GT(c.size(), 1) << "run under mpirun -np 2 or more";
    // Rank r gives r + 1 values r: rank 0's one, then rank 1's two, ...
    std::vector<int64_t> mine(static_cast<size_t>(c.rank() + 1), c.rank());
    std::vector<int64_t> all = allgather(c, mine);
    std::vector<int64_t> expected;
    for (int r = 0; r < c.size(); ++r) expected.insert(expected.end(), r + 1, r);
    EXPECT_EQ(all, expected);
    std::vector<int64_t> sum{1, c.rank()};
    c.allreduceSum(sum);
    EXPECT_EQ(sum, (std::vector<int64_t>{c.size(), c.size() * (c.size() - 1) / 2}));
}

TEST(MpiCluster, AgreementNamesTheFailedRanksOnRankZero) {
    const Cluster& c = test::cluster();
    const int last = c.size() - 1;
    try {
        agree(c, c.rank() == last ? "cannot read the scene" : "");
        ADD_FAILURE() << "no rank stopped";
    } catch (const ClusterFailure& e) {
        EXPECT_EQ(c.rank(), 0);
        EXPECT_EQ(std::string(e.what()), "rank " + std::to_string(last) + " of " +
                                             std::to_string(c.size()) + ": cannot read the scene");
    } catch (const ClusterStopped&) {
        EXPECT_NE(c.rank(), 0);
    }
    // One reason on every rank is one line.
    try {
        agree(c, "bad");
    } catch (const ClusterFailure& e) {
        EXPECT_EQ(std::string(e.what()).rfind("ranks 0, 1", 0), 0u) << e.what();
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    } catch (const ClusterStopped&) {
    }
    EXPECT_NO_THROW(agree(c, ""));
}

TEST(MpiPhotons, EveryRankGetsTheSingleProcessPhotonsExactly) {
    const Cluster& c = test::cluster();
    Scene scene(smallCornell());
    PhotonTracingOptions o;
    o.globalPhotons = scene.settings().photons;
    o.causticPhotons = scene.settings().causticPhotons;
    o.seed = 3;
    o.irradianceStride = 4;
    const PhotonTracingResult one = tracePhotons(scene, o);
    const PhotonTracingResult all = tracePhotons(scene, o, &c);
    // n_e and the photon power per light (eq. 1) are the whole budget's.
    ASSERT_EQ(all.lights.size(), one.lights.size());
    int64_t emitted = 0;
    for (size_t l = 0; l < one.lights.size(); ++l) {
        EXPECT_EQ(all.lights[l].global.photonsEmitted, one.lights[l].global.photonsEmitted);
        EXPECT_EQ(all.lights[l].caustic.photonsEmitted, one.lights[l].caustic.photonsEmitted);
        EXPECT_EQ(all.lights[l].global.photonPower, one.lights[l].global.photonPower);
        EXPECT_EQ(all.lights[l].caustic.photonPower, one.lights[l].caustic.photonPower);
        emitted += all.lights[l].global.photonsEmitted;
    }
    EXPECT_EQ(emitted, 30000);
    // The stored photons: the same totals, and the same records in the same order.
    EXPECT_GT(one.global.size(), 10000u);
    EXPECT_GT(one.caustic.size(), 100u);
    EXPECT_EQ(all.global.size(), one.global.size());
    EXPECT_EQ(all.caustic.size(), one.caustic.size());
    EXPECT_TRUE(sameBytes(all.global, one.global));
    EXPECT_TRUE(sameBytes(all.caustic, one.caustic));
    EXPECT_TRUE(sameBytes(all.irradianceSites, one.irradianceSites));
    EXPECT_EQ(all.depthLimited, one.depthLimited);
    EXPECT_EQ(all.invalidPhotons, one.invalidPhotons);
}

TEST(MpiPhotonMapper, ImageOnRankZeroIsTheSingleProcessImage) {
    const Cluster& c = test::cluster();
    Scene scene(smallCornell());
    const RenderResult all = render(scene, Progress::Style::Quiet, nullptr, &c);
    EXPECT_EQ(all.stats.globalMapPhotons > 0, true);
    if (!c.isRoot()) return;
    const RenderResult one = render(scene, Progress::Style::Quiet);
    EXPECT_EQ(all.stats.globalMapPhotons, one.stats.globalMapPhotons);
    EXPECT_EQ(all.stats.causticMapPhotons, one.stats.causticMapPhotons);
    EXPECT_EQ(all.stats.invalidSamples, one.stats.invalidSamples);
    EXPECT_EQ(all.stats.pixelsSkipped, 0);
    EXPECT_TRUE(sameBytes(all.image.pixels, one.image.pixels));
    EXPECT_GT(test::imageMean(one.image), 0.01);
}

TEST(MpiPathTracer, ImageOnRankZeroIsTheSingleProcessImage) {
    // The path tracer shares the camera pass's tiles the same way.
    const Cluster& c = test::cluster();
    SceneDescription desc = smallCornell();
    desc.render.integrator = Integrator::Path;
    Scene scene(std::move(desc));
    const RenderResult all = render(scene, Progress::Style::Quiet, nullptr, &c);
    if (!c.isRoot()) return;
    EXPECT_TRUE(sameBytes(all.image.pixels, render(scene, Progress::Style::Quiet).image.pixels));
}

SppmState runSppm(const Scene& scene, const Cluster* cluster, int passes) {
    SppmRenderer sppm(scene, cluster);
    SppmState st = sppm.initialState();
    SppmControl control;
    control.passes = passes;
    Stats stats;
    sppm.run(st, control, Progress::Style::Quiet, stats);
    return st;
}

TEST(MpiSppm, EveryRanksStateIsTheSingleProcessState) {
    SceneDescription desc = smallCornell();
    desc.render.integrator = Integrator::Sppm;
    desc.render.photonsPerPass = 20000;  // 5 blocks: 3 ranks get 2, 2 and 1
    Scene scene(std::move(desc));
    const SppmState all = runSppm(scene, &test::cluster(), 3);
    const SppmState one = runSppm(scene, nullptr, 3);
    EXPECT_EQ(all.pass, 3);
    EXPECT_TRUE(all == one);
    double flux = 0;
    for (const auto& f : one.flux) flux += f[0];
    EXPECT_GT(flux, 0);
}

TEST(MpiSppm, OneRankCancellingStopsEveryRankAtTheSamePass) {
    // Rank 1's flag alone is set: without the agreement rank 0 would wait for it in the pass's
    // reduction forever (the test's timeout).
    const Cluster& c = test::cluster();
    SceneDescription desc = smallCornell();
    desc.render.photonsPerPass = 4096;
    Scene scene(std::move(desc));
    SppmRenderer sppm(scene, &c);
    SppmState st = sppm.initialState();
    std::atomic<bool> cancel{c.rank() == 1};
    SppmControl control;
    control.passes = 5;
    control.cancel = &cancel;
    Stats stats;
    sppm.run(st, control, Progress::Style::Quiet, stats);
    EXPECT_EQ(st.pass, 0);
}

// The furnace of Sppm.FurnaceWithinOnePercent (tests/sppm_test.cpp), under this job's ranks:
// the state is the single process's (above), so the same bounds hold: seeds 0..3 at 64 passes
// give means within 0.2% of L = 1 (σ ≈ 0.1%) and 16×16 blocks within 3% (σ ≈ 0.6%).
TEST(MpiSppm, FurnaceWithinOnePercent) {
    SceneDescription desc = test::shippedScene("furnace.json");
    desc.render.photonsPerPass = 20000;
    Scene scene(std::move(desc));
    SppmRenderer sppm(scene, &test::cluster());
    SppmState st = sppm.initialState();
    SppmControl control;
    control.passes = 64;
    Stats stats;
    sppm.run(st, control, Progress::Style::Quiet, stats);
    const Image image = sppm.image(st);
    EXPECT_NEAR(test::imageMean(image), 1.0, 0.01);
    for (int by = 0; by < image.height / 16; ++by)
        for (int bx = 0; bx < image.width / 16; ++bx)
            EXPECT_NEAR(test::blockMean(image, bx, by), 1.0, 0.03)
                << "block (" << bx << ", " << by << ")";
}

}  // namespace
}  // namespace pm
