// Shading normals from textures: pbrt-v4's bump mapping (a float displacement texture along
// the normal) and normal maps (a tangent-space image). Either gives new shading tangents and
// the normal across them; the BSDF's geometric-normal check keeps them from letting light
// through the surface.
#pragma once

#include "core/vec3.h"
#include "texture/texture.h"

namespace pm {

/// A shading normal (unit) and the tangents it is the cross product of (pbrt's shading.n,
/// shading.dpdu, shading.dpdv).
struct ShadingGeometry {
    Vec3 n, dpdu, dpdv;
};

/// pbrt-v4's BumpMap: the displacement d looked up at the hit and a small step du (dv) along
/// u (v), du = ½ (|∂u/∂x| + |∂u/∂y|) or 0.0005 without a footprint;
/// ∂p'/∂u = ∂p/∂u + (d(u + du) − d(u)) / du · n, likewise for v, n' = ∂p'/∂u × ∂p'/∂v turned to
/// the side of `ng`. (pbrt's further term d · ∂n/∂u, the displacement times the curvature, is
/// left out: zero on flat faces.)
ShadingGeometry bumpMap(const TextureSet& textures, const FloatParam& displacement,
                        const TextureContext& ctx, const ShadingGeometry& s, Vec3 ng);

/// pbrt-v4's NormalMap: the image's (2 rgb − 1), bilinear at (u, 1 − v) with wrap repeat, is
/// the normal in the frame of the shading tangent ∂p/∂u (x) and normal (z); the tangents are
/// turned to be perpendicular to it, keeping their lengths.
ShadingGeometry normalMap(const MipMap& image, Vec2 uv, const ShadingGeometry& s, Vec3 ng);

}  // namespace pm
