// The part of a radiance estimate's disc that lies on a surface like the query point's: where
// the disc of a radius-limited estimate reaches past an edge or across a thin object (a chair
// leg, a slat, a desk's rim), eq. 7 divides the photons it found by area on which none could
// land, and the estimate comes out dark by that share.
#pragma once

#include "core/rng.h"
#include "core/vec3.h"
#include "photon/radiance_estimate.h"

namespace pm {

class Scene;

/// The fraction of the disc of centre x, unit normal n and radius `radius` over which a
/// surface lies within `thickness` of its plane with a normal within 60° of n (the photons an
/// estimate there may use: radiance_estimate.h), from 36 probe rays along −n through
/// points of the disc, one uniform in each of 36 equal-area strata (an unbiased estimate of
/// the fraction, with a stratified estimate's low variance: dividing by it is biased up by
/// about Var/c², 1% on a strip covering a third of the disc, where 16 probes gave 11%). At
/// least 1/36 (x itself lies on the surface).
float discCoverage(const Scene& scene, Vec3 x, Vec3 n, float radius, float thickness, Rng& rng);

/// discCoverage(), or 1 without its probes where 4 probes evenly around 0.9 of the radius (at a
/// random rotation) all find a surface there: a point away from edges costs 4 rays, not 36
/// (SPPM asks at every visible point of every pass). A gap inside the disc that all four
/// straddle goes uncounted, as it would with no coverage at all.
float rimCheckedDiscCoverage(const Scene& scene, Vec3 x, Vec3 n, float radius, float thickness,
                             Rng& rng);

/// estimateRadiance() at a point of `scene`; with options.discCoverage, an estimate limited by
/// maxRadius (fewer than photonCount photons found) is divided by its disc's coverage c:
/// Σ f ΔΦ / (c π r²). The probes are drawn from rng only when they are cast.
template <class F>
RGB coveredEstimate(const Scene& scene, const PhotonMap& map, Vec3 x, Vec3 n,
                    const EstimateOptions& options, EstimateScratch& scratch, F&& f, bool bothSides,
                    Rng& rng) {
    bool radiusLimited = false;
    RGB L = estimateRadiance(map, x, n, options, scratch, f, bothSides, &radiusLimited);
    if (!options.discCoverage || !radiusLimited || L.isBlack()) return L;
    return L / discCoverage(scene, x, n, options.maxRadius, options.maxPlaneDistance, rng);
}

}  // namespace pm
