// The radiance estimate over a million points at once on the default scene's global map (1M
// photons emitted, seed 1), in parallel as photonmap.PhotonMap.estimate runs it: the C++ rate
// the Python module's is measured against (bench/python_estimate.py, docs/performance.md).
#include <benchmark/benchmark.h>

#include <vector>

#include "core/parallel.h"
#include "core/rng.h"
#include "default_scene.h"
#include "io/scene_json.h"
#include "photon/radiance_estimate.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace pm {
namespace {

struct Fixture {
    Fixture() : scene(description()) {
        Stats stats;
        maps = buildPhotonMaps(scene, stats);
        Rng rng(1, 0);
        const size_t n = maps.global.size();
        for (size_t i = 0; i < 1'000'000; ++i) {
            const Photon& p = maps.global[static_cast<size_t>(rng.uniform() * n) % n];
            points.push_back(p.position);
            normals.push_back(p.normal());
        }
    }
    static SceneDescription description() {
        SceneDescription d = parseScene(kDefaultSceneJson, "default", ".", nullptr);
        d.render.integrator = Integrator::PhotonMap;
        d.render.photons = 1'000'000;
        d.render.causticPhotons = 0;
        d.render.seed = 1;
        d.render.precomputeIrradiance = false;
        return d;
    }
    Scene scene;
    PhotonMaps maps;
    std::vector<Vec3> points, normals;
};

const Fixture& fixture() {
    static const Fixture f;
    return f;
}

void BM_EstimateMillionPoints(benchmark::State& state) {
    const Fixture& f = fixture();
    EstimateOptions o;
    o.photonCount = static_cast<uint32_t>(state.range(0));
    o.maxRadius = 0.1f;
    o.maxPlaneDistance = 0.2f * o.maxRadius;  // the renderer's (render/photon_integrator.cpp)
    std::vector<RGB> out(f.points.size());
    for (auto _ : state) {
        parallelForRanges(f.points.size(), 256, [&](size_t begin, size_t end) {
            EstimateScratch scratch;
            for (size_t i = begin; i < end; ++i)
                out[i] = estimateRadiance(f.maps.global, f.points[i], f.normals[i], o, scratch,
                                          [](Vec3) { return RGB(1.0f); });
        });
        benchmark::DoNotOptimize(out.data());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(f.points.size()));
}

BENCHMARK(BM_EstimateMillionPoints)
    ->Arg(50)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace pm

BENCHMARK_MAIN();
