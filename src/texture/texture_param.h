// Material parameters that vary over a surface: a constant or one of the scene's textures,
// and where a texture is looked up (pbrt-v4's FloatTexture / SpectrumTexture and
// TextureEvalContext).
#pragma once

#include "core/rgb.h"
#include "core/vec2.h"
#include "core/vec3.h"

namespace pm {

/// Where a texture is looked up: the hit and the footprint of a pixel on the surface.
struct TextureContext {
    Vec3 p;   ///< world-space hit point
    Vec3 n;   ///< unit geometric normal (either side): directionmix's
    Vec3 wo;  ///< unit direction toward the viewer
    Vec2 uv;  ///< the surface's texture coordinates
    /// The footprint of a pixel: ∂p/∂x, ∂p/∂y on the surface along the image's x and y, and
    /// the same in (u, v), for MIP-map filtering; 0 for a point lookup.
    Vec3 dpdx, dpdy;
    float dudx = 0, dudy = 0, dvdx = 0, dvdy = 0;

    /// Sets the footprint ∂p/∂x = px, ∂p/∂y = py and from it, through the surface's ∂p/∂u,
    /// ∂p/∂v, the changes of u and v along x and y: the least-squares solution of
    /// ∂p/∂x = ∂p/∂u ∂u/∂x + ∂p/∂v ∂v/∂x (pbrt-v4's ComputeDifferentials), clamped to ±1e8.
    void setFootprint(Vec3 px, Vec3 py, Vec3 dpdu, Vec3 dpdv);
};

/// A parameter of type T (float or RGB): `value`, or texture `texture` of the scene's
/// TextureSet (of T's kind) when >= 0.
template <class T>
struct TextureParam {
    T value{};
    int texture = -1;

    constexpr TextureParam() = default;
    constexpr TextureParam(T v) : value(v) {}  // NOLINT: a constant is a parameter
    constexpr TextureParam(T v, int t) : value(v), texture(t) {}
    constexpr bool isConstant() const { return texture < 0; }
    bool operator==(const TextureParam&) const = default;
};

using FloatParam = TextureParam<float>;
using RGBParam = TextureParam<RGB>;

}  // namespace pm
