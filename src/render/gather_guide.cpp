#include "render/gather_guide.h"

#include <algorithm>

#include "core/sampling.h"

namespace pm {

GatherGuide::GatherGuide(const PhotonMap& map, const KNearestResult& found, const Frame& frame) {
    constexpr int n = kCells * kCells;
    std::array<float, n> power{};
    float total = 0;
    for (const PhotonNeighbor& nb : found.neighbors) {
        const Photon& p = map[nb.index];
        Vec3 local = frame.toLocal(p.direction());
        if (local.z <= 0) continue;
        float u1, u2;
        cosineHemispherePolarInverse(local, u1, u2);
        int cell = std::min(static_cast<int>(u2 * kCells), kCells - 1) * kCells +
                   std::min(static_cast<int>(u1 * kCells), kCells - 1);
        float w = p.power.average();
        power[static_cast<size_t>(cell)] += w;
        total += w;
    }
    float guided = total > 0 ? kGuidedFraction : 0.0f;
    float running = 0;
    for (int c = 0; c < n; ++c) {
        prob_[c] = (1.0f - guided) / n + (total > 0 ? guided * power[c] / total : 0.0f);
        running += prob_[c];
        cdf_[c] = running;
    }
}

float GatherGuide::sample(float u0, float u1, float u2, float& s1, float& s2) const {
    constexpr int n = kCells * kCells;
    float target = u0 * cdf_[n - 1];
    int cell = static_cast<int>(std::upper_bound(cdf_.begin(), cdf_.end(), target) - cdf_.begin());
    cell = std::min(cell, n - 1);
    const int column = cell % kCells, row = cell / kCells;
    s1 = (static_cast<float>(column) + u1) / kCells;
    s2 = (static_cast<float>(row) + u2) / kCells;
    // Density in the square is prob · n (the cosine distribution's is 1).
    return 1.0f / (prob_[cell] * n);
}

}  // namespace pm
