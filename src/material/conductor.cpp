#include "material/conductor.h"

#include "material/fresnel.h"

namespace pm {

RGB ConductorLobe::f(Vec3 wo, Vec3 wi, TransportMode) const {
    if (distribution.effectivelySmooth() || wo.z <= 0 || wi.z <= 0) return RGB(0.0f);
    Vec3 wm = wo + wi;
    if (lengthSquared(wm) == 0) return RGB(0.0f);
    wm = normalize(wm);
    const RGB fr = fresnelConductor(dot(wo, wm), eta, k);
    return fr * (distribution.D(wm) * distribution.G(wo, wi) / (4 * wo.z * wi.z));
}

float ConductorLobe::pdf(Vec3 wo, Vec3 wi, TransportMode) const {
    if (distribution.effectivelySmooth() || wo.z <= 0 || wi.z <= 0) return 0.0f;
    Vec3 wm = wo + wi;
    if (lengthSquared(wm) == 0) return 0.0f;
    wm = normalize(wm);
    return distribution.visibleD(wo, wm) / (4 * dot(wo, wm));
}

std::optional<LobeSample> ConductorLobe::sample(Vec3 wo, float, Vec2 u, TransportMode mode) const {
    if (wo.z <= 0) return std::nullopt;
    if (distribution.effectivelySmooth()) {
        return LobeSample{mirrorLocal(wo), fresnelConductor(wo.z, eta, k), RGB(0.0f), 1.0f,
                          flags()};
    }
    const Vec3 wm = distribution.sampleVisibleNormal(wo, u);
    const Vec3 wi = normalize(reflect(wo, wm));
    if (wi.z <= 0) return std::nullopt;
    const float p = distribution.visibleD(wo, wm) / (4 * dot(wo, wm));
    if (!(p > 0)) return std::nullopt;
    const RGB value = f(wo, wi, mode);
    return LobeSample{wi, value * (wi.z / p), value, p, flags()};
}

RGB ConductorLobe::albedo(Vec3 wo, TransportMode) const {
    if (wo.z <= 0) return RGB(0.0f);
    if (distribution.effectivelySmooth()) return fresnelConductor(wo.z, eta, k);
    const MirrorAlbedo e = distribution.mirrorAlbedo(wo);
    return fresnelConductor(e.facetCosine, eta, k) * e.albedo;
}

SpecularBranches ConductorLobe::branches(Vec3 wo, TransportMode) const {
    if (!distribution.effectivelySmooth() || wo.z <= 0) return {};
    return {{{mirrorLocal(wo), fresnelConductor(wo.z, eta, k), flags()}}, 1};
}

}  // namespace pm
