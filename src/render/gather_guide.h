// Importance sampling of final-gather rays from the photons' incoming directions (Jensen 1995,
// "Importance driven path tracing using the photon map"): a histogram of the power the photons
// near a point brought from each cell of the hemisphere, mixed with the cosine distribution so
// that no direction is left out.
#pragma once

#include <array>

#include "core/frame.h"
#include "photon/photon_map.h"

namespace pm {

class GatherGuide {
  public:
    static constexpr int kCells = 8;  ///< cells per side of the (sin²θ, φ/2π) square
    /// Fraction of the density that follows the photons; the rest is cosine-distributed.
    static constexpr float kGuidedFraction = 0.5f;

    /// Histogram of the photons `found` around a point with shading frame `frame`, each cell
    /// weighted by the power (channel average) of the photons that arrived through it.
    GatherGuide(const PhotonMap& map, const KNearestResult& found, const Frame& frame);

    /// Maps a uniform u0 (which picks the cell, so stratifying u0 stratifies the rays) and
    /// (u1, u2) within the cell to a point of the square; returns the ray's weight, the ratio
    /// of the cosine density to this one (1/q), by which the gathered radiance is multiplied.
    float sample(float u0, float u1, float u2, float& s1, float& s2) const;

  private:
    std::array<float, size_t{kCells} * kCells> cdf_{};  ///< cumulative cell probabilities
    std::array<float, size_t{kCells} * kCells> prob_{};
};

}  // namespace pm
