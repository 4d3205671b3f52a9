// pbrt-v4's "scale" texture: tex · scale, with scale a float texture.
#pragma once

#include "texture/texture_param.h"

namespace pm {

template <class T>
struct ScaleTexture {
    TextureParam<T> tex{T(1)};
    FloatParam scale{1.0f};

    template <class Set>
    T evaluate(const TextureContext& ctx, const Set& set) const {
        const float s = set.evaluate(scale, ctx);
        if (s == 0) return T(0);  // tex need not be looked up
        return set.evaluate(tex, ctx) * s;
    }
};

}  // namespace pm
