#include "material/material.h"

namespace pm {

void Material::addLobes(Bsdf& bsdf, bool front, const TextureContext&, const TextureSet&) const {
    bsdf.add(LambertianLobe{diffuse});
    bsdf.add(MirrorLobe{specular});
    bsdf.add(SmoothDielectricLobe{transmission, front ? ior : 1.0f / ior});
    bsdf.add(PhongLobe{glossy, exponent});
}

}  // namespace pm
