// The Henyey–Greenstein phase function of a participating medium: the angular distribution of
// light scattered at a point, normalised over the sphere (∫ p dω = 1).
#pragma once

#include <cmath>

#include "core/frame.h"
#include "core/sampling.h"
#include "core/vec3.h"

namespace pm {

struct PhaseSample {
    Vec3 wi;    ///< unit direction toward where the light comes from
    float pdf;  ///< solid-angle density of wi, equal to p(wo, wi): the weight p / pdf is 1
};

class HenyeyGreenstein {
  public:
    /// g in (−1, 1): the mean cosine of the scattering angle (0 isotropic, > 0 forward).
    explicit HenyeyGreenstein(float g = 0) : g_(g) {}
    float g() const { return g_; }

    /// p(wo, wi) for light arriving from wi (unit, toward the light) and leaving along wo
    /// (unit, toward the viewer): light travels along −wi and then wo, so the scattering angle
    /// θ has cos θ = −wo·wi, and p = (1 − g²) / (4π (1 + g² − 2g cos θ)^{3/2}).
    float p(Vec3 wo, Vec3 wi) const { return density(-dot(wo, wi)); }

    /// Draws wi with density p(wo, wi) (the inverse of HG's cumulative distribution in cos θ).
    PhaseSample sample(Vec3 wo, float u1, float u2) const {
        float cosTheta;
        if (std::abs(g_) < 1e-3f) {
            cosTheta = 1 - 2 * u1;
        } else {
            const float s = (1 - g_ * g_) / (1 + g_ - 2 * g_ * u1);
            cosTheta = (1 + g_ * g_ - s * s) / (2 * g_);
        }
        cosTheta = std::clamp(cosTheta, -1.0f, 1.0f);
        const float sinTheta = std::sqrt(std::max(0.0f, 1 - cosTheta * cosTheta));
        const float phi = 2 * kPi * u2;
        // v = −wi, the direction the light travelled before scattering, at θ from wo.
        const Vec3 v =
            Frame(wo).toWorld({sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta});
        return {-v, density(cosTheta)};
    }

  private:
    float density(float cosTheta) const {
        const float denom = 1 + g_ * g_ - 2 * g_ * cosTheta;
        return (1 - g_ * g_) / (4 * kPi * denom * std::sqrt(std::max(denom, 1e-12f)));
    }
    float g_;
};

}  // namespace pm
