// pbrt-v4's "mix" texture: (1 − amount) · tex1 + amount · tex2, amount a float texture.
#pragma once

#include "texture/texture_param.h"

namespace pm {

template <class T>
struct MixTexture {
    TextureParam<T> tex1{T(0)}, tex2{T(1)};
    FloatParam amount{0.5f};

    template <class Set>
    T evaluate(const TextureContext& ctx, const Set& set) const {
        const float a = set.evaluate(amount, ctx);
        const T t1 = a != 1 ? set.evaluate(tex1, ctx) : T(0);
        const T t2 = a != 0 ? set.evaluate(tex2, ctx) : T(0);
        return t1 * (1 - a) + t2 * a;
    }
};

}  // namespace pm
