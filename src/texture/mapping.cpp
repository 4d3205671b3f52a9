#include "texture/mapping.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pm {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

}  // namespace

TexCoord2D UVMapping::map(const TextureContext& ctx) const {
    return {Vec2(su * ctx.uv.x + du, sv * ctx.uv.y + dv), su * ctx.dudx, su * ctx.dudy,
            sv * ctx.dvdx, sv * ctx.dvdy};
}

TexCoord2D SphericalMapping::map(const TextureContext& ctx) const {
    const Vec3 p = textureFromWorld.point(ctx.p);
    const float x2y2 = p.x * p.x + p.y * p.y, r2 = x2y2 + p.z * p.z;
    const float rxy = std::sqrt(x2y2), r = std::sqrt(r2);
    TexCoord2D c;
    if (!(r > 0)) return c;
    float phi = std::atan2(p.y, p.x);
    if (phi < 0) phi += 2 * kPi;
    c.st = Vec2(std::acos(std::clamp(p.z / r, -1.0f, 1.0f)) / kPi, phi / (2 * kPi));
    if (!(rxy > 0)) return c;
    // ∂θ/∂p / π and ∂φ/∂p / 2π: each with its own coordinate (pbrt-v4 pairs s = θ/π with
    // the derivative of φ/2π; only the filter width differs).
    const Vec3 dsdp = Vec3(p.x * p.z / rxy, p.y * p.z / rxy, -rxy) / (kPi * r2);
    const Vec3 dtdp = Vec3(-p.y, p.x, 0) / (2 * kPi * x2y2);
    const Vec3 dpdx = textureFromWorld.vector(ctx.dpdx), dpdy = textureFromWorld.vector(ctx.dpdy);
    c.dsdx = dot(dsdp, dpdx);
    c.dsdy = dot(dsdp, dpdy);
    c.dtdx = dot(dtdp, dpdx);
    c.dtdy = dot(dtdp, dpdy);
    return c;
}

TexCoord2D CylindricalMapping::map(const TextureContext& ctx) const {
    const Vec3 p = textureFromWorld.point(ctx.p);
    const float x2y2 = p.x * p.x + p.y * p.y;
    TexCoord2D c;
    c.st = Vec2((kPi + std::atan2(p.y, p.x)) / (2 * kPi), p.z);
    const Vec3 dpdx = textureFromWorld.vector(ctx.dpdx), dpdy = textureFromWorld.vector(ctx.dpdy);
    if (x2y2 > 0) {
        const Vec3 dsdp = Vec3(-p.y, p.x, 0) / (2 * kPi * x2y2);
        c.dsdx = dot(dsdp, dpdx);
        c.dsdy = dot(dsdp, dpdy);
    }
    c.dtdx = dpdx.z;
    c.dtdy = dpdy.z;
    return c;
}

TexCoord2D PlanarMapping::map(const TextureContext& ctx) const {
    const Vec3 p = textureFromWorld.point(ctx.p);
    const Vec3 dpdx = textureFromWorld.vector(ctx.dpdx), dpdy = textureFromWorld.vector(ctx.dpdy);
    return {Vec2(ds + dot(p, vs), dt + dot(p, vt)), dot(vs, dpdx), dot(vs, dpdy), dot(vt, dpdx),
            dot(vt, dpdy)};
}

}  // namespace pm
