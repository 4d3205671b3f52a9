#include "texture/checkerboard_texture.h"

#include <algorithm>
#include <cmath>

namespace pm {
namespace {

/// A function whose second derivative is the 1-D checker c(x) = 1 − 2 (⌊x⌋ mod 2) ∈ {1, −1}:
/// d(x) = x/2 + y (1 − 2|y|) with y = x/2 − ⌊x/2⌋ − ½ (pbrt-v4's Checkerboard), so that the
/// triangle filter of radius r gives c̄(x) = (d(x + r) − 2 d(x) + d(x − r)) / r².
float twiceIntegrated(float x) {
    const float y = x / 2 - std::floor(x / 2) - 0.5f;
    return x / 2 + y * (1 - 2 * std::abs(y));
}

/// The 1-D checker ±1 at x, averaged by a triangle filter of radius r.
float filtered(float x, float r) {
    if (std::floor(x - r) == std::floor(x + r)) return 1 - 2 * (int(std::floor(x)) & 1);
    return (twiceIntegrated(x + r) - 2 * twiceIntegrated(x) + twiceIntegrated(x - r)) / (r * r);
}

}  // namespace

float checkerboardWeight(const TexCoord2D& c) {
    // The filter's radius: 1.5 times the footprint's extent along each axis (pbrt-v4).
    const float ds = 1.5f * std::max(std::abs(c.dsdx), std::abs(c.dsdy));
    const float dt = 1.5f * std::max(std::abs(c.dtdx), std::abs(c.dtdy));
    // The product of the two 1-D checkers is +1 on tex1's squares, −1 on tex2's.
    return 0.5f - filtered(c.st.x, ds) * filtered(c.st.y, dt) / 2;
}

float checkerboardWeight(const TexCoord3D& c) {
    const float dx = 1.5f * std::max(std::abs(c.dpdx.x), std::abs(c.dpdy.x));
    const float dy = 1.5f * std::max(std::abs(c.dpdx.y), std::abs(c.dpdy.y));
    const float dz = 1.5f * std::max(std::abs(c.dpdx.z), std::abs(c.dpdy.z));
    return 0.5f - 0.5f * filtered(c.p.x, dx) * filtered(c.p.y, dy) * filtered(c.p.z, dz);
}

}  // namespace pm
