#include "material/material.h"

namespace pm {

void Material::addLobes(Bsdf& bsdf, bool front, const TextureContext&, const TextureSet&) const {
    // Only the lobes it has: a black one would cost its albedo for nothing (Fresnel's, say).
    if (!diffuse.isBlack()) bsdf.add(LambertianLobe{diffuse});
    if (!specular.isBlack()) bsdf.add(MirrorLobe{specular});
    if (!transmission.isBlack())
        bsdf.add(SmoothDielectricLobe{transmission, front ? ior : 1.0f / ior});
    if (!glossy.isBlack()) bsdf.add(PhongLobe{glossy, exponent});
}

}  // namespace pm
