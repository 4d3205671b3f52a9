// The spatial hash grid SPPM looks visible points up in (Hachisuka & Jensen 2009; pbrt-v4's
// grid): cubic cells as wide as the largest current search radius, so every point whose disc
// can hold a photon lies in one of the 27 cells around the photon's cell.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/vec3.h"

namespace pm {

class VisiblePointGrid {
  public:
    VisiblePointGrid() = default;
    /// Indexes points[i] in cells of side `cell` (> 0), in parallel. The grid is a function of
    /// the points alone: the order within a cell is by index, whatever the thread count.
    VisiblePointGrid(const std::vector<Vec3>& points, float cell);

    /// Calls f(i) once for every point i in the 27 cells around p (and for points of other
    /// cells that share their hash slots); the caller tests the distance.
    template <typename F>
    void forEachNear(Vec3 p, F&& f) const {
        if (starts_.empty()) return;
        int64_t c[3];
        for (int a = 0; a < 3; ++a) c[a] = cellOf(p[a]);
        // Two neighbouring cells may share a slot: visit each slot once.
        uint32_t slots[27];
        int n = 0;
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    slots[n++] = slotOf(c[0] + dx, c[1] + dy, c[2] + dz);
        std::sort(slots, slots + n);
        n = static_cast<int>(std::unique(slots, slots + n) - slots);
        for (int s = 0; s < n; ++s)
            for (uint32_t k = starts_[slots[s]]; k < starts_[slots[s] + 1]; ++k) f(order_[k]);
    }

  private:
    /// The cell index along one axis, clamped to ±2^60: a radius tiny against the scene's
    /// coordinates (or a cell so small that 1/cell is infinite) would otherwise cast a float
    /// beyond int64 or a NaN, which is undefined. Clamping is monotonic, so points within a
    /// cell of each other still land in neighbouring or equal cells; the caller tests the
    /// distance of every point visited.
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
    std::vector<uint32_t> starts_;  ///< slot s holds order_[starts_[s] .. starts_[s + 1])
    std::vector<uint32_t> order_;   ///< point indices, grouped by slot, ascending within one
};

}  // namespace pm
