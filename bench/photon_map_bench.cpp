// PhotonMap against nanoflann (the baseline) on the same photons: kd-tree build for 1M and 10M
// photons, k-nearest queries per second for k = 50 and 100 on 1M photons, one and two threads.
// Photons and queries lie on the six faces of the unit cube, like a Cornell box's walls.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <nanoflann.hpp>
#include <numbers>
#include <span>
#include <vector>

#include "core/rng.h"
#include "photon/photon_map.h"
#include "photon/radiance_estimate.h"

namespace pm {
namespace {

/// A uniformly random point on the surface of the unit cube (every face has the same area).
Vec3 boxSurfacePoint(Rng& rng) {
    const int face = static_cast<int>(rng.uniform() * 6.0f);
    const float u = rng.uniform(), v = rng.uniform(), side = face & 1 ? 1.0f : 0.0f;
    switch (face / 2) {
        case 0:
            return {side, u, v};
        case 1:
            return {u, side, v};
        default:
            return {u, v, side};
    }
}

std::vector<Photon> boxPhotons(size_t n, uint64_t seed) {
    Rng rng(seed, 0);
    std::vector<Photon> photons;
    photons.reserve(n);
    for (size_t i = 0; i < n; ++i) {
        const float z = rng.uniform(), phi = 2.0f * std::numbers::pi_v<float> * rng.uniform();
        const float s = std::sqrt(1.0f - z * z);
        photons.push_back(Photon(boxSurfacePoint(rng), {s * std::cos(phi), s * std::sin(phi), z},
                                 RGB(1e-6f), {0, 0, 1}));
    }
    return photons;
}

const std::vector<Photon>& photons(size_t n) {
    static const std::vector<Photon> small = boxPhotons(1'000'000, 1);
    if (n == small.size()) return small;
    static const std::vector<Photon> large = boxPhotons(10'000'000, 1);
    return large;
}

/// 2^16 query points on the same surfaces, in random order (independent of the photons).
const std::vector<Vec3>& queryPoints() {
    static const std::vector<Vec3> points = [] {
        Rng rng(2, 0);
        std::vector<Vec3> p(1 << 16);
        for (Vec3& x : p) x = boxSurfacePoint(rng);
        return p;
    }();
    return points;
}

/// nanoflann's view of the same photon positions, in its most favourable form: a packed array
/// of points (12 B each) that its index array points into.
struct PointCloud {
    std::vector<Vec3> points;
    explicit PointCloud(const std::vector<Photon>& photons) {
        points.reserve(photons.size());
        for (const Photon& p : photons) points.push_back(p.position);
    }
    size_t kdtree_get_point_count() const { return points.size(); }
    float kdtree_get_pt(size_t i, size_t dim) const { return points[i][static_cast<int>(dim)]; }
    template <class BBox>
    bool kdtree_get_bbox(BBox&) const {
        return false;
    }
};
using NanoflannTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointCloud>, PointCloud,
                                        3, uint32_t>;
constexpr size_t kNanoflannLeafSize = 10;  // nanoflann's default

const PhotonMap& ourMap() {
    static const PhotonMap map = [] {
        PhotonMap m;
        m.append(photons(1'000'000));
        m.build();
        return m;
    }();
    return map;
}

const NanoflannTree& nanoflannTree() {
    static const PointCloud cloud(photons(1'000'000));
    static const NanoflannTree tree(3, cloud,
                                    nanoflann::KDTreeSingleIndexAdaptorParams(kNanoflannLeafSize));
    return tree;
}

void BM_BuildOurs(benchmark::State& state) {
    const std::vector<Photon>& input = photons(static_cast<size_t>(state.range(0)));
    for (auto _ : state) {
        state.PauseTiming();
        PhotonMap map;
        map.append(input);
        state.ResumeTiming();
        map.build();
        benchmark::DoNotOptimize(map.photons().data());
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

/// Our build restricted to one thread, for comparison with nanoflann's serial build.
void BM_BuildOursOneThread(benchmark::State& state) {
    tbb::global_control oneThread(tbb::global_control::max_allowed_parallelism, 1);
    BM_BuildOurs(state);
}

void BM_BuildNanoflann(benchmark::State& state) {
    const PointCloud cloud(photons(static_cast<size_t>(state.range(0))));
    for (auto _ : state) {
        NanoflannTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(kNanoflannLeafSize));
        benchmark::DoNotOptimize(&tree);
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_KNearestOurs(benchmark::State& state) {
    const PhotonMap& map = ourMap();
    const std::vector<Vec3>& queries = queryPoints();
    const auto k = static_cast<uint32_t>(state.range(0));
    std::vector<PhotonNeighbor> buffer(k);
    size_t q = static_cast<size_t>(state.thread_index()) * 7919;
    const float unlimited = std::numeric_limits<float>::infinity();  // as nanoflann's search
    for (auto _ : state) {
        KNearestResult r = map.kNearest(queries[q++ & (queries.size() - 1)], k, unlimited, buffer);
        benchmark::DoNotOptimize(r.maxDistance2);
    }
    state.SetItemsProcessed(state.iterations());
}

void BM_KNearestNanoflann(benchmark::State& state) {
    const NanoflannTree& tree = nanoflannTree();
    const std::vector<Vec3>& queries = queryPoints();
    const auto k = static_cast<size_t>(state.range(0));
    std::vector<uint32_t> indices(k);
    std::vector<float> distances2(k);
    size_t q = static_cast<size_t>(state.thread_index()) * 7919;
    for (auto _ : state) {
        const Vec3 x = queries[q++ & (queries.size() - 1)];
        const float point[3] = {x.x, x.y, x.z};
        nanoflann::KNNResultSet<float, uint32_t> result(k);
        result.init(indices.data(), distances2.data());
        tree.findNeighbors(result, point, nanoflann::SearchParams());
        benchmark::DoNotOptimize(result.worstDist());
    }
    state.SetItemsProcessed(state.iterations());
}

/// The camera pass's call: a Lambertian radiance estimate over k photons, backs filtered out.
void BM_EstimateRadiance(benchmark::State& state) {
    const PhotonMap& map = ourMap();
    const std::vector<Vec3>& queries = queryPoints();
    EstimateOptions options;
    options.photonCount = static_cast<uint32_t>(state.range(0));
    options.maxRadius = 0.1f;
    EstimateScratch scratch;
    size_t q = static_cast<size_t>(state.thread_index()) * 7919;
    for (auto _ : state) {
        const Vec3 x = queries[q++ & (queries.size() - 1)];
        // The photons' directions are random over the sphere: the normal keeps about half.
        RGB L = estimateRadiance(map, x, {0, 0, 1}, options, scratch,
                                 [](Vec3) { return RGB(0.5f / std::numbers::pi_v<float>); });
        benchmark::DoNotOptimize(L);
    }
    state.SetItemsProcessed(state.iterations());
}

/// Fails the run unless both trees find the same farthest neighbour for the first 8192 queries.
void BM_CheckSameAnswers(benchmark::State& state) {
    const auto k = static_cast<uint32_t>(state.range(0));
    std::vector<PhotonNeighbor> buffer(k);
    std::vector<uint32_t> indices(k);
    std::vector<float> distances2(k);
    for (auto _ : state) {
        for (Vec3 x : std::span(queryPoints()).first(8192)) {
            const float point[3] = {x.x, x.y, x.z};
            nanoflann::KNNResultSet<float, uint32_t> result(k);
            result.init(indices.data(), distances2.data());
            nanoflannTree().findNeighbors(result, point, nanoflann::SearchParams());
            const float ours = ourMap()
                                   .kNearest(x, k, std::numeric_limits<float>::infinity(), buffer)
                                   .maxDistance2;
            if (ours != result.worstDist()) {
                state.SkipWithError("PhotonMap and nanoflann disagree");
                return;
            }
        }
    }
}

BENCHMARK(BM_CheckSameAnswers)->Arg(50)->Arg(100)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildOurs)
    ->Arg(1'000'000)
    ->Arg(10'000'000)
    ->Iterations(3)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildOursOneThread)
    ->Arg(1'000'000)
    ->Arg(10'000'000)
    ->Iterations(3)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildNanoflann)
    ->Arg(1'000'000)
    ->Arg(10'000'000)
    ->Iterations(3)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KNearestOurs)->Arg(50)->Arg(100)->Threads(1)->Threads(2)->UseRealTime();
BENCHMARK(BM_KNearestNanoflann)->Arg(50)->Arg(100)->Threads(1)->Threads(2)->UseRealTime();
BENCHMARK(BM_EstimateRadiance)->Arg(50)->Arg(100)->Threads(1)->Threads(2)->UseRealTime();

}  // namespace
}  // namespace pm

BENCHMARK_MAIN();
