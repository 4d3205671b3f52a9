#include "render/progressive.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "core/error.h"
#include "core/parallel.h"
#include "core/peak_memory.h"
#include "core/rng.h"
#include "distributed/cluster.h"
#include "render/memory_estimate.h"
#include "scene/scene.h"

namespace pm {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Adds one pass's stats to the run's: times and counts summed, the maps' sizes the last pass's.
void accumulate(Stats& run, const Stats& pass) {
    run.lights = pass.lights;
    run.emissiveMedia = pass.emissiveMedia;
    run.globalMapPhotons = pass.globalMapPhotons;
    run.globalNearCamera = pass.globalNearCamera;
    run.causticMapPhotons = pass.causticMapPhotons;
    run.irradiancePoints = pass.irradiancePoints;
    run.photonsDepthLimited += pass.photonsDepthLimited;
    run.invalidPhotons += pass.invalidPhotons;
    run.invalidSamples += pass.invalidSamples;
    run.photonTracingSeconds += pass.photonTracingSeconds;
    run.mapBuildSeconds += pass.mapBuildSeconds;
    run.irradianceSeconds += pass.irradianceSeconds;
    run.cameraSeconds += pass.cameraSeconds;
}

}  // namespace

float progressiveRadiusScale(int pass, float alpha) {
    double r2 = 1;
    for (int i = 1; i <= pass; ++i) r2 *= (i + double{alpha}) / (i + 1);
    return static_cast<float>(std::sqrt(r2));
}

namespace {
/// Fewest photons a progressive pass's k-nearest estimate keeps (fewer make its own bias,
/// m / (m − 1), large).
constexpr int kMinPhotons = 8;
}  // namespace

RenderSettings passSettings(const RenderSettings& settings, int pass) {
    RenderSettings s = settings;
    if (pass == 0) return s;
    s.seed = streamId(settings.seed, static_cast<uint64_t>(pass));
    const float scale = progressiveRadiusScale(pass, settings.alpha);
    s.maxRadius *= scale;
    // The caustic map's radius follows the global one's unless set.
    s.causticMaxRadius = settings.causticMaxRadius.value_or(0.25f * settings.maxRadius) * scale;
    // A k-nearest estimate's radius follows √k on a given density: k shrinks with r², down to
    // kMinPhotons, so that the estimates' own radius shrinks too, not only their limit.
    auto shrink = [&](int k) {
        return std::max(std::min(k, kMinPhotons),
                        static_cast<int>(std::lround(static_cast<float>(k) * scale * scale)));
    };
    s.k = shrink(settings.k);
    if (settings.causticK)
        s.causticK = shrink(*settings.causticK);
    else
        s.causticK = shrink(std::max(1, settings.k / 2));
    return s;
}

RenderResult renderProgressive(const Scene& scene, const ProgressiveControl& control,
                               Progress::Style progressStyle, const Cluster* clusterOrNull) {
    const LocalCluster local;
    const Cluster& cluster = clusterOrNull ? *clusterOrNull : local;
    if (scene.settings().integrator == Integrator::Sppm)
        throw Error("renderProgressive: SPPM runs its own passes (render/sppm.h)");
    if (control.passes < 1) throw Error("a progressive render needs at least one pass");
    checkMemory(scene, scene.settings().maxMemoryBytes);
    if (!cluster.isRoot()) progressStyle = Progress::Style::Quiet;
    const auto t0 = std::chrono::steady_clock::now();
    auto lastSnapshot = t0;
    const int w = scene.camera().width(), h = scene.camera().height();
    const size_t pixels = static_cast<size_t>(w) * h;
    // The passes' sum in double: many passes of small values lose no precision, and the sum's
    // order is the passes' order whatever the threads.
    std::vector<std::array<double, 3>> sum(pixels, {0, 0, 0});
    auto mean = [&](int passes) {
        Image image(w, h);
        parallelFor(pixels, [&](size_t i) {
            for (int c = 0; c < 3; ++c) image.pixels[i][c] = static_cast<float>(sum[i][c] / passes);
        });
        return image;
    };

    RenderResult result;
    constexpr int64_t kParts = 1000000;  // the bar's fraction, in millionths
    // One pass alone shows its own stages; several show one bar over the passes.
    const bool single = control.passes == 1 && !control.seconds;
    Progress progress(single ? Progress::Style::Quiet : progressStyle, "render", kParts);
    int64_t shown = 0;
    int done = 0;
    // The passes differ in their seed only: one emission plan (and one pilot) for all.
    EmissionPlan plan;
    while (done < control.passes) {
        bool stop = control.seconds && done > 0 && secondsSince(t0) >= *control.seconds;
        stop = stop || (done > 0 && control.cancel && control.cancel->load());
        // The ranks' clocks and signals differ: all stop if one would, so none waits alone.
        if (cluster.size() > 1) {
            std::array<double, 1> any{stop ? 1.0 : 0.0};
            cluster.allreduceMax(any);
            stop = any[0] > 0;
        }
        if (stop) break;
        const RenderSettings s = passSettings(scene.settings(), done);
        Stats stats;
        const auto tp = std::chrono::steady_clock::now();
        const Progress::Style inner = single ? progressStyle : Progress::Style::Quiet;
        const PhotonMaps maps = s.integrator == Integrator::PhotonMap
                                    ? buildPhotonMaps(scene, s, stats, &cluster, &plan)
                                    : PhotonMaps{};
        const auto tc = std::chrono::steady_clock::now();
        Image image = renderImage(scene, s, maps, inner, stats, control.cancel, &cluster);
        stats.cameraSeconds = secondsSince(tc);
        if (stats.pixelsSkipped > 0 && done > 0) break;  // interrupted: keep the complete ones
        accumulate(result.stats, stats);
        result.stats.pixelsSkipped = stats.pixelsSkipped;
        for (size_t i = 0; i < pixels; ++i)
            for (int c = 0; c < 3; ++c) sum[i][c] += image.pixels[i][c];
        ++done;
        if (stats.pixelsSkipped > 0) break;  // the first pass, interrupted

        double fraction = static_cast<double>(done) / control.passes;
        const double elapsed = secondsSince(t0);
        if (control.seconds) fraction = std::max(fraction, elapsed / *control.seconds);
        if (!single) {
            char detail[96];
            if (control.passes < std::numeric_limits<int>::max())
                std::snprintf(detail, sizeof detail, "pass %d/%d, %.2f s per pass", done,
                              control.passes, secondsSince(tp));
            else
                std::snprintf(detail, sizeof detail, "pass %d, %.2f s per pass", done,
                              secondsSince(tp));
            progress.setDetail(detail);
        }
        const auto parts = static_cast<int64_t>(std::min(1.0, fraction) * kParts);
        progress.advance(parts - shown);
        shown = parts;
        if (control.onSnapshot && control.snapshotSeconds > 0 &&
            secondsSince(lastSnapshot) >= control.snapshotSeconds) {
            control.onSnapshot(mean(done), done);
            lastSnapshot = std::chrono::steady_clock::now();
        }
    }
    progress.finish();
    result.stats.passes = done;
    result.image = mean(done);
    result.stats.totalSeconds = secondsSince(t0);
    result.stats.peakMemoryBytes = peakMemoryBytes();
    return result;
}

}  // namespace pm
