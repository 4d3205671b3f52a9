// The photon mapper against the unbiased path tracer on the default Cornell box (issue 3).
#include <gtest/gtest.h>

#include <cmath>

#include "core/image_compare.h"
#include "default_scene.h"
#include "io/scene_json.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "test_scenes.h"

namespace pm {
namespace {

Image renderDefault(Integrator integrator, int spp) {
    SceneDescription desc = parseScene(kDefaultSceneJson, "cornell-box.json", ".", nullptr);
    desc.camera.width = desc.camera.height = 64;
    desc.render.integrator = integrator;
    desc.render.spp = spp;
    Scene scene(std::move(desc));
    return render(scene, Progress::Style::Quiet).image;
}

TEST(Accuracy, CornellBoxFullModeMatchesThePathTracer) {
    // The tolerances are the accuracy requirement (means within 2% per channel, every
    // 16×16 block within 10%), judged away from the light: blocks that see the light source
    // (reference mean above 1, the walls' radiance stays below) depend on how each integrator
    // antialiases its edge. The reference's own noise at 1024 spp is ~0.5% per block and ~0.1%
    // on the means, well inside them.
    Image reference = renderDefault(Integrator::Path, 1024);
    Image photons = renderDefault(Integrator::PhotonMap, 4);
    RGB sumA, sumB;
    int used = 0;
    for (const BlockError& b : blockErrors(photons, reference)) {
        if (b.meanB > 1.0) continue;
        ++used;
        EXPECT_LT(b.relative, 0.10) << "block at (" << b.x << ", " << b.y << ")";
        for (int y = b.y; y < b.y + kCompareBlockSize; ++y)
            for (int x = b.x; x < b.x + kCompareBlockSize; ++x) {
                sumA += photons.at(x, y);
                sumB += reference.at(x, y);
            }
    }
    EXPECT_GE(used, 14);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sumA[c] / sumB[c], 1.0, 0.02) << "channel " << c;
}

}  // namespace
}  // namespace pm
