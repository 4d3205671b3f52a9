// pbrt-v4's texture mappings: where on a texture a surface point falls, with the derivatives
// of those coordinates along the image's x and y for filtering. 2-D: (u, v) scaled and
// shifted, spherical, cylindrical and planar projections of the point in the texture's own
// space; 3-D: the point in that space.
#pragma once

#include <variant>

#include "core/affine.h"
#include "texture/texture_param.h"

namespace pm {

struct TexCoord2D {
    Vec2 st;
    float dsdx = 0, dsdy = 0, dtdx = 0, dtdy = 0;
};

struct TexCoord3D {
    Vec3 p, dpdx, dpdy;
};

/// s = su·u + du, t = sv·v + dv.
struct UVMapping {
    float su = 1, sv = 1, du = 0, dv = 0;
    TexCoord2D map(const TextureContext& ctx) const;
};

/// s = θ / π, t = φ / 2π of the point's direction from the texture space's origin.
struct SphericalMapping {
    Affine3 textureFromWorld;
    TexCoord2D map(const TextureContext& ctx) const;
};

/// s = (π + atan2(y, x)) / 2π, t = z in texture space.
struct CylindricalMapping {
    Affine3 textureFromWorld;
    TexCoord2D map(const TextureContext& ctx) const;
};

/// s = ds + p·vs, t = dt + p·vt in texture space.
struct PlanarMapping {
    Affine3 textureFromWorld;
    Vec3 vs{1, 0, 0}, vt{0, 1, 0};
    float ds = 0, dt = 0;
    TexCoord2D map(const TextureContext& ctx) const;
};

using Mapping2D = std::variant<UVMapping, SphericalMapping, CylindricalMapping, PlanarMapping>;

inline TexCoord2D mapTexture(const Mapping2D& m, const TextureContext& ctx) {
    return std::visit([&](const auto& mapping) { return mapping.map(ctx); }, m);
}

/// The point, ∂p/∂x and ∂p/∂y in the texture's space (pbrt's PointTransformMapping).
struct Mapping3D {
    Affine3 textureFromWorld;
    TexCoord3D map(const TextureContext& ctx) const {
        return {textureFromWorld.point(ctx.p), textureFromWorld.vector(ctx.dpdx),
                textureFromWorld.vector(ctx.dpdy)};
    }
};

}  // namespace pm
