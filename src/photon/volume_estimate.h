// In-scattered radiance from the volume photon map: the 3-D density estimate of Jensen and
// Christensen 1998 (Jensen's book, eq. 10.9).
#pragma once

#include <cmath>
#include <numbers>

#include "core/rgb.h"
#include "core/vec3.h"
#include "medium/phase_function.h"
#include "photon/photon_map.h"
#include "photon/radiance_estimate.h"

namespace pm {

/// Σ_p p(wo, w_p) ΔΦ_p / ((4/3) π r³) over the photonCount nearest volume photons within
/// maxRadius (of at most options.maxPhotonDepth scattering events), r the distance to the farthest
/// (or maxRadius when fewer were found, as estimateRadiance does). Photons are stored at every real
/// collision, whose density is σt times the fluence, so this estimates σt L_s(x, wo); Jensen's L_s
/// = (1/σs) Σ p ΔΦ / ((4/3) π r³) is the same for photons stored at scattering events only. wo
/// points toward the viewer; w_p (Photon::direction) back where the photon came from. Black when
/// nothing is found.
inline RGB estimateVolumeRadiance(const PhotonMap& map, Vec3 x, Vec3 wo,
                                  const HenyeyGreenstein& phase, const EstimateOptions& options,
                                  EstimateScratch& scratch) {
    if (map.empty()) return RGB(0.0f);
    if (scratch.neighbors.size() < options.photonCount)
        scratch.neighbors.resize(options.photonCount);
    const int maxDepth = options.maxPhotonDepth;
    const KNearestResult found =
        map.kNearest(x, options.photonCount, options.maxRadius, scratch.neighbors,
                     [maxDepth](const Photon& p) { return p.depth() <= maxDepth; });
    if (found.empty()) return RGB(0.0f);
    const bool radiusLimited =
        found.size() < options.photonCount && std::isfinite(options.maxRadius);
    const float r2 = radiusLimited ? options.maxRadius * options.maxRadius : found.maxDistance2;
    if (r2 <= 0) return RGB(0.0f);  // all photonCount photons at x: no ball to divide by
    RGB sum;
    for (const PhotonNeighbor& nb : found.neighbors) {
        const Photon& p = map[nb.index];
        sum += p.power * phase.p(wo, p.direction());
    }
    const float volume = 4.0f / 3.0f * std::numbers::pi_v<float> * r2 * std::sqrt(r2);
    return sum / volume;
}

}  // namespace pm
