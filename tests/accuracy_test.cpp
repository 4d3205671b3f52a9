// The photon mapper against the unbiased path tracer on the default Cornell box (issue 3) and
// on a room of thin objects (issue 14).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <optional>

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

TEST(Accuracy, ThinObjectsPhotonMappersMatchThePathTracer) {
    // Stools with 3 cm legs and slatted seats, a grille of slats: a k-nearest disc reaches past
    // their edges. One gather ray per sample that path-traces one more vertex before the map
    // (gather_bounces 1, k = 20) keeps the mean within the 2%; Jensen's gather at
    // k = 100 is −4% in red there (docs/rendering.md). 80 × 64 pixels, 20 blocks.
    auto renderThin = [](Integrator integrator, int spp, uint64_t seed) {
        SceneDescription desc = test::shippedScene("thin-objects.json");
        desc.camera.width = 80;
        desc.camera.height = 64;
        desc.render.integrator = integrator;
        desc.render.spp = spp;
        desc.render.gatherRays = 1;
        desc.render.gatherBounces = 1;
        desc.render.k = 20;
        desc.render.seed = seed;
        Scene scene(std::move(desc));
        return render(scene, Progress::Style::Quiet).image;
    };
    // Seeds of their own: the same seed would share camera samples between the two.
    const Image reference = renderThin(Integrator::Path, 1024, 0);
    const Image photons = renderThin(Integrator::PhotonMap, 64, 1);
    // Noise, measured over seeds: a block's mean has σ ≈ 0.3% in the photon mapper at 64 spp
    // (the seed-to-seed spread of the 20 blocks) and ≈ 0.1% in the reference; 4σ of their
    // difference is 1.3%, and the 2% allows 0.7% of the estimate's own edge bias, the most a
    // block showed (a seat seen edge-on, +1%). The means average the blocks: σ below 0.1%.
    for (const BlockError& b : blockErrors(photons, reference))
        EXPECT_LT(b.relative, 0.02) << "block at (" << b.x << ", " << b.y << ")";
    const ImageComparison c = compareImages(photons, reference);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(c.meanA[i] / c.meanB[i], 1.0, 0.02) << "channel " << i;

    // The default photon mapper (Jensen's gather: 64 rays looking the map up at their first
    // hit, k = 100, precomputed irradiance), whose disc coverage (photon/disc_coverage.h)
    // removes the −4% the disc's reach past the edges gave. Measured over seeds 1 to 4: means
    // within +0.5%, the blocks' spread σ ≈ 1% (the worst block 3.5%); the tolerances are the
    // issue's 2% for the mean and 4σ for a block.
    // Each at the scene's own settings but for the size and seed, against the reference:
    // every block within blockTolerance, the means within meanTolerance.
    auto expectMatches = [&](const char* label, std::optional<Integrator> integrator,
                             double blockTolerance, double meanTolerance) {
        SceneDescription desc = test::shippedScene("thin-objects.json");
        desc.camera.width = 80;
        desc.camera.height = 64;
        desc.render.seed = 1;
        if (integrator) desc.render.integrator = *integrator;
        Scene scene(std::move(desc));
        const Image image = render(scene, Progress::Style::Quiet).image;
        for (const BlockError& b : blockErrors(image, reference))
            EXPECT_LT(b.relative, blockTolerance)
                << label << ", block at (" << b.x << ", " << b.y << ")";
        const ImageComparison c = compareImages(image, reference);
        for (int i = 0; i < 3; ++i)
            EXPECT_NEAR(c.meanA[i] / c.meanB[i], 1.0, meanTolerance) << label << ", channel " << i;
    };
    expectMatches("default settings", std::nullopt, 0.04, 0.02);

    // SPPM, the default integrator, at its defaults (64 passes of 100k photons): each visible
    // point's photons are divided by the part of its disc that its surface covers. Measured
    // over seeds 1 to 4: means within ±0.12%, the worst of the 20 blocks 0.32% to 0.65% (a
    // block's σ about 0.3% with the reference's); 1.5% is 5σ, 0.5% for the means 5σ too.
    // Dividing by the whole disc instead gave −2.3% in red and −5% in the worst block.
    expectMatches("SPPM", Integrator::Sppm, 0.015, 0.005);
}

}  // namespace
}  // namespace pm
