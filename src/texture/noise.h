// Perlin's improved gradient noise (Perlin 2002, "Improving Noise") as pbrt-v4 evaluates it,
// and the sums of its octaves that pbrt's procedural textures use: fractional Brownian
// motion and turbulence, with as many octaves as the pixel footprint resolves.
#pragma once

#include "core/vec3.h"

namespace pm {

/// Noise in about [−1, 1]; 0 at integer lattice points.
float perlinNoise(float x, float y = 0.5f, float z = 0.5f);
inline float perlinNoise(Vec3 p) { return perlinNoise(p.x, p.y, p.z); }

/// Σ_i ω^i N(1.99^i p) over the octaves finer than the footprint (dpdx, dpdy), at most
/// maxOctaves, the last one faded in (pbrt-v4's FBm).
float fbm(Vec3 p, Vec3 dpdx, Vec3 dpdy, float omega, int maxOctaves);
/// The same sum of |N|, the octaves below the footprint counted at their mean 0.2 (pbrt-v4's
/// Turbulence).
float turbulence(Vec3 p, Vec3 dpdx, Vec3 dpdy, float omega, int maxOctaves);

}  // namespace pm
