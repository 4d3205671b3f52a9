#include "photon/photon_map.h"

#include <algorithm>
#include <stdexcept>

#include "core/bounds.h"
#include "core/parallel.h"

namespace pm {

namespace {

/// Ranges larger than this build their two subtrees in parallel.
constexpr uint32_t kParallelGrain = 1u << 15;

}  // namespace

void PhotonMap::build() {
    if (photons_.size() > std::numeric_limits<uint32_t>::max())
        throw std::length_error("PhotonMap holds at most 2^32 - 1 photons");
    // A NaN coordinate would break the strict weak ordering that nth_element relies on.
    for (const Photon& p : photons_)
        if (!isFinite(p.position))
            throw std::invalid_argument("PhotonMap::build: photon with a non-finite position");
    const auto n = static_cast<uint32_t>(photons_.size());
    // Halve until every leaf range holds at most kLeafSize photons: 2^depth - 1 inner nodes.
    int depth = 0;
    while ((static_cast<uint64_t>(n) + (1ull << depth) - 1) >> depth > kLeafSize) ++depth;
    nodes_.assign((size_t{1} << depth) - 1, Node{});
    if (!nodes_.empty()) buildNode(0, 0, n);
    built_ = true;
}

void PhotonMap::buildNode(uint32_t node, uint32_t begin, uint32_t end) {
    // Split at the median along the axis of largest extent of the photons in the range.
    Bounds3 bounds;
    for (uint32_t i = begin; i < end; ++i) bounds.extend(photons_[i].position);
    const Vec3 extent = bounds.diagonal();
    const int axis =
        extent.x >= extent.y ? (extent.x >= extent.z ? 0 : 2) : (extent.y >= extent.z ? 1 : 2);
    const uint32_t mid = begin + (end - begin) / 2;
    // One comparator per axis: a member access, not a branch on the axis, in the inner loop.
    const auto first = photons_.begin() + begin, nth = photons_.begin() + mid,
               last = photons_.begin() + end;
    switch (axis) {
        case 0:
            std::nth_element(first, nth, last, [](const Photon& a, const Photon& b) {
                return a.position.x < b.position.x;
            });
            break;
        case 1:
            std::nth_element(first, nth, last, [](const Photon& a, const Photon& b) {
                return a.position.y < b.position.y;
            });
            break;
        default:
            std::nth_element(first, nth, last, [](const Photon& a, const Photon& b) {
                return a.position.z < b.position.z;
            });
    }
    nodes_[node] = {photons_[mid].position[axis], static_cast<uint32_t>(axis)};

    const uint32_t left = 2 * node + 1, right = 2 * node + 2;
    if (left >= nodes_.size()) return;  // both children are leaves (the tree is complete)
    if (end - begin > kParallelGrain) {
        parallelInvoke([&] { buildNode(left, begin, mid); }, [&] { buildNode(right, mid, end); });
    } else {
        buildNode(left, begin, mid);
        buildNode(right, mid, end);
    }
}

KNearestResult PhotonMap::kNearest(Vec3 x, uint32_t k, float maxRadius,
                                   std::span<PhotonNeighbor> buffer) const {
    return kNearest(x, k, maxRadius, buffer, [](const Photon&) { return true; });
}

}  // namespace pm
