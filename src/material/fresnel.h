// Fresnel reflectance and Snell's law at a smooth interface.
#pragma once

#include "core/rgb.h"
#include "core/vec3.h"

namespace pm {

/// Fresnel reflectance of a smooth dielectric for unpolarised light.
/// cosI > 0: cosine of the incident angle on the side the light comes from;
/// eta = n_transmitted / n_incident. Returns 1 under total internal reflection.
float fresnelDielectric(float cosI, float eta);

/// Fresnel reflectance for unpolarised light of a conductor of complex index η + i k relative
/// to the outside (pbrt-v4's FrComplex): the mean of |r_∥|² and |r_⊥|² with the complex
/// cos θ_t = √(1 − sin²θ_i / (η + i k)²). cosI in [0, 1].
float fresnelComplex(float cosI, float eta, float k);
/// fresnelComplex per channel.
RGB fresnelConductor(float cosI, RGB eta, RGB k);

/// The k of a conductor of η = 1 whose reflectance at normal incidence is r: r = k² / (4 + k²),
/// so k = 2 √r / √(1 − r) (pbrt-v4's conductor `reflectance`, r clamped to 0.9999 as there).
float conductorKFromReflectance(float r);

/// Refracts unit direction wi (pointing away from the surface, on the side of n) through the
/// surface with relative index eta = n_t / n_i. Returns false under total internal reflection.
bool refract(Vec3 wi, Vec3 n, float eta, Vec3& wt);

}  // namespace pm
