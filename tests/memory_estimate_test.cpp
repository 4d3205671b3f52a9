// The memory estimate that guards a render before it allocates (render/memory_estimate.h).
#include "render/memory_estimate.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "core/peak_memory.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "test_scenes.h"

namespace pm {
namespace {

TEST(MemoryEstimate, FormatsBytesInDecimalUnits) {
    EXPECT_EQ(formatBytes(512), "512 B");
    EXPECT_EQ(formatBytes(1500), "1.5 kB");
    EXPECT_EQ(formatBytes(3.2e9), "3.2 GB");
}

TEST(MemoryEstimate, GrowsWithThePhotonsAndCoversWhatTheyTake) {
    SceneDescription desc = test::shippedScene("cornell-box.json");
    desc.render.integrator = Integrator::PhotonMap;
    desc.camera.width = desc.camera.height = 32;
    desc.render.photons = 100000;
    desc.render.causticPhotons = 50000;
    Scene scene(desc);
    MemoryEstimate e = estimateMemory(scene);
    Stats stats;
    PhotonMaps maps = buildPhotonMaps(scene, stats);
    // The maps actually hold (32 B each) no more than the estimate allows for them.
    const double stored = static_cast<double>(maps.global.size() + maps.caustic.size()) * 32;
    EXPECT_GT(static_cast<double>(e.bytes), stored);
    EXPECT_LT(static_cast<double>(e.bytes), 20 * stored);  // and is not absurdly above it
    desc.render.photons *= 10;
    EXPECT_GT(estimateMemory(Scene(desc)).bytes, 5 * e.bytes);
}

TEST(MemoryEstimate, SppmCountsItsPixelStateAndDeposits) {
    SceneDescription desc = test::shippedScene("cornell-box.json");
    desc.camera.width = desc.camera.height = 2048;
    MemoryEstimate e = estimateMemory(Scene(desc));
    // Per pixel, what SppmRenderer keeps: 128 B of state and visible point, then the pass's
    // deposits (4 int64) and their sum over the cluster (4 more): 192 B.
    EXPECT_GE(static_cast<double>(e.bytes), 2048.0 * 2048 * 192);
    EXPECT_NE(e.breakdown.find("SPPM deposits"), std::string::npos) << e.breakdown;
}

TEST(MemoryEstimate, RefusedBeforeAnyAllocation) {
    SceneDescription desc = test::shippedScene("cornell-box.json");
    desc.render.integrator = Integrator::PhotonMap;
    desc.render.photons = int64_t{1} << 31;
    Scene scene(std::move(desc));
    const size_t before = peakMemoryBytes();
    try {
        render(scene, Progress::Style::Quiet);
        FAIL() << "rendered 2^31 photons";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("needs an estimated"), std::string::npos) << m;
        EXPECT_NE(m.find("global photons"), std::string::npos) << m;
        EXPECT_NE(m.find("lower --photons"), std::string::npos) << m;
    }
    // Nothing of the ~100 GB was touched: the peak grew by less than 64 MB.
    EXPECT_LT(peakMemoryBytes(), before + (size_t{64} << 20));
}

TEST(MemoryEstimate, ExplicitLimitIsNamed) {
    SceneDescription desc = test::shippedScene("cornell-box.json");
    desc.render.maxMemoryBytes = 1000;
    Scene scene(std::move(desc));
    EXPECT_THROW(
        {
            try {
                checkMemory(scene, scene.settings().maxMemoryBytes);
            } catch (const Error& e) {
                EXPECT_NE(std::string(e.what()).find("allowed by --max-memory"), std::string::npos);
                throw;
            }
        },
        Error);
    EXPECT_NO_THROW(checkMemory(scene, uint64_t{1} << 40));
}

}  // namespace
}  // namespace pm
