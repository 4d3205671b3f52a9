// Reflected radiance from the photon map: the density estimate of Jensen eqs. 6 and 7.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "core/rgb.h"
#include "core/vec3.h"
#include "photon/photon_map.h"
#include "scene/render_settings.h"

namespace pm {

/// A photon farther from the tangent plane than this share of the search radius belongs to
/// another surface (a wall meeting the floor, an object resting on it): the estimates' and
/// SPPM's maxPlaneDistance.
inline constexpr float kPlaneDistanceFraction = 0.2f;
/// A photon whose surface normal makes a cosine below this with n lies on another surface:
/// EstimateOptions::minNormalCosine's default, and the disc coverage's probes'.
inline constexpr float kMinNormalCosine = 0.5f;

struct EstimateOptions {
    uint32_t photonCount = 50;                                 ///< n: the nearest photons gathered
    float maxRadius = std::numeric_limits<float>::infinity();  ///< search limit, scene units
    /// Photons farther than this from the tangent plane at x are not used: near corners and
    /// contact shadows they lie on another surface (no light leaks). Scene units.
    float maxPlaneDistance = std::numeric_limits<float>::infinity();
    /// Photons whose surface normal makes a cosine below this with n lie on another surface
    /// (the floor beside a wall passes the plane test within maxPlaneDistance of the wall, but
    /// not this one). cos 60°: a curved surface turns that far only over a disc as wide as its
    /// radius of curvature, where the estimate is meaningless anyway.
    float minNormalCosine = kMinNormalCosine;
    EstimateFilter filter = EstimateFilter::Box;
    float coneK = 1.0f;  ///< k >= 1; 1 gives zero weight at the boundary
    /// Photons whose paths have more scattering events than this (Photon::depth) are not used:
    /// the camera side's events plus the photon's keep the whole path within max_depth.
    int maxPhotonDepth = std::numeric_limits<int>::max();
    /// A radius-limited estimate at a surface divides by the part of its disc that the surface
    /// covers (photon/disc_coverage.h), where the caller knows the scene.
    bool discCoverage = false;
    /// When more photons than this are found (0: never), f is evaluated for this many of them
    /// only, a systematic sample from subsetOffset in [0, 1), and the sum scaled back: for a
    /// BSDF whose f is itself a random walk (layered), a hundred of them per estimate is most
    /// of a render's time.
    uint32_t bsdfSubset = 0;
    float subsetOffset = 0.5f;

    /// These options for a photon path of at most `depth` events.
    EstimateOptions withMaxPhotonDepth(int depth) const {
        EstimateOptions o = *this;
        o.maxPhotonDepth = depth;
        return o;
    }
};

/// The Gaussian filter's constants. Jensen prints α = 0.918 with β = 1.953, which integrates to
/// 0.531 over the disc and so underestimates radiance by 46.9% (García et al. 2014); α here is
/// the constant that integrates to 1, so a uniform density is estimated unchanged.
inline constexpr float kGaussianBeta = 1.953f;
inline const float kGaussianAlpha = [] {
    // ∫₀¹ [1 − (1 − e^{−βu/2}) / (1 − e^{−β})] du, u = d²/r².
    double b = kGaussianBeta;
    double inner = 1.0 - 2.0 / b * (1.0 - std::exp(-b / 2.0));
    return static_cast<float>(1.0 / (1.0 - inner / (1.0 - std::exp(-b))));
}();

/// Per-thread working memory for estimateRadiance(): grows to the largest photonCount once, so
/// calls do not allocate. One per thread; never shared between concurrent calls.
struct EstimateScratch {
    std::vector<PhotonNeighbor> neighbors;
    std::vector<BeamPhoton> beam;  ///< the beam radiance estimate's photons
};

/// L_r(x, w) ~ (1 / (pi r^2)) sum_p f_r(x, w_p, w) Delta Phi_p   (Jensen eqs. 6 and 7)
/// over the photonCount nearest photons within maxRadius that arrived on the side of n
/// (dot(w_p, n) > 0), lie on a surface like x's (near its tangent plane, normal close to n) and
/// whose paths have at most options.maxPhotonDepth scattering events;
/// with `bothSides` (a BSDF that transmits diffusely or glossily) also those that arrived from
/// behind, stored with the normal on their own side (close to −n);
/// r is the distance to the farthest of them. Photons from behind are skipped
/// during the search, not after it, so the estimate still uses photonCount photons and r is the
/// radius of the disc they fill. `f(Vec3 wp)` returns f_r(x, wp, w) as RGB for the fixed outgoing
/// direction w (a Lambertian caller returns a constant). When fewer than photonCount photons lie
/// within a finite maxRadius, r is maxRadius. Returns black when no photon is found, or when all
/// photonCount photons lie exactly at x (r = 0: no disc to divide by).
///
/// Expectation, for photons of a uniform density E / Delta Phi on a plane: the n-th photon lies on
/// the boundary of the disc, so the plain estimate averages f E n / (n - 1) (bias 1 / (n - 1)); the
/// cone filter with coneK = 1 gives that photon zero weight and averages exactly f E.
/// `radiusLimited`, if given, is set when fewer than photonCount photons lay within a finite
/// maxRadius (the search disc was the area: photon/disc_coverage.h corrects it at edges).
template <class F>
RGB estimateRadiance(const PhotonMap& map, Vec3 x, Vec3 n, const EstimateOptions& options,
                     EstimateScratch& scratch, F&& f, bool bothSides = false,
                     bool* radiusLimited = nullptr) {
    if (scratch.neighbors.size() < options.photonCount)
        scratch.neighbors.resize(options.photonCount);
    const float thickness = options.maxPlaneDistance, minCosine = options.minNormalCosine;
    const int maxDepth = options.maxPhotonDepth;
    const KNearestResult found =
        map.kNearest(x, options.photonCount, options.maxRadius, scratch.neighbors,
                     [n, x, thickness, minCosine, bothSides, maxDepth](const Photon& p) {
                         if (p.depth() > maxDepth) return false;
                         if (std::abs(dot(p.position - x, n)) > thickness) return false;
                         if (p.arrivedFromSideOf(n)) return p.normalWithin(n, minCosine);
                         return bothSides && p.normalWithin(-n, minCosine);
                     });
    if (found.empty()) return RGB(0.0f);

    // Σ_p f_r ΔΦ_p w_p / (N π r²): N the filter's normalisation, so that a uniform density is
    // estimated unchanged (eq. 7 for the box filter).
    // Fewer than n photons within maxRadius: the search disc itself is the area they were
    // counted in. (The distance to the farthest of a few photons would bias the estimate by
    // m / (m - 1) for m photons: twice the radiance for two, unbounded for one.)
    const bool limited = found.size() < options.photonCount && std::isfinite(options.maxRadius);
    if (radiusLimited) *radiusLimited = limited;
    const float r2 = limited ? options.maxRadius * options.maxRadius : found.maxDistance2;
    // All n photons exactly at x: no disc to divide by. (A photon alone within maxRadius is
    // divided by the search disc, also when it lies at x itself, as the irradiance sites'
    // photons do: returning black there darkened sparse scenes' precomputed irradiance.)
    if (r2 <= 0) return RGB(0.0f);
    float normalisation = 1.0f;
    auto weight = [&](float d2) -> float {
        switch (options.filter) {
            case EstimateFilter::Box:
                return 1.0f;
            case EstimateFilter::Cone:
                return 1.0f - std::sqrt(d2 / r2) / options.coneK;
            case EstimateFilter::Gaussian:
                return kGaussianAlpha * (1.0f - (1.0f - std::exp(-kGaussianBeta * d2 / (2 * r2))) /
                                                    (1.0f - std::exp(-kGaussianBeta)));
        }
        return 1.0f;
    };
    if (options.filter == EstimateFilter::Cone)
        normalisation = 1.0f - 2.0f / (3.0f * options.coneK);
    RGB sum;
    auto add = [&](const PhotonNeighbor& nb) {
        const Photon& p = map[nb.index];
        sum += f(p.direction()) * p.power * weight(nb.distance2);
    };
    const auto count = static_cast<uint32_t>(found.size());
    if (options.bsdfSubset > 0 && count > options.bsdfSubset) {
        // Systematic sampling of m of the N photons (stride N/m from a random start): each is
        // taken with probability m/N, so the sum over them times N/m is the whole sum's
        // unbiased estimate, for m evaluations of f.
        const float stride = static_cast<float>(count) / static_cast<float>(options.bsdfSubset);
        for (uint32_t j = 0; j < options.bsdfSubset; ++j)
            add(found.neighbors[std::min(
                count - 1,
                static_cast<uint32_t>((options.subsetOffset + static_cast<float>(j)) * stride))]);
        sum = sum * stride;
    } else {
        for (const PhotonNeighbor& nb : found.neighbors) add(nb);
    }
    return sum * (1.0f / (normalisation * std::numbers::pi_v<float> * r2));  // eqs. 6, 7
}

}  // namespace pm
