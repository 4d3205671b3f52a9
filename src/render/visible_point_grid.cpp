#include "render/visible_point_grid.h"

#include <algorithm>

#include "core/error.h"
#include "core/parallel.h"

namespace pm {

void VisiblePointGrid::build(std::span<const Vec3> points, std::span<const float> radii) {
    if (points.size() != radii.size()) throw Error("visible point grid: a radius per point");
    starts_.clear();
    entries_.clear();
    index_.clear();
    if (points.empty()) return;
    const float maxRadius = *std::max_element(radii.begin(), radii.end());
    const float cell = 2 * maxRadius;
    if (!(cell > 0) || !std::isfinite(cell)) throw Error("visible point grid: bad cell size");
    invCell_ = 1.0f / cell;
    if (points.size() >= (uint64_t{1} << 32)) throw Error("visible point grid: too many points");
    uint64_t slots = 1;
    while (slots < 2 * points.size()) slots <<= 1;  // load factor ≤ 1/2
    mask_ = slots - 1;

    // (slot, index) pairs sorted: unique keys, so the parallel sort's result is one order.
    keyed_.resize(points.size());
    parallelFor(points.size(), [&](size_t i) {
        const Vec3& p = points[i];
        keyed_[i] = uint64_t{slotOf(cellOf(p.x), cellOf(p.y), cellOf(p.z))} << 32 | i;
    });
    parallelSort(keyed_);

    entries_.resize(points.size());
    index_.resize(points.size());
    parallelFor(keyed_.size(), [&](size_t k) {
        const auto i = static_cast<uint32_t>(keyed_[k] & 0xffffffffu);
        entries_[k] = {points[i].x, points[i].y, points[i].z, radii[i] * radii[i]};
        index_[k] = i;
    });
    starts_.assign(slots + 1, 0);
    for (uint64_t key : keyed_) ++starts_[(key >> 32) + 1];
    for (uint64_t s = 0; s < slots; ++s) starts_[s + 1] += starts_[s];
}

}  // namespace pm
