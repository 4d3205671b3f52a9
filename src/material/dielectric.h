// pbrt-v4's DielectricBxDF when rough: a Trowbridge–Reitz interface between wo's side (index 1)
// and the other (relative index eta = η_t / η_i), reflecting and refracting at each microfacet
// by its Fresnel factor (Walter et al. 2007). With the generalised half vector
// ω_m = ±(η' ω_i + ω_o) (η' = 1 in reflection, eta in transmission), facing +z:
//   reflection   f = D G F / (4 |cos θ_o cos θ_i|)
//   transmission f = D G (1 − F) |ω_i·ω_m| |ω_o·ω_m| / (|cos θ_o cos θ_i| (ω_i·ω_m + ω_o·ω_m/η')²)
// with 1/η'² on radiance (Veach 5.2), scaled by the tint t. The smooth case (α < 10⁻³ or
// eta = 1) is SmoothDielectricLobe's, exactly.
#pragma once

#include <optional>

#include "core/vec2.h"
#include "material/lobe.h"
#include "material/microfacet.h"

namespace pm {

struct DielectricLobe {
    TrowbridgeReitz distribution;
    float eta = 1.5f;  ///< η_t / η_i, the other side over wo's
    RGB t{1.0f};       ///< tint of both events (pbrt's dielectric: 1)
    /// The events kept (pbrt-v4's BxDFReflTransFlags): with one, the lobe is that part alone,
    /// sampled with probability 1 (as a layered BSDF's walk asks, src/material/layered.h).
    LobeFlags events = LobeFlags::Reflection | LobeFlags::Transmission;

    LobeFlags flags() const {
        return LobeFlags::Glossy | (events & (LobeFlags::Reflection | LobeFlags::Transmission));
    }
    RGB f(Vec3 wo, Vec3 wi, TransportMode mode) const;
    /// Visible normals' density through the half vector's Jacobian, times the event's Fresnel
    /// share: R · D_ωo / (4 |ω_o·ω_m|), or T · D_ωo |ω_i·ω_m| / (ω_i·ω_m + ω_o·ω_m/η)² (the
    /// share 1 when one event is kept).
    float pdf(Vec3 wo, Vec3 wi, TransportMode mode) const;
    /// A visible normal, then reflection with probability F(ω_o·ω_m) (uc < F; 1 or 0 when one
    /// event is kept), else refraction
    /// through it; nullopt when the direction falls on the wrong side (the single-scattering
    /// model's loss). Weight t G / G1(ω_o), and 1/η² for refraction in radiance mode.
    std::optional<LobeSample> sample(Vec3 wo, float uc, Vec2 u, TransportMode mode) const;
    /// t (E_R + E_T s), s = 1/η² on radiance, 1 on importance: what single scattering reflects
    /// and transmits from ω_o, from a table over (cos θ, α, η) computed once (dielectric.cpp),
    /// at the root mean square α when anisotropic; η clamped to [1/3, 3]. For isotropic
    /// α >= 0.1 up to 80°: importance (the photons') within 3% of the integral; radiance within
    /// 10%, the worst just past the critical angle of light leaving, where E_T / η² falls
    /// steeply between the nodes; at α = 0.05 and 87°, 12% (tests/dielectric_test.cpp). The
    /// roulette stays unbiased whatever the estimate.
    RGB albedo(Vec3 wo, TransportMode mode) const;

  private:
    /// The half vector of wo and wi facing +z, or false when there is none (grazing, opposite,
    /// or a facet seen from behind by either direction).
    bool halfVector(Vec3 wo, Vec3 wi, Vec3& wm, float& etap) const;
};

}  // namespace pm
