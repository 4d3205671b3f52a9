// Jensen's material: RGB coefficients for diffuse (Lambertian) reflection d, perfect specular
// reflection s, smooth dielectric transmission t with index of refraction `ior`, and glossy
// reflection g (normalised modified Phong with an exponent).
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
enum class Scatter { Diffuse, Specular, Transmission, Glossy, Absorbed };

/// The coefficients in force at one hit, after Fresnel moved F·t into specular reflection.
struct LocalCoefficients {
    RGB d, s, t, g;
};

/// Russian-roulette probabilities (seed: P_r, P_d, P_s, extended by P_t).
struct RouletteProbabilities {
    float pd = 0, ps = 0, pt = 0, pg = 0;
    float survival() const { return pd + ps + pt + pg; }
};

struct Material {
    std::string name;
    RGB diffuse;            ///< d: Lambertian albedo per channel
    RGB specular;           ///< s: mirror reflectance per channel
    RGB transmission;       ///< t: transmittance of the smooth dielectric per channel
    float ior = 1.0f;       ///< index of refraction inside the surface (for t)
    RGB glossy;             ///< g: glossy reflectance scale per channel
    float exponent = 1.0f;  ///< n: the Phong exponent of the glossy lobe (> 0)

    bool hasDiffuse() const { return !diffuse.isBlack(); }
    bool hasGlossy() const { return !glossy.isBlack(); }
    /// Diffuse or glossy: the surface stores photons and reflects them by a non-delta BRDF.
    bool hasDiffuseOrGlossy() const { return hasDiffuse() || hasGlossy(); }
    /// True if the surface has a delta component (mirror or dielectric).
    bool hasSpecular() const { return !specular.isBlack() || !transmission.isBlack(); }

    /// The coefficients at a hit where the ray arrives at cosine `cosI` (> 0) and passes from
    /// outside to inside if `entering`: Fresnel moves F·t into s (issue: smooth dielectric).
    LocalCoefficients local(float cosI, bool entering) const;

    /// Seed's Russian roulette extended by transmission and glossy reflection:
    /// P_r = max_c(d_c + s_c + t_c + g_c), P_d = Σd / Σ(d+s+t+g) · P_r, likewise P_s, P_t, P_g.
    static RouletteProbabilities roulette(const LocalCoefficients& c);
    /// ξ ∈ [0, P_d) diffuse, [P_d, P_d+P_s) specular, [.., +P_t) transmission, [.., +P_g)
    /// glossy, else absorbed.
    static Scatter choose(const RouletteProbabilities& p, float xi);
    /// Per-channel factor on the survivor's power, e.g. s_c / P_s for specular (seed); zero for
    /// absorption. For glossy it is g_c / P_g: the tracer also multiplies by the sampled lobe's
    /// f cos θ / pdf per unit g (phongWeight).
    static RGB survivorScale(const LocalCoefficients& c, const RouletteProbabilities& p,
                             Scatter event);

    /// Lambertian BRDF value d / π.
    RGB diffuseBrdf() const;

    /// The normalised modified Phong lobe per unit g: (n + 2) / (2π) · cos^n α, α the angle
    /// between wi and the mirror direction of wo about `normal` (0 beyond 90°).
    float phongLobe(Vec3 wi, Vec3 wo, Vec3 normal) const;
    /// The glossy BRDF g · phongLobe.
    RGB glossyBrdf(Vec3 wi, Vec3 wo, Vec3 normal) const {
        return glossy * phongLobe(wi, wo, normal);
    }
    /// The pdf of samplePhong: (n + 1) / (2π) · cos^n α over the whole sphere of directions.
    float phongPdf(Vec3 wi, Vec3 wo, Vec3 normal) const;
    /// A direction about the mirror direction of wo with pdf phongPdf. It may point below the
    /// surface: such samples get weight 0 (phongWeight), so the normalised Phong lobe loses
    /// energy at grazing angles. That is the model, not a sampling error.
    Vec3 samplePhong(Vec3 wo, Vec3 normal, float u1, float u2) const;
    /// phongLobe · cos θ / phongPdf for a sampled wi = (n + 2) / (n + 1) · cos θ; 0 below the
    /// surface (cos θ = dot(wi, normal) <= 0).
    float phongWeight(Vec3 wi, Vec3 normal) const;
};

}  // namespace pm
