// The spatial hash grid SPPM looks visible points up in (Hachisuka & Jensen 2009): cubic cells
// twice as wide as the largest radius, each point listed in its own, so a photon reads the
// 2 × 2 × 2 cells nearest it. A cell's list holds the points' positions and squared radii
// beside their indices: the distance test reads contiguous memory, not the points.
//
// Measured against the alternatives (docs/performance.md, "SPPM's visible-point grid"):
// listing each point in every cell its disc overlaps, as pbrt-v4 does, lets a photon read one
// cell but sorts up to 8 entries per point each pass, which at 1280 × 720 costs more than the
// photons' lookups save; cells one radius wide need 27 lookups per photon.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "core/vec3.h"

namespace pm {

class VisiblePointGrid {
  public:
    VisiblePointGrid() = default;
    VisiblePointGrid(std::span<const Vec3> points, std::span<const float> radii) {
        build(points, radii);
    }
    /// Indexes points[i] with radii[i] (≥ 0; their largest > 0 and finite), in parallel, in
    /// place of what the grid held: a pass's rebuild reuses the last one's memory. The grid is
    /// a function of the points alone: a cell lists its points by index, whatever the thread
    /// count.
    void build(std::span<const Vec3> points, std::span<const float> radii);

    /// Calls f(i) once for every point i with |p − points[i]| ≤ radii[i], and for no other,
    /// in an order set by the points and p alone.
    template <typename F>
    void forEachWithin(Vec3 p, F&& f) const {
        if (starts_.empty()) return;
        // Cells are twice the largest radius wide: the points within reach of p lie in the
        // cell of p and, along each axis, the neighbour on the side of p's nearer face.
        int64_t lo[3];
        for (int a = 0; a < 3; ++a) {
            const float x = p[a] * invCell_;
            lo[a] = cellOf(p[a]);
            if (x - std::floor(x) < 0.5f) lo[a] -= 1;
        }
        uint32_t slots[8];
        int n = 0;
        for (int dz = 0; dz <= 1; ++dz)
            for (int dy = 0; dy <= 1; ++dy)
                for (int dx = 0; dx <= 1; ++dx)
                    slots[n++] = slotOf(lo[0] + dx, lo[1] + dy, lo[2] + dz);
        std::sort(slots, slots + 8);
        n = static_cast<int>(std::unique(slots, slots + 8) - slots);
        for (int s = 0; s < n; ++s)
            for (uint32_t k = starts_[slots[s]]; k < starts_[slots[s] + 1]; ++k) {
                const Entry& e = entries_[k];
                const float dx = e.x - p.x, dy = e.y - p.y, dz = e.z - p.z;
                if (dx * dx + dy * dy + dz * dz <= e.r2) f(index_[k]);
            }
    }

  private:
    struct Entry {
        float x, y, z, r2;
    };

    /// The cell index along one axis, clamped to ±2^60: a radius tiny against the scene's
    /// coordinates (or a cell so small that 1/cell is infinite) would otherwise cast a float
    /// beyond int64 or a NaN, which is undefined. Clamping is monotonic, so a point within
    /// reach of p still lies in p's cell or a neighbour of it.
    int64_t cellOf(float x) const {
        constexpr float kLimit = 0x1p60f;
        const float c = std::floor(x * invCell_);
        if (c >= kLimit) return int64_t{1} << 60;
        if (c <= -kLimit) return -(int64_t{1} << 60);
        return c == c ? static_cast<int64_t>(c) : 0;  // NaN: 0 · ∞ at the origin
    }
    uint32_t slotOf(int64_t x, int64_t y, int64_t z) const {
        // Teschner et al. 2003's primes.
        uint64_t h = static_cast<uint64_t>(x) * 73856093u ^ static_cast<uint64_t>(y) * 19349663u ^
                     static_cast<uint64_t>(z) * 83492791u;
        return static_cast<uint32_t>(h & mask_);
    }
    float invCell_ = 0;
    uint64_t mask_ = 0;             ///< slots − 1 (a power of two)
    std::vector<uint32_t> starts_;  ///< slot s lists entries [starts_[s], starts_[s + 1])
    std::vector<Entry> entries_;
    std::vector<uint32_t> index_;  ///< each entry's point
    std::vector<uint64_t> keyed_;  ///< build's scratch, kept for the next build
};

}  // namespace pm
