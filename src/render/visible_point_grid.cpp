#include "render/visible_point_grid.h"

#include "core/error.h"
#include "core/parallel.h"

namespace pm {

VisiblePointGrid::VisiblePointGrid(const std::vector<Vec3>& points, float cell) {
    if (points.empty()) return;
    if (!(cell > 0) || !std::isfinite(cell)) throw Error("visible point grid: bad cell size");
    if (points.size() >= (uint64_t{1} << 32)) throw Error("visible point grid: too many points");
    invCell_ = 1.0f / cell;
    uint64_t slots = 1;
    while (slots < 2 * points.size()) slots <<= 1;  // load factor ≤ 1/2
    mask_ = slots - 1;

    // (slot, index) pairs sorted: unique keys, so the parallel sort's result is one order.
    std::vector<uint64_t> keyed(points.size());
    parallelFor(points.size(), [&](size_t i) {
        const Vec3& p = points[i];
        uint64_t slot = slotOf(cellOf(p.x), cellOf(p.y), cellOf(p.z));
        keyed[i] = slot << 32 | static_cast<uint64_t>(i);
    });
    parallelSort(keyed);

    order_.resize(points.size());
    starts_.assign(slots + 1, 0);
    parallelFor(keyed.size(),
                [&](size_t k) { order_[k] = static_cast<uint32_t>(keyed[k] & 0xffffffffu); });
    for (uint64_t key : keyed) ++starts_[(key >> 32) + 1];
    for (uint64_t s = 0; s < slots; ++s) starts_[s + 1] += starts_[s];
}

}  // namespace pm
