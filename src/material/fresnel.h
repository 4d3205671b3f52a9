// Fresnel reflectance and Snell's law at a smooth interface.
#pragma once

#include "core/vec3.h"

namespace pm {

/// Fresnel reflectance of a smooth dielectric for unpolarised light.
/// cosI > 0: cosine of the incident angle on the side the light comes from;
/// eta = n_transmitted / n_incident. Returns 1 under total internal reflection.
float fresnelDielectric(float cosI, float eta);

/// Refracts unit direction wi (pointing away from the surface, on the side of n) through the
/// surface with relative index eta = n_t / n_i. Returns false under total internal reflection.
bool refract(Vec3 wi, Vec3 n, float eta, Vec3& wt);

}  // namespace pm
