// What a scene file says about a surface, and the BSDF it makes at a hit (src/material/bsdf.h).
// Jensen's material, the JSON default: RGB coefficients for diffuse (Lambertian) reflection d,
// perfect specular reflection s, smooth dielectric transmission t with index of refraction
// `ior`, and glossy reflection g (normalised modified Phong with an exponent). Each
// coefficient and the exponent may be a texture (texture/texture.h).
#pragma once

#include <string>

#include "core/rgb.h"
#include "material/bsdf.h"
#include "texture/texture.h"

namespace pm {

struct Material {
    std::string name;
    RGBParam diffuse;           ///< d: Lambertian albedo per channel
    RGBParam specular;          ///< s: mirror reflectance per channel
    RGBParam transmission;      ///< t: transmittance of the smooth dielectric per channel
    float ior = 1.0f;           ///< index of refraction inside the surface (for t)
    RGBParam glossy;            ///< g: glossy reflectance scale per channel
    FloatParam exponent{1.0f};  ///< n: the Phong exponent of the glossy lobe (> 0)

    /// Bump mapping: a float texture of the displacement along the normal, in scene units
    /// (pbrt-v4's `displacement`); a constant displaces nothing.
    FloatParam displacement;
    /// A tangent-space normal map: TextureSet::image index, or -1 (pbrt-v4's `normalmap`).
    int normalMap = -1;

    /// A delta lobe may appear at some hit: the surface can make caustics (the caustic pass's
    /// projection maps aim at it).
    bool mayBeSpecular() const {
        return !specular.isConstant() || !specular.value.isBlack() || !transmission.isConstant() ||
               !transmission.value.isBlack();
    }
    /// The shading normal is perturbed at each hit (bump or normal map).
    bool bumped() const { return !displacement.isConstant() || normalMap >= 0; }

    /// Adds the lobes this material has at a hit to `bsdf`, its parameters looked up in
    /// `textures` at `ctx`. `front`: wo is on the side the geometric normal points to, outside
    /// the dielectric.
    void addLobes(Bsdf& bsdf, bool front, const TextureContext& ctx,
                  const TextureSet& textures) const;
};

}  // namespace pm
