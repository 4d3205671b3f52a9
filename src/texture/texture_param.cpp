#include "texture/texture_param.h"

#include <algorithm>
#include <cmath>

namespace pm {

void TextureContext::setFootprint(Vec3 px, Vec3 py, Vec3 dpdu, Vec3 dpdv) {
    dpdx = px;
    dpdy = py;
    // The normal equations of [dpdu dpdv] (du, dv)ᵀ = dp.
    const float a00 = dot(dpdu, dpdu), a01 = dot(dpdu, dpdv), a11 = dot(dpdv, dpdv);
    float invDet = 1 / (a00 * a11 - a01 * a01);
    if (!std::isfinite(invDet)) invDet = 0;
    const float b0x = dot(dpdu, px), b1x = dot(dpdv, px);
    const float b0y = dot(dpdu, py), b1y = dot(dpdv, py);
    auto clamp = [](float v) { return std::isfinite(v) ? std::clamp(v, -1e8f, 1e8f) : 0.0f; };
    dudx = clamp((a11 * b0x - a01 * b1x) * invDet);
    dvdx = clamp((a00 * b1x - a01 * b0x) * invDet);
    dudy = clamp((a11 * b0y - a01 * b1y) * invDet);
    dvdy = clamp((a00 * b1y - a01 * b0y) * invDet);
}

}  // namespace pm
