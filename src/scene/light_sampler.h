// Which lights a shading point samples for direct light. A few lights are all sampled, one
// shadow ray each (the least noise for their cost); beyond kSampleAllUpTo, one light per
// vertex chosen in proportion to its power (pbrt-v4's PowerLightSampler), so that the cost of
// next-event estimation does not grow with the number of lights.
#pragma once

#include <vector>

#include "scene/light.h"

namespace pm {

class LightSampler {
  public:
    static constexpr size_t kSampleAllUpTo = 8;

    LightSampler() = default;
    /// Probabilities proportional to each light's power (the channel average), in double: the
    /// same measure that splits the photon budget (photon/emission.h).
    explicit LightSampler(const std::vector<Light>& lights);

    /// Calls f(light index, pmf) for each light a shading point samples: every light with
    /// pmf 1, or the one that u ∈ [0, 1) picks with its probability. Lights that emit nothing
    /// are never sampled.
    template <class F>
    void forEachSample(float u, F&& f) const {
        if (all_) {
            for (size_t i = 0; i < pmf_.size(); ++i)
                if (pmf_[i] > 0) f(static_cast<int>(i), 1.0f);
            return;
        }
        float pmf = 0;
        const int i = sample(u, pmf);
        if (i >= 0) f(i, pmf);
    }
    /// The probability that light i is among the samples (1 when all are sampled).
    float pmf(int i) const { return all_ ? 1.0f : pmf_[static_cast<size_t>(i)]; }

    /// The light that u ∈ [0, 1) picks by power, and its probability in `pmf`; -1 if no light
    /// emits.
    int sample(float u, float& pmf) const;

  private:
    std::vector<float> pmf_;   ///< by power (0 for a light that emits nothing)
    std::vector<double> cdf_;  ///< cdf_[i]: the probability of the lights up to i
    bool all_ = true;
};

}  // namespace pm
