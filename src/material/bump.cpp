#include "material/bump.h"

#include <cmath>

#include "core/frame.h"

namespace pm {
namespace {

/// n' = ∂p/∂u × ∂p/∂v on ng's side, or the old normal where the tangents are degenerate.
ShadingGeometry fromTangents(Vec3 dpdu, Vec3 dpdv, const ShadingGeometry& old, Vec3 ng) {
    Vec3 n = cross(dpdu, dpdv);
    const float len = length(n);
    if (!(len > 0) || !std::isfinite(len)) return old;
    n = n / len;
    return {dot(n, ng) < 0 ? -n : n, dpdu, dpdv};
}

}  // namespace

ShadingGeometry bumpMap(const TextureSet& textures, const FloatParam& displacement,
                        const TextureContext& ctx, const ShadingGeometry& s, Vec3 ng) {
    float du = 0.5f * (std::abs(ctx.dudx) + std::abs(ctx.dudy));
    if (du == 0) du = 0.0005f;
    float dv = 0.5f * (std::abs(ctx.dvdx) + std::abs(ctx.dvdy));
    if (dv == 0) dv = 0.0005f;
    TextureContext shifted = ctx;
    shifted.p = ctx.p + s.dpdu * du;
    shifted.uv = ctx.uv + Vec2(du, 0);
    const float uDisplace = textures.evaluate(displacement, shifted);
    shifted.p = ctx.p + s.dpdv * dv;
    shifted.uv = ctx.uv + Vec2(0, dv);
    const float vDisplace = textures.evaluate(displacement, shifted);
    const float d = textures.evaluate(displacement, ctx);
    return fromTangents(s.dpdu + s.n * ((uDisplace - d) / du),
                        s.dpdv + s.n * ((vDisplace - d) / dv), s, ng);
}

ShadingGeometry normalMap(const MipMap& image, Vec2 uv, const ShadingGeometry& s, Vec3 ng) {
    const RGB c = image.bilerp<RGB>(0, Vec2(uv.x, 1 - uv.y), WrapMode::Repeat);
    Vec3 local(2 * c.r - 1, 2 * c.g - 1, 2 * c.b - 1);
    const float len = length(local);
    if (!(len > 0)) return s;
    local = local / len;
    // The tangent frame: x along ∂p/∂u made perpendicular to n, z = n.
    Vec3 x = s.dpdu - s.n * dot(s.dpdu, s.n);
    if (!(lengthSquared(x) > 0)) x = Frame(s.n).s;
    x = normalize(x);
    const Vec3 y = cross(s.n, x);
    const Vec3 n = x * local.x + y * local.y + s.n * local.z;
    // Tangents perpendicular to the new normal, as long as before.
    const float ulen = length(s.dpdu), vlen = length(s.dpdv);
    Vec3 dpdu = s.dpdu - n * dot(s.dpdu, n);
    if (!(lengthSquared(dpdu) > 0)) return s;
    dpdu = normalize(dpdu) * ulen;
    const Vec3 dpdv = normalize(cross(n, dpdu)) * vlen;
    return fromTangents(dpdu, dpdv, s, ng);
}

}  // namespace pm
