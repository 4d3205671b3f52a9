#include "scene/light_sampler.h"

#include <algorithm>

namespace pm {

LightSampler::LightSampler(const std::vector<Light>& lights) {
    double total = 0;
    std::vector<double> power;
    for (const Light& l : lights) {
        const RGB p = l.power();
        power.push_back(std::max(0.0, (double{p.r} + p.g + p.b) / 3.0));
        total += power.back();
    }
    all_ = lights.size() <= kSampleAllUpTo;
    double below = 0;
    for (double p : power) {
        const double share = total > 0 ? p / total : 0.0;
        pmf_.push_back(static_cast<float>(share));
        below += share;
        cdf_.push_back(below);
    }
}

int LightSampler::sample(float u, float& pmf) const {
    const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), double{u});
    // Rounding can leave the last cdf entry just below u: the last light with a share.
    auto i = static_cast<int>(
        std::min<std::ptrdiff_t>(it - cdf_.begin(), static_cast<std::ptrdiff_t>(cdf_.size()) - 1));
    while (i >= 0 && pmf_[static_cast<size_t>(i)] == 0) --i;
    pmf = i >= 0 ? pmf_[static_cast<size_t>(i)] : 0.0f;
    return i;
}

}  // namespace pm
