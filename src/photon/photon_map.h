// A photon map: a flat photon array, filled like a vector, then reordered in place into a
// balanced kd-tree answering k-nearest and radius queries.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include "photon/photon.h"

namespace pm {

/// One photon found by a query: its index into PhotonMap::photons() and its squared distance.
struct PhotonNeighbor {
    float distance2;
    uint32_t index;
};

/// A volume photon whose sphere a ray segment passes through (photon/volume_beam.h).
struct BeamPhoton {
    uint32_t index;  ///< into the volume map
    float t;         ///< where the photon projects onto the ray
    float radius;    ///< its sphere's radius
};

/// What kNearest() found: the neighbours in max-heap order (not sorted; the farthest first) and
/// the squared distance of the farthest one (0 when none was found).
struct KNearestResult {
    std::span<const PhotonNeighbor> neighbors;
    float maxDistance2 = 0;

    size_t size() const { return neighbors.size(); }
    bool empty() const { return neighbors.empty(); }
};

/// Layout after build(): the photon array is split recursively at its median along the axis of
/// largest extent until ranges hold at most kLeafSize photons. The split index of a range
/// [b, e) is always b + (e - b) / 2, so a node's range follows from its parent's and only the
/// split planes are stored, in a separate heap-ordered node array (children of i: 2i+1, 2i+2).
/// Leaves are contiguous runs of photons, scanned linearly. Memory: 32 B per photon plus
/// 8 B per inner node (0.5 to 1 B per photon with leaves of 9-16).
///
/// Queries after build() are const and thread-safe; filling again (push_back, append) discards
/// the tree until the next build().
class PhotonMap {
  public:
    /// Largest leaf: ranges of up to this many photons are scanned instead of split further.
    static constexpr uint32_t kLeafSize = 16;

    void reserve(size_t n) { photons_.reserve(n); }
    void push_back(const Photon& p) {
        photons_.push_back(p);
        invalidate();
    }
    void append(std::span<const Photon> photons) {
        photons_.insert(photons_.end(), photons.begin(), photons.end());
        invalidate();
    }
    /// Takes the vector's photons without copying them when the map is empty (saves a second
    /// copy of a large traced photon array at peak memory).
    void append(std::vector<Photon>&& photons) {
        if (photons_.empty())
            photons_ = std::move(photons);
        else
            append(std::span<const Photon>(photons));
        invalidate();
    }
    void clear() {
        photons_.clear();
        invalidate();
    }

    size_t size() const { return photons_.size(); }
    bool empty() const { return photons_.empty(); }
    const Photon& operator[](size_t i) const { return photons_[i]; }
    std::span<const Photon> photons() const { return photons_; }
    bool built() const { return built_; }
    /// Bytes held by the photons and the tree nodes.
    size_t memoryBytes() const {
        return photons_.capacity() * sizeof(Photon) + nodes_.capacity() * sizeof(Node);
    }

    /// Reorders the photons into the kd-tree (parallel over subtrees with oneTBB). Call once
    /// filling ends; indices returned by queries refer to the reordered array.
    void build();

    /// The (up to) k photons nearest to x within maxRadius (inclusive), keeping the k best in a
    /// max-heap in `buffer` (its size must be at least k: no allocation per query).
    KNearestResult kNearest(Vec3 x, uint32_t k, float maxRadius,
                            std::span<PhotonNeighbor> buffer) const;
    /// As above, considering only photons for which accept(const Photon&) is true (e.g. those on
    /// the side of the surface being looked at), so that k of them are found when they exist.
    template <class Accept>
    KNearestResult kNearest(Vec3 x, uint32_t k, float maxRadius, std::span<PhotonNeighbor> buffer,
                            Accept&& accept) const;

    /// Calls f(index, distance2) for every photon within `radius` of x (inclusive), in no order.
    template <class F>
    void forEachInRadius(Vec3 x, float radius, F&& f) const;

  private:
    struct Node {
        float split;    ///< the median coordinate along `axis`
        uint32_t axis;  ///< 0, 1 or 2
    };
    /// Depth of a tree over 2^32 photons plus one: bounds the traversal stack.
    static constexpr int kMaxDepth = 33;

    void invalidate() {
        built_ = false;
        nodes_.clear();
    }
    void checkBuilt() const {
        if (!built_) throw std::logic_error("PhotonMap queried before build()");
    }
    void buildNode(uint32_t node, uint32_t begin, uint32_t end);
    /// Visits the leaves whose cells may hold photons closer than maxDistance2 (exclusive),
    /// nearest side first; leaf(begin, end) scans one and may shrink maxDistance2.
    template <class Leaf>
    void traverse(Vec3 x, float& maxDistance2, Leaf&& leaf) const;

    static float distance2(Vec3 a, Vec3 b) { return lengthSquared(a - b); }
    /// Smallest float above r^2, so that "d2 < bound" includes photons at exactly r.
    static float inclusiveBound(float radius) {
        return std::nextafter(radius * radius, std::numeric_limits<float>::infinity());
    }

    std::vector<Photon> photons_;
    std::vector<Node> nodes_;  ///< inner nodes only; a node index >= nodes_.size() is a leaf
    bool built_ = false;
};

template <class Leaf>
void PhotonMap::traverse(Vec3 x, float& maxDistance2, Leaf&& leaf) const {
    struct Entry {
        uint32_t node, begin, end;
        float planeDistance2;
    };
    Entry stack[kMaxDepth];
    int top = 0;
    const float point[3] = {x.x, x.y, x.z};  // indexed by axis without branches
    const auto innerCount = static_cast<uint32_t>(nodes_.size());
    uint32_t node = 0, begin = 0, end = static_cast<uint32_t>(photons_.size());
    for (;;) {
        // Descend to the leaf holding x, remembering each far side worth a later visit.
        while (node < innerCount) {
            const Node n = nodes_[node];
            const float delta = point[n.axis] - n.split;
            const uint32_t mid = begin + (end - begin) / 2;
            const float plane2 = delta * delta;
            if (delta < 0) {
                if (plane2 < maxDistance2) stack[top++] = {2 * node + 2, mid, end, plane2};
                node = 2 * node + 1;
                end = mid;
            } else {
                if (plane2 < maxDistance2) stack[top++] = {2 * node + 1, begin, mid, plane2};
                node = 2 * node + 2;
                begin = mid;
            }
        }
        leaf(begin, end);
        // Pop the next far side that the (possibly shrunk) search sphere still reaches.
        do {
            if (top == 0) return;
            --top;
        } while (stack[top].planeDistance2 >= maxDistance2);
        node = stack[top].node;
        begin = stack[top].begin;
        end = stack[top].end;
    }
}

template <class Accept>
KNearestResult PhotonMap::kNearest(Vec3 x, uint32_t k, float maxRadius,
                                   std::span<PhotonNeighbor> buffer, Accept&& accept) const {
    checkBuilt();
    if (k == 0 || photons_.empty()) return {};
    if (buffer.size() < k) throw std::invalid_argument("kNearest: buffer smaller than k");
    PhotonNeighbor* heap = buffer.data();
    uint32_t count = 0;
    float bound = inclusiveBound(maxRadius);
    traverse(x, bound, [&](uint32_t begin, uint32_t end) {
        for (uint32_t i = begin; i < end; ++i) {
            const float d2 = distance2(photons_[i].position, x);
            if (d2 >= bound || !accept(photons_[i])) continue;
            if (count < k) {
                // Sift up: the heap keeps its farthest photon at the root.
                uint32_t c = count++;
                while (c > 0) {
                    uint32_t parent = (c - 1) / 2;
                    if (heap[parent].distance2 >= d2) break;
                    heap[c] = heap[parent];
                    c = parent;
                }
                heap[c] = {d2, i};
                if (count == k) bound = heap[0].distance2;
            } else {
                // Replace the farthest and sift down.
                uint32_t c = 0;
                for (;;) {
                    uint32_t child = 2 * c + 1;
                    if (child >= k) break;
                    if (child + 1 < k && heap[child + 1].distance2 > heap[child].distance2) ++child;
                    if (heap[child].distance2 <= d2) break;
                    heap[c] = heap[child];
                    c = child;
                }
                heap[c] = {d2, i};
                bound = heap[0].distance2;
            }
        }
    });
    return {std::span<const PhotonNeighbor>(heap, count), count > 0 ? heap[0].distance2 : 0.0f};
}

template <class F>
void PhotonMap::forEachInRadius(Vec3 x, float radius, F&& f) const {
    checkBuilt();
    if (photons_.empty()) return;
    float bound = inclusiveBound(radius);
    traverse(x, bound, [&](uint32_t begin, uint32_t end) {
        for (uint32_t i = begin; i < end; ++i) {
            const float d2 = distance2(photons_[i].position, x);
            if (d2 < bound) f(i, d2);
        }
    });
}

}  // namespace pm
