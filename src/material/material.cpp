#include "material/material.h"

#include <algorithm>

namespace pm {
namespace {

RGB clamp01(RGB c) {
    return RGB(std::clamp(c.r, 0.0f, 1.0f), std::clamp(c.g, 0.0f, 1.0f),
               std::clamp(c.b, 0.0f, 1.0f));
}

}  // namespace

void Material::addLobes(Bsdf& bsdf, bool front, const TextureContext& ctx,
                        const TextureSet& textures) const {
    RGB d = diffuse.value, s = specular.value, t = transmission.value, g = glossy.value;
    float n = exponent.value;
    if (!textures.empty()) {
        // Textured coefficients are reflectances (clamped to [0, 1], as pbrt-v4's albedo
        // spectra), and together they must not reflect more than arrives: where a texel
        // makes d + s + t + g exceed 1 in a channel, all four are scaled down there.
        d = clamp01(textures.evaluate(diffuse, ctx));
        s = clamp01(textures.evaluate(specular, ctx));
        t = clamp01(textures.evaluate(transmission, ctx));
        g = clamp01(textures.evaluate(glossy, ctx));
        n = std::max(textures.evaluate(exponent, ctx), 1e-3f);
        const float most = (d + s + t + g).maxComponent();
        if (most > 1) {
            const float k = 1 / most;
            d *= k;
            s *= k;
            t *= k;
            g *= k;
        }
    }
    // Only the lobes it has: a black one would cost its albedo for nothing (Fresnel's, say).
    if (!d.isBlack()) bsdf.add(LambertianLobe{d});
    if (!s.isBlack()) bsdf.add(MirrorLobe{s});
    if (!t.isBlack()) bsdf.add(SmoothDielectricLobe{t, front ? ior : 1.0f / ior});
    if (!g.isBlack()) bsdf.add(PhongLobe{g, n});
}

}  // namespace pm
