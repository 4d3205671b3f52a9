// Interrupting a render (render/renderer.h: the cancel flag SIGINT and SIGTERM set): finished
// tiles are kept exactly, tiles not started stay black and are counted.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "render/renderer.h"
#include "scene/scene.h"
#include "test_scenes.h"

namespace pm {
namespace {

SceneDescription smallCornell() {
    SceneDescription desc = test::shippedScene("cornell-box.json");
    desc.render.integrator = Integrator::PhotonMap;
    desc.camera.width = desc.camera.height = 96;
    desc.render.photons = 20000;
    desc.render.causticPhotons = 10000;
    desc.render.spp = 2;
    desc.render.gatherRays = 16;
    return desc;
}

TEST(Interruption, CancelledBeforeTheCameraPassLeavesEveryPixelBlackAndCounted) {
    Scene scene(smallCornell());
    std::atomic<bool> cancel{true};
    RenderResult r = render(scene, Progress::Style::Quiet, &cancel);
    EXPECT_EQ(r.stats.pixelsSkipped, 96 * 96);
    for (const RGB& p : r.image.pixels) ASSERT_TRUE(p.isBlack());
    EXPECT_GT(r.stats.globalMapPhotons, 0);  // the maps were built all the same
}

TEST(Interruption, FinishedTilesEqualTheUninterruptedRender) {
    Scene scene(smallCornell());
    RenderResult full = render(scene, Progress::Style::Quiet);
    std::atomic<bool> cancel{false};
    std::thread stopper([&cancel] {
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        cancel = true;
    });
    RenderResult cut = render(scene, Progress::Style::Quiet, &cancel);
    stopper.join();
    // Whenever the flag arrived: each pixel is either the uninterrupted one, bit for bit, or
    // black (a skipped tile's), and pixelsSkipped counts the skipped ones among the black.
    int64_t black = 0, lost = 0;
    for (size_t i = 0; i < full.image.pixels.size(); ++i) {
        const RGB& c = cut.image.pixels[i];
        EXPECT_TRUE(c == full.image.pixels[i] || c.isBlack()) << "pixel " << i;
        black += c.isBlack();
        lost += c.isBlack() && !full.image.pixels[i].isBlack();
    }
    EXPECT_GE(cut.stats.pixelsSkipped, lost);
    EXPECT_LE(cut.stats.pixelsSkipped, black);
}

}  // namespace
}  // namespace pm
