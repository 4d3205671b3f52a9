// pbrt-v4's LayeredBxDF (Pharr, Jakob & Humphreys, 4th ed., §14.3; Guo et al. 2018,
// "Position-free Monte Carlo simulation for arbitrary layered BSDFs") for its coateddiffuse and
// coatedconductor: a dielectric coat (smooth or Trowbridge–Reitz rough) over a base (Lambertian
// or a conductor), with a homogeneous slab of unit extinction, `thickness`, scattering albedo
// and Henyey–Greenstein g between them. f and pdf are estimates by random walks in the slab
// (their numbers drawn from a hash of the directions, so each is a fixed function of (ω_o, ω_i)
// and a render does not depend on threads); sampling follows one walk out of the slab.
// docs/materials.md has the equations.
//
// Our BSDF keeps delta and non-delta lobes apart (bsdf.h), pbrt-v4's layered BxDF has both, so
// a coated material at a hit is up to three lobes (Material::addLobes):
// - the coat's reflection: the dielectric lobe (smooth or rough) restricted to reflection, exact;
// - light that crosses a smooth coat, bounces unscattered between it and a smooth conductor and
//   leaves along the mirror direction: CoatedMirrorLobe, a delta lobe summed in closed form;
// - the rest, a LayeredLobe: every path through the slab that meets a non-delta event (of
//   pbrt-v4's f, all but the coat's reflection, which the first lobe has).
#pragma once

#include <optional>

#include "core/vec2.h"
#include "material/conductor.h"
#include "material/dielectric.h"
#include "material/lambertian.h"
#include "material/lobe.h"
#include "material/specular.h"

namespace pm {

/// The coat's interface between the outside (index 1) and the slab (index eta), seen from
/// above (ω_o.z > 0, outside) or from below (ω_o.z < 0, inside the slab): the rough dielectric
/// lobe, or the smooth one when effectively smooth, turned upside down for light inside.
struct CoatInterface {
    TrowbridgeReitz distribution;
    float eta = 1.5f;

    bool smooth() const { return eta == 1 || distribution.effectivelySmooth(); }
    /// f of both events (0 for a smooth interface).
    RGB f(Vec3 wo, Vec3 wi, TransportMode mode) const;
    /// The density of sample(wo, ·, events) (0 for a smooth interface).
    float pdf(Vec3 wo, Vec3 wi, TransportMode mode, LobeFlags events) const;
    /// One event among `events` (Reflection, Transmission or both), as the dielectric lobes
    /// sample it: a kept event alone has probability 1 and its own weight.
    std::optional<LobeSample> sample(Vec3 wo, float uc, Vec2 u, TransportMode mode,
                                     LobeFlags events) const;
};

/// The slab between the coat and the base: unit extinction over `thickness`, single-scattering
/// albedo and Henyey–Greenstein g (pbrt-v4's defaults 0.01, 0, 0), and the walk's limits.
struct CoatSlab {
    float thickness = 0.01f;
    RGB albedo;
    float g = 0;
    int maxDepth = 10;  ///< interface and medium events per walk
    int nSamples = 1;   ///< walks per estimate of f and pdf

    bool scatters() const { return !albedo.isBlack(); }
    /// Transmittance along ω across a height dz: exp(−|dz / cos θ|) (pbrt-v4's Tr).
    float transmittance(float dz, Vec3 w) const;
};

/// pbrt-v4's LayeredBxDF<DielectricBxDF, Base, twoSided = true> less the coat's reflection and
/// the delta paths (the header says why): Base is LambertianLobe (coateddiffuse) or
/// ConductorLobe (coatedconductor, its η and k relative to the coat's index).
template <class Base>
struct LayeredLobe {
    /// pdf() is not the density of sample() (Bsdf::sample then keeps a sample's own weight).
    static constexpr bool kEstimatedPdf = true;

    CoatInterface top;
    Base base;
    CoatSlab slab;

    LobeFlags flags() const;
    /// pbrt-v4's estimate (§14.3.2) less the coat's reflection: nSamples walks from ω_o into
    /// the slab, each joined to ω_i by next-event estimation through the coat at every
    /// base bounce and medium scattering (MIS by the power heuristic against the walk's own
    /// next direction). One change: the MIS weight of the walk's own direction w takes the
    /// density with which the coat sampled from ω_i gives −w, pdf(ω_i → −w); pbrt-v4 takes
    /// pdf(−w → ω_i), which differs for a rough coat and biases f up (+7% of the light through
    /// a coat of α = 0.3 against a brute-force simulation, tests/layered_test.cpp).
    /// Reflection only (the base is opaque): 0 unless both are above.
    RGB f(Vec3 wo, Vec3 wi, TransportMode mode) const;
    /// pbrt-v4's estimate (§14.3.3) less the coat's reflection: the coat–base–coat (TRT) term,
    /// mixed as pbrt-v4 does with the uniform density, 0.9 / 4π + 0.1 × estimate.
    /// It is not the density of sample() (no closed form exists): it serves MIS, which needs it
    /// to be the same function wherever it is asked (it is: a fixed function of the directions).
    float pdf(Vec3 wo, Vec3 wi, TransportMode mode) const;
    /// The walk of pbrt-v4's Sample_f: into the slab through the coat (its reflection is a lobe
    /// of its own), then events in the slab until one leaves through the
    /// coat; a walk that leaves unscattered through smooth events only is CoatedMirrorLobe's
    /// (nullopt here). Weight: the walk's product of f |cos| / pdf, E[weight] over a set of
    /// directions = ∫ f |cos θ_i| there. pdf: this->pdf at the direction (as pbrt-v4's
    /// integrators ask for a layered sample, whose walk density is unknown).
    std::optional<LobeSample> sample(Vec3 wo, float uc, Vec2 u, TransportMode mode) const;
    /// An estimate, in closed form from the coat's and the base's tabulated albedos
    /// (docs/materials.md, "Layered albedo"): exact in the limit of a smooth coat, a Lambertian
    /// base and a non-scattering slab, within a few per cent otherwise
    /// (tests/layered_test.cpp). The photon roulette stays unbiased whatever it is.
    RGB albedo(Vec3 wo, TransportMode mode) const;
};

using CoatedDiffuseLobe = LayeredLobe<LambertianLobe>;
using CoatedConductorLobe = LayeredLobe<ConductorLobe>;

/// A smooth coat over a smooth conductor: the light that enters at θ_o, reflects between the
/// conductor and the coat unscattered k times (k < maxDepth / 2, as the walk's depth allows)
/// and leaves along the mirror direction. Weight per channel
/// T(θ_o)² R(θ_t) τ² Σ_k (R(θ_t) F(θ_o) τ²)^k, T = 1 − F the coat's Fresnel transmittance,
/// R the conductor's at the refracted angle θ_t, τ = exp(−thickness / cos θ_t) one crossing of
/// the slab (the η² of radiance cancel between entering and leaving).
struct CoatedMirrorLobe {
    float eta = 1.5f;  ///< the coat's index
    RGB conductorEta;  ///< the conductor's η relative to the coat
    RGB conductorK;
    CoatSlab slab;

    LobeFlags flags() const { return LobeFlags::Specular | LobeFlags::Reflection; }
    RGB f(Vec3, Vec3, TransportMode) const { return RGB(0.0f); }
    float pdf(Vec3, Vec3, TransportMode) const { return 0.0f; }
    std::optional<LobeSample> sample(Vec3 wo, float uc, Vec2 u, TransportMode mode) const;
    RGB albedo(Vec3 wo, TransportMode mode) const;
    SpecularBranches branches(Vec3 wo, TransportMode mode) const;
};

}  // namespace pm
