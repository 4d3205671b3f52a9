#include "material/specular.h"

#include "material/fresnel.h"

namespace pm {

bool SmoothDielectricLobe::refracted(Vec3 wo, TransportMode mode, Vec3& wt, float& scale) const {
    if (!refract(wo, Vec3(0, 0, 1), eta, wt)) return false;
    wt = normalize(wt);
    // Radiance entering a denser medium is divided by η², leaving it multiplied (Veach 5.2);
    // the power a photon carries is not scaled.
    scale = mode == TransportMode::Radiance ? 1.0f / (eta * eta) : 1.0f;
    return true;
}

std::optional<LobeSample> SmoothDielectricLobe::sample(Vec3 wo, float uc, Vec2,
                                                       TransportMode mode) const {
    const float fr = fresnelDielectric(cosTheta(wo), eta);
    Vec3 wt;
    float scale = 1;
    if (!any(events, LobeFlags::Transmission))
        return LobeSample{mirrorLocal(wo), t * fr, RGB(0.0f), 1.0f,
                          LobeFlags::Specular | LobeFlags::Reflection};
    if (!any(events, LobeFlags::Reflection)) {
        if (fr >= 1 || !refracted(wo, mode, wt, scale)) return std::nullopt;
        return LobeSample{wt, t * ((1 - fr) * scale), RGB(0.0f), 1.0f,
                          LobeFlags::Specular | LobeFlags::Transmission};
    }
    if (uc < fr || !refracted(wo, mode, wt, scale))
        return LobeSample{mirrorLocal(wo), t, RGB(0.0f), fr,
                          LobeFlags::Specular | LobeFlags::Reflection};
    return LobeSample{wt, t * scale, RGB(0.0f), 1 - fr,
                      LobeFlags::Specular | LobeFlags::Transmission};
}

RGB SmoothDielectricLobe::albedo(Vec3 wo, TransportMode mode) const {
    const float fr = fresnelDielectric(cosTheta(wo), eta);
    Vec3 wt;
    float scale = 1;
    const float r = any(events, LobeFlags::Reflection) ? 1.0f : 0.0f;
    if (!refracted(wo, mode, wt, scale)) return t * r;
    const float tr = any(events, LobeFlags::Transmission) ? 1.0f : 0.0f;
    return t * (r * fr + tr * (1 - fr) * scale);
}

SpecularBranches SmoothDielectricLobe::branches(Vec3 wo, TransportMode mode) const {
    const float fr = fresnelDielectric(cosTheta(wo), eta);
    SpecularBranches b;
    if (any(events, LobeFlags::Reflection))
        b.branch[b.count++] = {mirrorLocal(wo), t * fr,
                               LobeFlags::Specular | LobeFlags::Reflection};
    Vec3 wt;
    float scale = 1;
    if (any(events, LobeFlags::Transmission) && fr < 1 && refracted(wo, mode, wt, scale))
        b.branch[b.count++] = {wt, t * ((1 - fr) * scale),
                               LobeFlags::Specular | LobeFlags::Transmission};
    return b;
}

}  // namespace pm
