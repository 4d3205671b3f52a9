// pbrt-v4's noise textures of a point in texture space (float textures): "fbm" (fractional
// Brownian motion), "wrinkled" (turbulence) and "windy" (waves whose height the wind's
// strength scales).
#pragma once

#include <cmath>

#include "texture/mapping.h"
#include "texture/noise.h"

namespace pm {

struct FbmTexture {
    Mapping3D mapping;
    int octaves = 8;
    float roughness = 0.5f;  ///< ω: each octave's weight over the one before

    template <class Set>
    float evaluate(const TextureContext& ctx, const Set&) const {
        const TexCoord3D c = mapping.map(ctx);
        return fbm(c.p, c.dpdx, c.dpdy, roughness, octaves);
    }
};

struct WrinkledTexture {
    Mapping3D mapping;
    int octaves = 8;
    float roughness = 0.5f;

    template <class Set>
    float evaluate(const TextureContext& ctx, const Set&) const {
        const TexCoord3D c = mapping.map(ctx);
        return turbulence(c.p, c.dpdx, c.dpdy, roughness, octaves);
    }
};

struct WindyTexture {
    Mapping3D mapping;

    template <class Set>
    float evaluate(const TextureContext& ctx, const Set&) const {
        const TexCoord3D c = mapping.map(ctx);
        const float wind = fbm(c.p * 0.1f, c.dpdx * 0.1f, c.dpdy * 0.1f, 0.5f, 3);
        const float wave = fbm(c.p, c.dpdx, c.dpdy, 0.5f, 6);
        return std::abs(wind) * wave;
    }
};

}  // namespace pm
