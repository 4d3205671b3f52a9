// Jensen's material: RGB coefficients for diffuse (Lambertian) reflection d, perfect specular
// reflection s, and smooth dielectric transmission t with index of refraction `ior`.
// The photon tracer and the camera pass both ask this one type, so they cannot disagree.
#pragma once

#include <string>

#include "core/rgb.h"
#include "core/vec3.h"

namespace pm {

/// Fresnel reflectance of a smooth dielectric for unpolarised light.
/// cosI > 0: cosine of the incident angle on the side the light comes from;
/// eta = n_transmitted / n_incident. Returns 1 under total internal reflection.
float fresnelDielectric(float cosI, float eta);

/// Refracts unit direction wi (pointing away from the surface, on the side of n) through the
/// surface with relative index eta = n_t / n_i. Returns false under total internal reflection.
bool refract(Vec3 wi, Vec3 n, float eta, Vec3& wt);

/// The event Russian roulette chose at a hit.
enum class Scatter { Diffuse, Specular, Transmission, Absorbed };

/// The coefficients in force at one hit, after Fresnel moved F·t into specular reflection.
struct LocalCoefficients {
    RGB d, s, t;
};

/// Russian-roulette probabilities (seed: P_r, P_d, P_s, extended by P_t).
struct RouletteProbabilities {
    float pd = 0, ps = 0, pt = 0;
    float survival() const { return pd + ps + pt; }
};

struct Material {
    std::string name;
    RGB diffuse;       ///< d: Lambertian albedo per channel
    RGB specular;      ///< s: mirror reflectance per channel
    RGB transmission;  ///< t: transmittance of the smooth dielectric per channel
    float ior = 1.0f;  ///< index of refraction inside the surface (for t)

    bool hasDiffuse() const { return !diffuse.isBlack(); }
    /// True if the surface has a delta component (mirror or dielectric).
    bool hasSpecular() const { return !specular.isBlack() || !transmission.isBlack(); }

    /// The coefficients at a hit where the ray arrives at cosine `cosI` (> 0) and passes from
    /// outside to inside if `entering`: Fresnel moves F·t into s (issue: smooth dielectric).
    LocalCoefficients local(float cosI, bool entering) const;

    /// Seed's Russian roulette extended by transmission:
    /// P_r = max_c(d_c + s_c + t_c), P_d = Σd / Σ(d+s+t) · P_r, likewise P_s and P_t.
    static RouletteProbabilities roulette(const LocalCoefficients& c);
    /// ξ ∈ [0, P_d) diffuse, [P_d, P_d+P_s) specular, [.., +P_t) transmission, else absorbed.
    static Scatter choose(const RouletteProbabilities& p, float xi);
    /// Per-channel factor on the survivor's power, e.g. s_c / P_s for specular (seed); zero for
    /// absorption.
    static RGB survivorScale(const LocalCoefficients& c, const RouletteProbabilities& p,
                             Scatter event);

    /// Lambertian BRDF value d / π.
    RGB diffuseBrdf() const;
};

}  // namespace pm
