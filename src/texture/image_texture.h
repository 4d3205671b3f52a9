// pbrt-v4's "imagemap" texture: a MIP-mapped image looked up at (s, 1 − t) (images start at
// the top, t at the bottom), filtered over the pixel footprint, times `scale`, optionally
// inverted (1 − v). The MipMap is shared by every texture reading the same file and encoding.
#pragma once

#include <algorithm>
#include <memory>
#include <type_traits>

#include "texture/mapping.h"
#include "texture/mipmap.h"

namespace pm {

template <class T>
struct ImageTexture {
    Mapping2D mapping;
    std::shared_ptr<const MipMap> image;
    MipFilterOptions filter;
    WrapMode wrap = WrapMode::Repeat;
    float scale = 1;
    bool invert = false;

    template <class Set>
    T evaluate(const TextureContext& ctx, const Set&) const {
        const TexCoord2D c = mapTexture(mapping, ctx);
        // t flipped with its derivatives, so that an EWA footprint keeps its orientation.
        const T v = image->filter<T>(Vec2(c.st.x, 1 - c.st.y), Vec2(c.dsdx, -c.dtdx),
                                     Vec2(c.dsdy, -c.dtdy), filter, wrap) *
                    scale;
        if constexpr (std::is_same_v<T, float>) {
            return invert ? std::max(0.0f, 1 - v) : v;
        } else {
            const RGB w = invert ? RGB(1) - v : v;
            return RGB(std::max(0.0f, w.r), std::max(0.0f, w.g), std::max(0.0f, w.b));
        }
    }
};

}  // namespace pm
