// pbrt-v4's "directionmix" texture: a · tex1 + (1 − a) · tex2 with a = |n · dir|, the cosine
// between the surface normal and a fixed direction (tex1 faces dir, tex2 is seen edge-on).
#pragma once

#include <cmath>

#include "texture/texture_param.h"

namespace pm {

template <class T>
struct DirectionMixTexture {
    TextureParam<T> tex1{T(0)}, tex2{T(1)};
    Vec3 dir{0, 1, 0};  ///< unit, world space

    template <class Set>
    T evaluate(const TextureContext& ctx, const Set& set) const {
        const float a = std::abs(dot(ctx.n, dir));
        const T t1 = a != 0 ? set.evaluate(tex1, ctx) : T(0);
        const T t2 = a != 1 ? set.evaluate(tex2, ctx) : T(0);
        return t1 * a + t2 * (1 - a);
    }
};

}  // namespace pm
