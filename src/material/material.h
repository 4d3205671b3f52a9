// What a scene file says about a surface, and the BSDF it makes at a hit (src/material/bsdf.h).
// Jensen's material, the JSON default: RGB coefficients for diffuse (Lambertian) reflection d,
// perfect specular reflection s, smooth dielectric transmission t with index of refraction
// `ior`, and glossy reflection g (normalised modified Phong with an exponent).
#pragma once

#include <string>

#include "core/rgb.h"
#include "material/bsdf.h"
#include "texture/texture.h"

namespace pm {

struct Material {
    std::string name;
    RGB diffuse;            ///< d: Lambertian albedo per channel
    RGB specular;           ///< s: mirror reflectance per channel
    RGB transmission;       ///< t: transmittance of the smooth dielectric per channel
    float ior = 1.0f;       ///< index of refraction inside the surface (for t)
    RGB glossy;             ///< g: glossy reflectance scale per channel
    float exponent = 1.0f;  ///< n: the Phong exponent of the glossy lobe (> 0)

    /// A delta lobe may appear at some hit: the surface can make caustics (the caustic pass's
    /// projection maps aim at it).
    bool mayBeSpecular() const { return !specular.isBlack() || !transmission.isBlack(); }

    /// Adds the lobes this material has at a hit to `bsdf`, its parameters looked up in
    /// `textures` at `ctx`. `front`: wo is on the side the geometric normal points to, outside
    /// the dielectric.
    void addLobes(Bsdf& bsdf, bool front, const TextureContext& ctx,
                  const TextureSet& textures) const;
};

}  // namespace pm
