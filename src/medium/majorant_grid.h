// A coarse grid over a grid medium's box holding, per cell, the largest and smallest σt any
// point of the cell can have, and the walk of a ray through its cells (a 3-D DDA, Amanatides &
// Woo 1987, as pbrt-v4's DDAMajorantIterator): delta tracking samples with each cell's own
// majorant, so thin regions cost few tentative collisions.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "core/rgb.h"
#include "core/vec3.h"

namespace pm {

/// A stretch [t0, t1) of a ray over which σt lies between sigmaMin and sigmaMax per channel.
struct MajorantSegment {
    float t0, t1;
    RGB sigmaMin, sigmaMax;
};

class MajorantGrid {
  public:
    static constexpr int kResolution = 16;

    MajorantGrid() = default;
    /// Fills every cell by cellRange(lo, hi, min, max) over its box in [0, 1]³.
    template <typename CellRange>
    explicit MajorantGrid(const CellRange& cellRange) {
        cells_.resize(std::size_t(kResolution) * kResolution * kResolution);
        for (int z = 0; z < kResolution; ++z)
            for (int y = 0; y < kResolution; ++y)
                for (int x = 0; x < kResolution; ++x) {
                    const Vec3 lo = Vec3(float(x), float(y), float(z)) / float(kResolution);
                    const Vec3 hi =
                        Vec3(float(x + 1), float(y + 1), float(z + 1)) / float(kResolution);
                    Cell& c = cells_[(z * kResolution + y) * kResolution + x];
                    cellRange(lo, hi, c.sigmaMin, c.sigmaMax);
                }
    }

    /// Calls f(MajorantSegment) for the cells that the ray u(t) = o + t d (in the grid's unit
    /// cube) crosses within [tmin, tmax), in order; stops early when f returns false. Returns
    /// false if f stopped it.
    template <typename F>
    bool walk(Vec3 o, Vec3 d, float tmin, float tmax, F&& f) const {
        // Clip to the unit cube.
        for (int a = 0; a < 3; ++a) {
            if (d[a] == 0) {
                if (o[a] < 0 || o[a] > 1) return true;
                continue;
            }
            float ta = (0 - o[a]) / d[a], tb = (1 - o[a]) / d[a];
            if (ta > tb) std::swap(ta, tb);
            tmin = std::max(tmin, ta);
            tmax = std::min(tmax, tb);
        }
        if (!(tmin < tmax)) return true;
        constexpr int n = kResolution;
        const Vec3 start = o + d * tmin;
        int cell[3], step[3], stop[3];
        float next[3], delta[3];
        for (int a = 0; a < 3; ++a) {
            cell[a] = std::clamp(int(start[a] * n), 0, n - 1);
            if (d[a] == 0) {
                next[a] = std::numeric_limits<float>::infinity();
                delta[a] = 0;
                step[a] = 0;
                stop[a] = -2;
                continue;
            }
            const bool up = d[a] > 0;
            const float boundary = float(cell[a] + (up ? 1 : 0)) / n;
            next[a] = tmin + (boundary - start[a]) / d[a];
            delta[a] = 1.0f / (n * std::abs(d[a]));
            step[a] = up ? 1 : -1;
            stop[a] = up ? n : -1;
        }
        float t = tmin;
        for (;;) {
            const int a =
                next[0] < next[1] ? (next[0] < next[2] ? 0 : 2) : (next[1] < next[2] ? 1 : 2);
            const float t1 = std::min(tmax, next[a]);
            const Cell& c = cells_[(cell[2] * n + cell[1]) * n + cell[0]];
            if (t1 > t && !f(MajorantSegment{t, t1, c.sigmaMin, c.sigmaMax})) return false;
            if (t1 >= tmax) return true;
            t = t1;
            cell[a] += step[a];
            if (cell[a] == stop[a]) return true;
            next[a] += delta[a];
        }
    }

  private:
    struct Cell {
        RGB sigmaMin, sigmaMax;
    };
    std::vector<Cell> cells_;
};

}  // namespace pm
