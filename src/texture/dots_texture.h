// pbrt-v4's "dots" texture: polka dots of radius 0.35 placed at random in half of the unit
// cells of (s, t) (by Perlin noise, so pbrt's and ours coincide): `inside` on them, `outside`
// elsewhere.
#pragma once

#include "texture/mapping.h"

namespace pm {

/// Whether st falls on a dot.
bool insidePolkaDot(Vec2 st);

template <class T>
struct DotsTexture {
    Mapping2D mapping;
    TextureParam<T> inside{T(1)}, outside{T(0)};

    template <class Set>
    T evaluate(const TextureContext& ctx, const Set& set) const {
        return set.evaluate(insidePolkaDot(mapTexture(mapping, ctx).st) ? inside : outside, ctx);
    }
};

}  // namespace pm
