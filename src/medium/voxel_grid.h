// Values on a regular grid of voxel centres over the unit cube, looked up by trilinear
// interpolation (pbrt-v4's SampledGrid): the density or the RGB coefficients of a grid medium.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "core/vec3.h"

namespace pm {

template <typename T>
class VoxelGrid {
  public:
    VoxelGrid() = default;
    /// values[(z · ny + y) · nx + x], nx · ny · nz of them (the caller checks the count).
    VoxelGrid(int nx, int ny, int nz, std::vector<T> values)
        : nx_(nx), ny_(ny), nz_(nz), values_(std::move(values)) {}

    int nx() const { return nx_; }
    int ny() const { return ny_; }
    int nz() const { return nz_; }
    bool empty() const { return values_.empty(); }

    /// The value at u in [0, 1]³: trilinear between voxel centres ((i + ½) / n), blending
    /// toward 0 in the outer half voxel as pbrt-v4 does (samples outside the grid are 0).
    T lookup(Vec3 u) const {
        const float px = u.x * nx_ - 0.5f, py = u.y * ny_ - 0.5f, pz = u.z * nz_ - 0.5f;
        const int ix = int(std::floor(px)), iy = int(std::floor(py)), iz = int(std::floor(pz));
        const float dx = px - ix, dy = py - iy, dz = pz - iz;
        auto lerp = [](float t, T a, T b) { return a * (1 - t) + b * t; };
        auto x0 = [&](int y, int z) { return lerp(dx, at(ix, y, z), at(ix + 1, y, z)); };
        auto y0 = [&](int z) { return lerp(dy, x0(iy, z), x0(iy + 1, z)); };
        return lerp(dz, y0(iz), y0(iz + 1));
    }

    /// Calls f(value) for every sample a lookup inside the box [lo, hi] ⊂ [0, 1]³ can blend,
    /// and returns whether such a lookup can also blend in the 0 outside the grid.
    template <typename F>
    bool forEachSampleIn(Vec3 lo, Vec3 hi, F&& f) const {
        int l[3], h[3];
        const int n[3] = {nx_, ny_, nz_};
        bool outside = false;
        for (int a = 0; a < 3; ++a) {
            l[a] = int(std::floor(lo[a] * n[a] - 0.5f));
            h[a] = int(std::floor(hi[a] * n[a] - 0.5f)) + 1;
            outside = outside || l[a] < 0 || h[a] >= n[a];
            l[a] = std::clamp(l[a], 0, n[a] - 1);
            h[a] = std::clamp(h[a], 0, n[a] - 1);
        }
        for (int z = l[2]; z <= h[2]; ++z)
            for (int y = l[1]; y <= h[1]; ++y)
                for (int x = l[0]; x <= h[0]; ++x) f(values_[index(x, y, z)]);
        return outside;
    }

  private:
    size_t index(int x, int y, int z) const {
        return (size_t(z) * size_t(ny_) + size_t(y)) * size_t(nx_) + size_t(x);
    }
    T at(int x, int y, int z) const {
        if (x < 0 || y < 0 || z < 0 || x >= nx_ || y >= ny_ || z >= nz_) return T(0);
        return values_[index(x, y, z)];
    }

    int nx_ = 0, ny_ = 0, nz_ = 0;
    std::vector<T> values_;
};

}  // namespace pm
