// The Trowbridge–Reitz (GGX) distribution of microfacet normals, anisotropic, as pbrt-v4's
// TrowbridgeReitzDistribution defines it: the normals' density D (Trowbridge & Reitz 1975; Walter
// et al. 2007), Smith's masking Λ with the height-correlated masking-shadowing G (Heitz 2014),
// the distribution of normals visible from a direction and its sampler (Heitz 2018). Local
// shading frame: z the macro-surface normal, x the tangent (α_x along it, α_y across).
#pragma once

#include <algorithm>
#include <cmath>

#include "core/sampling.h"
#include "core/vec2.h"
#include "core/vec3.h"

namespace pm {

/// TrowbridgeReitz::mirrorAlbedo's answer.
struct MirrorAlbedo {
    float albedo = 1;       ///< E(ω) in [0, 1]
    float facetCosine = 1;  ///< the E-weighted mean of ω · ω_m
};

class TrowbridgeReitz {
  public:
    TrowbridgeReitz() = default;
    TrowbridgeReitz(float alphaX, float alphaY) : alphaX_(alphaX), alphaY_(alphaY) {}

    /// pbrt-v4's `remaproughness`: the α of a user's roughness, α = √r.
    static float roughnessToAlpha(float roughness) { return std::sqrt(std::max(roughness, 0.0f)); }

    float alphaX() const { return alphaX_; }
    float alphaY() const { return alphaY_; }
    /// pbrt-v4's threshold: below it the surface is a mirror (a delta lobe), since a lobe that
    /// narrow cannot be sampled by light sampling nor found by BSDF sampling in finite time.
    bool effectivelySmooth() const { return std::max(alphaX_, alphaY_) < 1e-3f; }

    /// D(ω_m) = 1 / (π α_x α_y cos⁴θ_m (1 + tan²θ_m (cos²φ/α_x² + sin²φ/α_y²))²), the density
    /// of normals per unit macro-surface area (∫ D cos θ_m dω_m = 1), written without angles as
    /// 1 / (π α_x α_y (x²/α_x² + y²/α_y² + z²)²) for the unit ω_m = (x, y, z).
    float D(Vec3 wm) const {
        const float x = wm.x / alphaX_, y = wm.y / alphaY_, s = x * x + y * y + wm.z * wm.z;
        return 1.0f / (kPi * alphaX_ * alphaY_ * s * s);
    }
    /// Smith's Λ(ω) = (√(1 + α(φ)² tan²θ) − 1) / 2, α(φ)² = α_x² cos²φ + α_y² sin²φ (Heitz 2014
    /// eq. 86); 0 at grazing ω, as pbrt-v4 (where every lobe is 0 anyway).
    float lambda(Vec3 w) const {
        const float z2 = w.z * w.z;
        if (z2 == 0) return 0.0f;
        const float a2t2 =
            (alphaX_ * alphaX_ * w.x * w.x + alphaY_ * alphaY_ * w.y * w.y) / z2;  // α² tan²θ
        return (std::sqrt(1.0f + a2t2) - 1.0f) * 0.5f;
    }
    /// The fraction of normals visible from ω: G1 = 1 / (1 + Λ(ω)).
    float G1(Vec3 w) const { return 1.0f / (1.0f + lambda(w)); }
    /// Height-correlated masking-shadowing G = 1 / (1 + Λ(ω_o) + Λ(ω_i)) (Heitz 2014 eq. 99).
    float G(Vec3 wo, Vec3 wi) const { return 1.0f / (1.0f + lambda(wo) + lambda(wi)); }
    /// The density of normals visible from ω, D_ω(ω_m) = G1(ω) / |cos θ| · D(ω_m) |ω · ω_m|
    /// (Heitz 2014 eq. 2, Heitz 2018 eq. 1): it integrates to 1 over the hemisphere.
    float visibleD(Vec3 w, Vec3 wm) const {
        const float c = std::abs(w.z);
        return c > 0 ? G1(w) / c * D(wm) * std::abs(dot(w, wm)) : 0.0f;
    }
    /// A normal of density visibleD(ω, ·) from two uniform numbers (Heitz 2018): the hemisphere
    /// configuration is stretched to α = 1, where the visible normals project onto a disk whose
    /// far half is foreshortened by (1 + cos θ) / 2; sampled there, projected back up, unstretched.
    Vec3 sampleVisibleNormal(Vec3 w, Vec2 u) const;

    /// What single scattering off mirror facets (F = 1) keeps of the light arriving from ω,
    /// E(ω) = ∫ D G / (4 |cos θ_o cos θ_i|) |cos θ_i| dω_i over the reflected hemisphere (the
    /// rest is the multiple scattering between facets that the model leaves out), and the mean
    /// ω · ω_m of the facets that carry it (where a Fresnel factor is best evaluated). Read
    /// from a table of the isotropic distribution over (cos θ, α), bilinearly (microfacet.cpp
    /// says how it is computed); an anisotropic one reads it at √((α_x² + α_y²) / 2), within 0.02
    /// of its own E up to 45° from the normal and 0.07 up to 75° (tests/microfacet_test.cpp).
    MirrorAlbedo mirrorAlbedo(Vec3 w) const;

  private:
    float alphaX_ = 0, alphaY_ = 0;
};

}  // namespace pm
