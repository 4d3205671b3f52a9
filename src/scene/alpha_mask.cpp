#include "scene/alpha_mask.h"

#include <bit>
#include <cmath>

#include "core/rng.h"

namespace pm {

float alphaAt(const FloatParam& alpha, const TextureSet& textures, Vec3 p, Vec3 n, Vec2 uv) {
    if (alpha.isConstant()) return alpha.value;
    TextureContext ctx;
    ctx.p = p;
    ctx.n = n;
    ctx.uv = uv;
    return textures.evaluate(alpha, ctx);
}

bool alphaPasses(float a, Vec3 o, Vec3 d, uint32_t geomID, uint32_t primID, uint32_t part) {
    if (a >= 1) return true;
    if (!(a > 0)) return false;
    uint64_t h = (uint64_t(geomID) << 32) | primID;
    for (float v : {o.x, o.y, o.z, d.x, d.y, d.z})
        h = mixBits(h * 0x9E3779B97F4A7C15ULL + std::bit_cast<uint32_t>(v));
    h = mixBits(h + part);
    const float u = float(h >> 40) * 0x1p-24f;  // uniform in [0, 1)
    return u <= a;
}

void alphaFilter(const RTCFilterFunctionNArguments* args) {
    const auto* am = static_cast<const AlphaMesh*>(args->geometryUserPtr);
    const TriangleMesh& m = *am->mesh;
    RTCRayN* ray = args->ray;
    RTCHitN* hit = args->hit;
    const unsigned n = args->N;
    for (unsigned i = 0; i < n; ++i) {
        if (args->valid[i] != -1) continue;
        const uint32_t prim = RTCHitN_primID(hit, n, i);
        const float b1 = RTCHitN_u(hit, n, i), b2 = RTCHitN_v(hit, n, i);
        const std::array<Vec2, 3> uv = m.triangleUvs(prim);
        const Vec3 o(RTCRayN_org_x(ray, n, i), RTCRayN_org_y(ray, n, i), RTCRayN_org_z(ray, n, i));
        const Vec3 d(RTCRayN_dir_x(ray, n, i), RTCRayN_dir_y(ray, n, i), RTCRayN_dir_z(ray, n, i));
        const Vec3 ng(RTCHitN_Ng_x(hit, n, i), RTCHitN_Ng_y(hit, n, i), RTCHitN_Ng_z(hit, n, i));
        const Vec3 p = o + d * RTCRayN_tfar(ray, n, i);
        const float a = alphaAt(m.alpha, *am->textures, p, normalize(ng),
                                uv[0] * (1 - b1 - b2) + uv[1] * b1 + uv[2] * b2);
        if (!alphaPasses(a, o, d, RTCHitN_geomID(hit, n, i), prim)) args->valid[i] = 0;
    }
}

}  // namespace pm
