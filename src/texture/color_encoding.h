// How the 8- and 16-bit codes of an image file become linear values (pbrt-v4's
// ColorEncoding): linear, sRGB, or a power law. Float images are linear already.
#pragma once

#include <algorithm>
#include <cmath>

namespace pm {

struct ColorEncoding {
    enum class Kind { Linear, Srgb, Gamma };
    Kind kind = Kind::Srgb;
    float gamma = 1;  ///< for Kind::Gamma: linear = c^gamma

    /// Code c ∈ [0, 1] to its linear value.
    float toLinear(float c) const {
        switch (kind) {
            case Kind::Linear:
                return c;
            case Kind::Srgb:  // IEC 61966-2-1
                return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
            case Kind::Gamma:
                return std::pow(c, gamma);
        }
        return c;
    }
    /// The inverse of toLinear on [0, 1] (values outside are clamped): for storing filtered
    /// texels back as codes.
    float fromLinear(float v) const {
        v = std::clamp(v, 0.0f, 1.0f);
        switch (kind) {
            case Kind::Linear:
                return v;
            case Kind::Srgb:
                return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
            case Kind::Gamma:
                return std::pow(v, 1 / gamma);
        }
        return v;
    }
    bool operator==(const ColorEncoding& o) const {
        return kind == o.kind && (kind != Kind::Gamma || gamma == o.gamma);
    }
};

}  // namespace pm
