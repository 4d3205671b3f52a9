// Progressive rendering (render/progressive.h): passes averaged, the radius schedule, error that
// falls with the passes, determinism, and stopping by budget and by cancellation.
#include "render/progressive.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/image_compare.h"
#include "scene/scene.h"
#include "test_scenes.h"

namespace pm {
namespace {

/// A shipped scene at size² pixels with few photons, one sample and four gather rays a pixel:
/// these tests are about passes, not one pass's quality.
Scene smallScene(const std::string& name, Integrator integrator, int size) {
    SceneDescription desc = test::shippedScene(name);
    desc.camera.width = desc.camera.height = size;
    desc.render.integrator = integrator;
    desc.render.photons = 20000;
    desc.render.causticPhotons = std::min<int64_t>(desc.render.causticPhotons, 10000);
    desc.render.spp = 1;
    desc.render.gatherRays = 4;
    return Scene(std::move(desc));
}

RenderResult progressive(const Scene& scene, int passes) {
    ProgressiveControl control;
    control.passes = passes;
    return renderProgressive(scene, control, Progress::Style::Quiet);
}

TEST(Progressive, RadiusScheduleIsKnausAndZwickers) {
    // r²_{i+1} = r²_i (i + α) / (i + 1): pass 0 keeps r_1; the squares' ratios are exact.
    const float alpha = 2.0f / 3.0f;
    EXPECT_EQ(progressiveRadiusScale(0, alpha), 1.0f);
    for (int p = 1; p < 50; ++p) {
        const double a = progressiveRadiusScale(p - 1, alpha), b = progressiveRadiusScale(p, alpha);
        EXPECT_NEAR(b * b / (a * a), (p + alpha) / (p + 1.0), 1e-6) << "pass " << p;
    }
    // The product behaves as Γ-function ratios: r_p² ~ Γ(2) p^(α−1) / Γ(1 + α) for large p.
    const double p = 10000;
    EXPECT_NEAR(std::pow(progressiveRadiusScale(10000, alpha), 2.0),
                std::pow(p, alpha - 1) / std::tgamma(1 + alpha), 1e-3);
    // Later passes keep their own seed; the caustic radius follows the global one.
    RenderSettings s;
    s.maxRadius = 0.2f;
    const RenderSettings s3 = passSettings(s, 3);
    EXPECT_NE(s3.seed, s.seed);
    EXPECT_FLOAT_EQ(s3.maxRadius, 0.2f * progressiveRadiusScale(3, s.alpha));
    EXPECT_FLOAT_EQ(*s3.causticMaxRadius, 0.05f * progressiveRadiusScale(3, s.alpha));
    // k follows r² (k = 100, caustic k 50 by default), never below 8.
    const float r2 = std::pow(progressiveRadiusScale(3, s.alpha), 2.0f);
    EXPECT_EQ(s3.k, static_cast<int>(std::lround(100 * r2)));
    EXPECT_EQ(*s3.causticK, static_cast<int>(std::lround(50 * r2)));
    EXPECT_EQ(passSettings(s, 1 << 20).k, 8);
    EXPECT_EQ(passSettings(s, 0).seed, s.seed);
}

TEST(Progressive, OnePassIsTheRenderAndPassesAreDeterministic) {
    const Scene scene = smallScene("cornell-box.json", Integrator::PhotonMap, 32);
    Stats stats;
    const PhotonMaps maps = buildPhotonMaps(scene, stats);
    const Image direct = renderImage(scene, maps, Progress::Style::Quiet, stats);
    EXPECT_EQ(progressive(scene, 1).image.pixels, direct.pixels);
    const RenderResult three = progressive(scene, 3);
    EXPECT_EQ(three.stats.passes, 3);
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    EXPECT_EQ(progressive(scene, 3).image.pixels, three.image.pixels);
}

/// RMSE of the image after `passes` against `reference`.
double rmseAfter(const Scene& scene, int passes, const Image& reference) {
    return compareImages(progressive(scene, passes).image, reference).rmse;
}

TEST(Progressive, ErrorFallsWithThePasses) {
    // Four passes average four independent estimates: the noise's RMSE halves. Against a
    // reference of 64 passes (whose own noise adds 1/64 of one pass's variance), the ratio
    // is √((1/4 + 1/64) / (1 + 1/64)) = 0.51 when the error is all noise; the issue asks ≤ 0.6.
    // The furnace (scenes/furnace.json) has no estimate bias to stop it: the photon mapper's
    // estimates and the path tracer's samples are both noise there.
    for (Integrator integrator : {Integrator::Path, Integrator::PhotonMap}) {
        SceneDescription desc = test::shippedScene("furnace.json");
        desc.camera.width = desc.camera.height = 16;
        desc.render.integrator = integrator;
        desc.render.mode = RenderMode::Photons;  // the global map's estimate alone: its noise
        desc.render.photons = 20000;
        const Scene scene(std::move(desc));
        const Image reference = progressive(scene, 64).image;
        const double one = rmseAfter(scene, 1, reference), four = rmseAfter(scene, 4, reference);
        EXPECT_LT(four, 0.6 * one) << (integrator == Integrator::Path ? "path" : "photon map");
    }
}

TEST(Progressive, BudgetAndCancellationStopAfterACompletePass) {
    const Scene scene = smallScene("cornell-box.json", Integrator::Path, 16);
    // A budget already spent after the first pass: exactly one pass, whatever the load.
    ProgressiveControl control;
    control.passes = 1000;
    control.seconds = 1e-9;
    EXPECT_EQ(renderProgressive(scene, control, Progress::Style::Quiet).stats.passes, 1);
    // Cancelled from the second snapshot on: the image is the mean of the two passes done.
    std::atomic<bool> cancel{false};
    int snapshots = 0;
    control.seconds.reset();
    control.cancel = &cancel;
    control.snapshotSeconds = 1e-9;
    control.onSnapshot = [&](const Image&, int passes) {
        ++snapshots;
        if (passes == 2) cancel = true;
    };
    const RenderResult r = renderProgressive(scene, control, Progress::Style::Quiet);
    EXPECT_EQ(r.stats.passes, 2);
    EXPECT_EQ(snapshots, 2);
    EXPECT_EQ(r.stats.pixelsSkipped, 0);
    EXPECT_EQ(r.image.pixels, progressive(scene, 2).image.pixels);
}

}  // namespace
}  // namespace pm
