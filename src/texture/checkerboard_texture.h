// pbrt-v4's "checkerboard" texture: tex1 on the squares where ⌊s⌋ + ⌊t⌋ is even, tex2 on the
// others, box-filtered over the pixel footprint in closed form (2-D); or by ⌊x⌋ + ⌊y⌋ + ⌊z⌋ of
// the point in texture space (3-D).
#pragma once

#include <optional>

#include "texture/mapping.h"

namespace pm {

/// The weight of tex2 at the filtered 2-D lookup c: 0 or 1 away from the squares' edges, in
/// between within a filter width of them.
float checkerboardWeight(const TexCoord2D& c);
/// The weight of tex2 at the 3-D point c (pbrt-v4 filters it like the 2-D case, per axis).
float checkerboardWeight(const TexCoord3D& c);

template <class T>
struct CheckerboardTexture {
    Mapping2D mapping;
    std::optional<Mapping3D> mapping3D;  ///< set: the 3-D checkerboard ("dimension" 3)
    TextureParam<T> tex1{T(1)}, tex2{T(0)};

    template <class Set>
    T evaluate(const TextureContext& ctx, const Set& set) const {
        const float w = mapping3D ? checkerboardWeight(mapping3D->map(ctx))
                                  : checkerboardWeight(mapTexture(mapping, ctx));
        const T t1 = w != 1 ? set.evaluate(tex1, ctx) : T(0);
        const T t2 = w != 0 ? set.evaluate(tex2, ctx) : T(0);
        return t1 * (1 - w) + t2 * w;
    }
};

}  // namespace pm
