// Photon tracing, the Embree ceiling it runs under, and the camera pass, all on the built-in
// default scene (scenes/cornell-box.json). Figures and commands: docs/performance.md.
// Rates are per wall-clock second; the CPU column is the whole process's CPU time, which shows
// when other work on the machine took cores away from a run.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <filesystem>
#include <memory>
#include <vector>

#include "core/rng.h"
#include "core/sampling.h"
#include "default_scene.h"
#include "io/scene_json.h"
#include "photon/photon_tracer.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace pm {
namespace {

SceneDescription defaultDescription() {
    return parseScene(kDefaultSceneJson, "<built-in>", std::filesystem::current_path(), nullptr);
}

const Scene& defaultScene() {
    static const Scene scene(defaultDescription());
    return scene;
}

/// Limits oneTBB to one worker when range(last) is 1 (the single-threaded variants).
std::unique_ptr<tbb::global_control> threadLimit(const benchmark::State& state, int arg) {
    if (state.range(arg) != 1) return nullptr;
    return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, 1);
}

/// tracePhotons as buildPhotonMaps calls it in full mode: args are the global and caustic photon
/// counts and 1 for one thread (0: all cores). Items are photon paths (emitted photons, both
/// passes).
void BM_TracePhotons(benchmark::State& state) {
    const Scene& scene = defaultScene();
    auto limit = threadLimit(state, 2);
    const RenderSettings& s = scene.settings();
    PhotonTracingOptions opt;
    opt.globalPhotons = state.range(0);
    opt.causticPhotons = state.range(1);
    opt.projectionMaps = s.projectionMaps;
    opt.projectionResolution = s.projectionResolution;
    opt.maxDepth = s.maxDepth;
    opt.irradianceStride = 4;  // the renderer's, with precomputed irradiance (full mode)
    size_t stored = 0;
    for (auto _ : state) {
        PhotonTracingResult r = tracePhotons(scene, opt);
        stored += r.global.size() + r.caustic.size();
        benchmark::DoNotOptimize(r.global.data());
        ++opt.seed;
    }
    const auto paths = static_cast<double>(opt.globalPhotons + opt.causticPhotons);
    state.SetItemsProcessed(state.iterations() * (opt.globalPhotons + opt.causticPhotons));
    // Every diffuse hit of a global path is stored, so stored / path is (for global-only runs)
    // the mean number of diffuse hits per path: a lower bound on the rays it cast.
    state.counters["stored/path"] =
        static_cast<double>(stored) / (paths * static_cast<double>(state.iterations()));
}

/// 2^20 incoherent rays: origins uniform in the box's interior, directions uniform.
const std::vector<Ray>& randomRays() {
    static const std::vector<Ray> rays = [] {
        const Bounds3& b = defaultScene().bounds();
        const Vec3 lo = b.lo + b.diagonal() * 0.01f, size = b.diagonal() * 0.98f;
        Rng rng(7, 0);
        std::vector<Ray> r(1 << 20);
        for (Ray& ray : r) {
            const float x = rng.uniform(), y = rng.uniform(), z = rng.uniform();
            const float u1 = rng.uniform(), u2 = rng.uniform();
            ray = Ray{lo + Vec3{x * size.x, y * size.y, z * size.z}, sampleUniformSphere(u1, u2)};
        }
        return r;
    }();
    return rays;
}

/// Embree's ceiling: a bare parallel loop of Scene::intersect (rtcIntersect1) or, with
/// range(0) = 1, Scene::occluded (rtcOccluded1) over randomRays(). range(1) = 1: one thread.
void BM_EmbreeRays(benchmark::State& state) {
    const Scene& scene = defaultScene();
    const std::vector<Ray>& rays = randomRays();
    auto limit = threadLimit(state, 1);
    const bool occlusion = state.range(0) == 1;
    for (auto _ : state) {
        const size_t hits = tbb::parallel_reduce(
            tbb::blocked_range<size_t>(0, rays.size(), 4096), size_t{0},
            [&](const tbb::blocked_range<size_t>& range, size_t n) {
                for (size_t i = range.begin(); i < range.end(); ++i) {
                    SurfaceHit hit;
                    n += occlusion ? scene.occluded(rays[i]) : scene.intersect(rays[i], hit);
                }
                return n;
            },
            [](size_t a, size_t b) { return a + b; });
        benchmark::DoNotOptimize(hits);
    }
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(rays.size()));
    state.SetLabel(occlusion ? "occluded" : "intersect");
}

/// Everything before the camera pass at the default settings (full mode): tracing, both
/// kd-tree builds and the precomputed irradiance.
void BM_BuildPhotonMaps(benchmark::State& state) {
    const Scene& scene = defaultScene();
    for (auto _ : state) {
        Stats stats;
        PhotonMaps maps = buildPhotonMaps(scene, stats);
        benchmark::DoNotOptimize(maps.global.size());
        state.counters["tracing_s"] = stats.photonTracingSeconds;
        state.counters["kd_build_s"] = stats.mapBuildSeconds;
        state.counters["irradiance_s"] = stats.irradianceSeconds;
    }
    const RenderSettings& s = scene.settings();
    state.SetItemsProcessed(state.iterations() * (s.photons + s.causticPhotons));
}

/// The camera pass alone (maps built once, untimed) at 128x128, spp 1. range(0): 0 for photons
/// mode, else full mode with that many gather rays; range(1): precomputed irradiance on (1) or
/// off (0). Items are pixels; "gather_rays" is the nominal count pixels x spp x gather_rays
/// (one final gather per camera sample; glass splits and escaping rays are not counted).
void BM_CameraPass(benchmark::State& state) {
    const bool photonsMode = state.range(0) == 0;
    SceneDescription desc = defaultDescription();
    desc.camera.width = desc.camera.height = 128;
    desc.render.spp = 1;
    desc.render.mode = photonsMode ? RenderMode::Photons : RenderMode::Full;
    desc.render.gatherRays = static_cast<int>(state.range(0));
    desc.render.precomputeIrradiance = state.range(1) == 1;
    const Scene scene(std::move(desc));
    Stats stats;
    const PhotonMaps maps = buildPhotonMaps(scene, stats);
    for (auto _ : state) {
        Stats stats;
        Image image = renderImage(scene, maps, Progress::Style::Quiet, stats);
        benchmark::DoNotOptimize(image.at(0, 0));
    }
    const int64_t pixels = 128 * 128;
    state.SetItemsProcessed(state.iterations() * pixels);
    if (!photonsMode)
        state.counters["gather_rays"] =
            benchmark::Counter(static_cast<double>(state.iterations() * pixels * state.range(0)),
                               benchmark::Counter::kIsRate);
    state.SetLabel(photonsMode ? "photons" : "full");
}

BENCHMARK(BM_TracePhotons)
    ->ArgNames({"global", "caustic", "1thread"})
    ->Args({200'000, 100'000, 0})
    ->Args({200'000, 0, 0})
    ->Args({0, 100'000, 0})
    ->Args({1'000'000, 500'000, 0})
    ->Args({200'000, 100'000, 1})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EmbreeRays)
    ->ArgNames({"occluded", "1thread"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildPhotonMaps)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CameraPass)
    ->ArgNames({"gather_rays", "precompute"})
    ->Args({0, 0})
    ->Args({16, 1})
    ->Args({64, 1})
    ->Args({16, 0})
    ->Args({64, 0})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pm

BENCHMARK_MAIN();
