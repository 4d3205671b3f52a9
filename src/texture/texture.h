// Material parameters that vary over a surface: a constant or one of the scene's textures,
// evaluated at a hit (pbrt-v4's FloatTexture / SpectrumTexture and TextureEvalContext).
#pragma once

#include <vector>

#include "core/rgb.h"
#include "core/vec2.h"
#include "core/vec3.h"

namespace pm {

/// Where a texture is looked up.
struct TextureContext {
    Vec3 p;   ///< world-space hit point
    Vec3 n;   ///< shading normal (on the side of the viewer)
    Vec3 wo;  ///< unit direction toward the viewer
    Vec2 uv;  ///< the surface's texture coordinates
    /// The footprint of a pixel in (u, v): derivatives along the image's x and y, for MIP-map
    /// filtering; 0 for a point lookup.
    float dudx = 0, dudy = 0, dvdx = 0, dvdy = 0;
};

/// A float parameter: `value`, or texture `texture` of the scene's TextureSet when >= 0.
struct FloatParam {
    float value = 0;
    int texture = -1;
};

/// An RGB parameter: `value`, or texture `texture` of the scene's TextureSet when >= 0.
struct RGBParam {
    RGB value;
    int texture = -1;
};

/// The scene's textures, shared by its materials (read-only once the scene is built).
class TextureSet {
  public:
    float evaluate(const FloatParam& p, const TextureContext&) const { return p.value; }
    RGB evaluate(const RGBParam& p, const TextureContext&) const { return p.value; }
};

}  // namespace pm
