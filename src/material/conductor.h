// pbrt-v4's ConductorBxDF: a Trowbridge–Reitz microfacet surface of a conductor of complex index
// η + i k per channel. Rough: the Torrance–Sparrow BRDF f = D(ω_m) G(ω_o, ω_i) F(ω_o · ω_m) /
// (4 cos θ_o cos θ_i) with ω_m the half vector, sampled by visible normals; effectively smooth
// (α < 10⁻³): a delta reflection of weight F(cos θ_o).
#pragma once

#include <optional>

#include "core/vec2.h"
#include "material/lobe.h"
#include "material/microfacet.h"
#include "material/specular.h"

namespace pm {

struct ConductorLobe {
    TrowbridgeReitz distribution;
    RGB eta;  ///< η per channel, relative to the outside
    RGB k;    ///< extinction coefficient per channel

    LobeFlags flags() const {
        return LobeFlags::Reflection |
               (distribution.effectivelySmooth() ? LobeFlags::Specular : LobeFlags::Glossy);
    }
    RGB f(Vec3 wo, Vec3 wi, TransportMode mode) const;
    /// D_ωo(ω_m) / (4 |ω_o · ω_m|): the density of ω_i = reflect(ω_o, ω_m) for visible normals.
    float pdf(Vec3 wo, Vec3 wi, TransportMode mode) const;
    /// The mirror direction about a visible normal; nullopt when it falls below the surface
    /// (the light the single-scattering model loses). Weight F G / G1(ω_o).
    std::optional<LobeSample> sample(Vec3 wo, float uc, Vec2 u, TransportMode mode) const;
    /// Smooth: F(cos θ_o), exact. Rough: E(ω_o) F(c̄), the distribution's tabulated albedo at
    /// F = 1 times the Fresnel factor at the mean cosine c̄ of the facets that reflect (an
    /// estimate: for copper up to α = 1 within 5%, the worst at grazing angles,
    /// tests/conductor_test.cpp).
    RGB albedo(Vec3 wo, TransportMode mode) const;
    /// The smooth conductor's one branch.
    SpecularBranches branches(Vec3 wo, TransportMode mode) const;
};

}  // namespace pm
