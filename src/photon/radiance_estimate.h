// Reflected radiance from the photon map: the density estimate of Jensen eqs. 6 and 7.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "core/rgb.h"
#include "core/vec3.h"
#include "photon/photon_map.h"

namespace pm {

struct EstimateOptions {
    uint32_t photonCount = 50;                                 ///< n: the nearest photons gathered
    float maxRadius = std::numeric_limits<float>::infinity();  ///< search limit, scene units
    /// Jensen's cone filter: photon p at distance d_p weighs w_p = 1 - d_p / (k r).
    bool coneFilter = false;
    float coneK = 1.0f;  ///< k >= 1; 1 gives zero weight at the boundary
};

/// Per-thread working memory for estimateRadiance(): grows to the largest photonCount once, so
/// calls do not allocate. One per thread; never shared between concurrent calls.
struct EstimateScratch {
    std::vector<PhotonNeighbor> neighbors;
};

/// L_r(x, w) ~ (1 / (pi r^2)) sum_p f_r(x, w_p, w) Delta Phi_p   (Jensen eqs. 6 and 7)
/// over the photonCount nearest photons within maxRadius that arrived on the side of n
/// (dot(w_p, n) > 0); r is the distance to the farthest of them. Photons from behind are skipped
/// during the search, not after it, so the estimate still uses photonCount photons and r is the
/// radius of the disc they fill. `f(Vec3 wp)` returns f_r(x, wp, w) as RGB for the fixed outgoing
/// direction w (a Lambertian caller returns a constant). Returns black when no photon is found,
/// or when all found photons lie exactly at x (r = 0: no disc to divide by).
///
/// Expectation, for photons of a uniform density E / Delta Phi on a plane: the n-th photon lies on
/// the boundary of the disc, so the plain estimate averages f E n / (n - 1) (bias 1 / (n - 1)); the
/// cone filter with coneK = 1 gives that photon zero weight and averages exactly f E.
template <class F>
RGB estimateRadiance(const PhotonMap& map, Vec3 x, Vec3 n, const EstimateOptions& options,
                     EstimateScratch& scratch, F&& f) {
    if (scratch.neighbors.size() < options.photonCount)
        scratch.neighbors.resize(options.photonCount);
    const KNearestResult found =
        map.kNearest(x, options.photonCount, options.maxRadius, scratch.neighbors,
                     [n](const Photon& p) { return p.arrivedFromSideOf(n); });
    if (found.empty() || found.maxDistance2 <= 0) return RGB(0.0f);

    RGB sum;
    if (!options.coneFilter) {
        for (const PhotonNeighbor& nb : found.neighbors) {
            const Photon& p = map[nb.index];
            sum += f(p.direction()) * p.power;
        }
        return sum * (1.0f / (std::numbers::pi_v<float> * found.maxDistance2));  // eq. 7
    }
    // Cone filter: the weights integrate to (1 - 2 / (3k)) pi r^2 over the disc, so dividing by
    // that keeps a uniform density's estimate unchanged.
    const float r = std::sqrt(found.maxDistance2);
    const float invKr = 1.0f / (options.coneK * r);
    for (const PhotonNeighbor& nb : found.neighbors) {
        const Photon& p = map[nb.index];
        const float w = 1.0f - std::sqrt(nb.distance2) * invKr;
        sum += f(p.direction()) * p.power * w;
    }
    const float normalisation = 1.0f - 2.0f / (3.0f * options.coneK);
    return sum * (1.0f / (normalisation * std::numbers::pi_v<float> * found.maxDistance2));
}

}  // namespace pm
