#include "render/renderer.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <span>
#include <type_traits>
#include <vector>

#include "core/parallel.h"
#include "core/peak_memory.h"
#include "core/rng.h"
#include "distributed/cluster.h"
#include "photon/photon_tracer.h"
#include "render/light_tracer.h"
#include "render/memory_estimate.h"
#include "render/path_integrator.h"
#include "render/photon_integrator.h"
#include "render/progressive.h"
#include "render/sppm.h"
#include "scene/scene.h"

namespace pm {
namespace {

constexpr int kTileSize = 16;
constexpr uint64_t kCameraStream = 3;
constexpr int kIrradianceStride = 4;     ///< Christensen: irradiance at every 4th global photon
constexpr int kImportancePaths = 16384;  ///< camera paths that find where the camera looks

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

PhotonMaps buildPhotonMaps(const Scene& scene, Stats& stats, const Cluster* cluster) {
    return buildPhotonMaps(scene, scene.settings(), stats, cluster);
}

PhotonMaps buildPhotonMaps(const Scene& scene, const RenderSettings& s, Stats& stats,
                           const Cluster* cluster, EmissionPlan* plan) {
    PhotonTracingOptions opt;
    opt.globalPhotons = s.photons;
    // Photons mode reads the global map only.
    opt.causticPhotons = s.mode == RenderMode::Full ? s.causticPhotons : 0;
    opt.projectionMaps = s.projectionMaps;
    opt.projectionResolution = s.projectionResolution;
    opt.maxDepth = s.maxDepth;
    opt.seed = s.seed;
    const bool precompute =
        s.mode == RenderMode::Full && s.gatherRaysPerHit() > 0 && s.precomputeIrradiance;
    opt.irradianceStride = precompute ? kIrradianceStride : 0;
    // Where the camera looks, for the photons' statistics and the guided emission.
    const ImportanceIndex importance(scene, kImportancePaths, s.maxRadius, s.seed,
                                     s.mode == RenderMode::Full && s.gatherRaysPerHit() > 0);
    opt.importance = &importance;
    opt.guideEmission = s.guidesEmission(Integrator::PhotonMap);
    opt.plan = plan;

    auto t0 = std::chrono::steady_clock::now();
    PhotonTracingResult traced = tracePhotons(scene, opt, cluster);
    stats.photonTracingSeconds = secondsSince(t0);
    setEmissionStats(scene, traced.lights, stats);
    stats.photonsDepthLimited = traced.depthLimited;
    stats.invalidPhotons = traced.invalidPhotons;

    auto t1 = std::chrono::steady_clock::now();
    PhotonMaps maps;
    maps.global.append(std::move(traced.global));
    maps.caustic.append(std::move(traced.caustic));
    maps.volume.append(std::move(traced.volume));
    maps.global.build();
    maps.caustic.build();
    maps.volume.build();
    stats.mapBuildSeconds = secondsSince(t1);
    if (!traced.irradianceSites.empty()) {
        auto t2 = std::chrono::steady_clock::now();
        // For gather rays from a camera ray's first hit: the photon's path may have all but
        // that hit's event. Gathers after mirrors and glass use the sites too (estimating
        // from the photons with a lower limit made water-caustic's pass 7 times as long), so
        // their longest paths pass max_depth by those bounces.
        maps.irradiance = IrradianceMap(maps.global, traced.irradianceSites,
                                        globalEstimateOptions(s).withMaxPhotonDepth(s.maxDepth - 1),
                                        cluster, &scene);
        stats.irradianceSeconds = secondsSince(t2);
        stats.irradiancePoints = static_cast<int64_t>(maps.irradiance.size());
    }
    stats.globalMapPhotons = static_cast<int64_t>(maps.global.size());
    stats.globalNearCamera = traced.globalNearCamera;
    stats.causticMapPhotons = static_cast<int64_t>(maps.caustic.size());
    return maps;
}

namespace {

/// The camera loop both integrators share. `makeTileLi()` is called once per tile and returns
/// a callable RGB(const Ray&, Rng&) holding that tile's own scratch memory. A sample that comes
/// out NaN or infinite is dropped here, where every integrator's samples pass, and counted in
/// stats.invalidSamples: one bad path must not turn a pixel (or a bloom filter) into NaN.
/// The cluster's ranks take the tiles along diagonals (tile (tx, ty) to rank (tx + ty) mod
/// size; a checkerboard on two): tiles next to each other cost about the same, so each rank
/// gets an even share of every row, column and region of the image, whatever its width
/// (docs/distributed.md measures it against a perfect split); rank 0 sums the images.
template <typename MakeTileLi>
Image cameraPass(const Scene& scene, const RenderSettings& s, Progress::Style progressStyle,
                 const MakeTileLi& makeTileLi, Stats& stats, const std::atomic<bool>* cancel,
                 const Cluster& cluster) {
    const Camera& camera = scene.camera();
    const PixelFilter& filter = scene.filter();
    const int w = camera.width(), h = camera.height();
    Image image(w, h);
    const int tilesX = (w + kTileSize - 1) / kTileSize, tilesY = (h + kTileSize - 1) / kTileSize;
    std::vector<int> tiles;
    for (int t = 0; t < tilesX * tilesY; ++t)
        if ((t % tilesX + t / tilesX) % cluster.size() == cluster.rank()) tiles.push_back(t);
    int64_t myPixels = 0;
    for (int t : tiles)
        myPixels += static_cast<int64_t>(std::min(kTileSize, w - t % tilesX * kTileSize)) *
                    std::min(kTileSize, h - t / tilesX * kTileSize);
    Progress progress(progressStyle, "camera pass", myPixels);
    const int side = static_cast<int>(std::sqrt(static_cast<float>(s.spp)));
    std::atomic<int64_t> invalid{0}, skipped{0};

    parallelForEachTask(tiles.size(), [&](size_t ti) {
        const int x0 = tiles[ti] % tilesX * kTileSize, y0 = tiles[ti] / tilesX * kTileSize;
        const int x1 = std::min(w, x0 + kTileSize), y1 = std::min(h, y0 + kTileSize);
        const int64_t tilePixels = static_cast<int64_t>(x1 - x0) * (y1 - y0);
        // Interrupted: tiles not yet started stay black (finished ones are kept).
        if (cancel && cancel->load(std::memory_order_relaxed)) {
            skipped.fetch_add(tilePixels, std::memory_order_relaxed);
            progress.advance(tilePixels);
            return;
        }
        auto Li = makeTileLi();
        for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
                // Each pixel has its own stream: the image does not depend on scheduling.
                uint64_t pixel = static_cast<uint64_t>(y) * static_cast<uint64_t>(w) + x;
                Rng rng(s.seed, streamId(kCameraStream, pixel));
                // Σ w L / Σ w over the pixel's filter-distributed samples (pbrt-v4's film).
                RGB sum;
                float weights = 0;
                for (int i = 0; i < s.spp; ++i) {
                    // Jittered: the first ⌊√spp⌋² samples are stratified over the square the
                    // filter's sampler warps onto its footprint.
                    float jx = rng.uniform(), jy = rng.uniform();
                    if (i < side * side) {
                        const auto column = i % side, row = i / side;  // jittered stratum
                        jx = (static_cast<float>(column) + jx) / static_cast<float>(side);
                        jy = (static_cast<float>(row) + jy) / static_cast<float>(side);
                    }
                    const PixelFilter::Sample fs = filter.sample({jx, jy});
                    // A thin lens draws its point (a pinhole draws nothing more).
                    float lu = 0.5f, lv = 0.5f;
                    if (!camera.isPinhole()) lu = rng.uniform(), lv = rng.uniform();
                    Ray ray =
                        camera.generateRay(static_cast<float>(x) + (0.5f + fs.offset.x),
                                           static_cast<float>(y) + (0.5f + fs.offset.y), lu, lv);
                    RGB L = Li(ray, rng);
                    // A dropped sample counts as black: it keeps its weight.
                    weights += fs.weight;
                    if (L.isFinite())
                        sum += L * fs.weight;
                    else
                        invalid.fetch_add(1, std::memory_order_relaxed);
                }
                image.at(x, y) = weights != 0 ? sum / weights : RGB(0.0f);
            }
        }
        progress.advance(tilePixels);
    });
    progress.finish();
    std::array<int64_t, 2> counts{invalid.load(), skipped.load()};
    cluster.allreduceSum(counts);
    stats.invalidSamples += counts[0];
    stats.pixelsSkipped += counts[1];
    // Every pixel is some one rank's, zero on the others: the sum is that rank's value exactly.
    static_assert(std::is_standard_layout_v<RGB> && sizeof(RGB) == 3 * sizeof(float));
    cluster.reduceSumToRoot(
        std::span(reinterpret_cast<float*>(image.pixels.data()), 3 * image.pixels.size()));
    return image;
}

}  // namespace

Image renderImage(const Scene& scene, const PhotonMaps& maps, Progress::Style progress,
                  Stats& stats, const std::atomic<bool>* cancel, const Cluster* cluster) {
    return renderImage(scene, scene.settings(), maps, progress, stats, cancel, cluster);
}

Image renderImage(const Scene& scene, const RenderSettings& s, const PhotonMaps& maps,
                  Progress::Style progress, Stats& stats, const std::atomic<bool>* cancel,
                  const Cluster* clusterOrNull) {
    const LocalCluster local;
    const Cluster& cluster = clusterOrNull ? *clusterOrNull : local;
    if (!cluster.isRoot()) progress = Progress::Style::Quiet;
    if (s.integrator == Integrator::Light) {
        return traceLightImage(scene, s, progress, stats);
    }
    if (s.integrator == Integrator::Sppm) {
        return renderSppm(scene, progress, stats, &cluster);
    }
    if (s.integrator == Integrator::Path) {
        PathIntegrator path(scene, s);
        return cameraPass(
            scene, s, progress,
            [&path] { return [&path](const Ray& ray, Rng& rng) { return path.Li(ray, rng); }; },
            stats, cancel, cluster);
    }
    PhotonIntegrator photon(scene, maps.global, maps.caustic, maps.irradiance, s, &maps.volume);
    return cameraPass(
        scene, s, progress,
        [&photon] {
            return [&photon, scratch = EstimateScratch()](const Ray& ray, Rng& rng) mutable {
                return photon.Li(ray, rng, scratch);
            };
        },
        stats, cancel, cluster);
}

RenderResult render(const Scene& scene, Progress::Style progress, const std::atomic<bool>* cancel,
                    const Cluster* cluster) {
    if (scene.settings().integrator != Integrator::Sppm) {
        // The progressive renderer (render/progressive.h); its pass 0 is the one-pass image.
        ProgressiveControl control;
        control.passes = scene.settings().passCount();
        control.cancel = cancel;
        return renderProgressive(scene, control, progress, cluster);
    }
    checkMemory(scene, scene.settings().maxMemoryBytes);
    auto t0 = std::chrono::steady_clock::now();
    RenderResult result;
    result.image = renderImage(scene, PhotonMaps{}, progress, result.stats, cancel, cluster);
    result.stats.cameraSeconds = secondsSince(t0);
    result.stats.totalSeconds = secondsSince(t0);
    result.stats.peakMemoryBytes = peakMemoryBytes();
    return result;
}

}  // namespace pm
