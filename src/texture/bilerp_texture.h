// pbrt-v4's "bilerp" texture: the bilinear blend of four values at the corners of (s, t).
#pragma once

#include "texture/mapping.h"

namespace pm {

template <class T>
struct BilerpTexture {
    Mapping2D mapping;
    T v00{0}, v01{1}, v10{0}, v11{1};  ///< at (s, t) = (0, 0), (0, 1), (1, 0), (1, 1)

    template <class Set>
    T evaluate(const TextureContext& ctx, const Set&) const {
        const Vec2 st = mapTexture(mapping, ctx).st;
        return v00 * ((1 - st.x) * (1 - st.y)) + v10 * (st.x * (1 - st.y)) +
               v01 * ((1 - st.x) * st.y) + v11 * (st.x * st.y);
    }
};

}  // namespace pm
