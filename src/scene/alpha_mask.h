// Alpha cut-outs (pbrt-v4's `alpha` on a shape): where a shape's alpha texture is below 1, a
// hit on it counts with probability alpha, decided by a hash of the ray and the primitive so
// that it is deterministic; camera rays, shadow rays and photons all see the same holes, and
// a ray and its shadow-ray twin agree. Triangle meshes apply it through Embree's
// intersection and occlusion filter functions, spheres in their own intersector.
#pragma once

#include <embree3/rtcore.h>

#include <cstdint>

#include "scene/shape.h"
#include "texture/texture.h"

namespace pm {

/// What an alpha-tested mesh's filter function reads (its Embree user data).
struct AlphaMesh {
    const TriangleMesh* mesh;
    const TextureSet* textures;
};

/// The shape's alpha at a point (a point lookup, as pbrt-v4's, without a footprint).
float alphaAt(const FloatParam& alpha, const TextureSet& textures, Vec3 p, Vec3 n, Vec2 uv);

/// pbrt-v4's stochastic test: true when a ≥ 1, false when a ≤ 0, otherwise when a uniform
/// hash of the ray (origin, direction) and the primitive (geometry, primitive, `part`) is
/// at most a.
bool alphaPasses(float a, Vec3 o, Vec3 d, uint32_t geomID, uint32_t primID, uint32_t part = 0);

/// The intersection and occlusion filter of AlphaMesh geometry: rejects the hits the test
/// fails.
void alphaFilter(const RTCFilterFunctionNArguments* args);

}  // namespace pm
