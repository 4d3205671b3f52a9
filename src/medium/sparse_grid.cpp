#include "medium/sparse_grid.h"

#include <algorithm>
#include <cmath>

namespace pm {

std::vector<float> SparseGrid::cellMaxima(int resolution) const {
    std::vector<float> maxima(size_t(resolution) * size_t(resolution) * size_t(resolution), 0.0f);
    tree_->forEachBlock([&](const std::array<int, 3>& lo, const std::array<int, 3>& hi, float m) {
        if (!(m > 0)) return;
        int c0[3], c1[3];
        for (int a = 0; a < 3; ++a) {
            // Index x is unit coordinate (x − lo + ½) / n; a lookup blends a voxel within one
            // voxel of it.
            auto cell = [&](double x) {
                const double u = (x - lo_[a] + 0.5) / n_[a];
                return int(std::clamp(std::floor(u * resolution), -1.0, double(resolution)));
            };
            c0[a] = std::max(cell(double(lo[a]) - 1), 0);
            c1[a] = std::min(cell(double(hi[a]) + 1), resolution - 1);
            if (c0[a] > c1[a]) return;
        }
        for (int z = c0[2]; z <= c1[2]; ++z)
            for (int y = c0[1]; y <= c1[1]; ++y)
                for (int x = c0[0]; x <= c1[0]; ++x) {
                    float& v =
                        maxima[(size_t(z) * resolution + size_t(y)) * resolution + size_t(x)];
                    v = std::max(v, m);
                }
    });
    return maxima;
}

}  // namespace pm
