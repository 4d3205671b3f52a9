#include "material/thin_dielectric.h"

#include "material/fresnel.h"

namespace pm {

float ThinDielectricLobe::reflectance(float cosTheta) const {
    const float r = fresnelDielectric(cosTheta, eta);
    if (!(r < 1)) return 1.0f;
    const float t = 1 - r;
    return r + t * t * r / (1 - r * r);
}

std::optional<LobeSample> ThinDielectricLobe::sample(Vec3 wo, float uc, Vec2, TransportMode) const {
    if (wo.z <= 0) return std::nullopt;
    const float r = reflectance(wo.z);
    if (uc < r)
        return LobeSample{mirrorLocal(wo), RGB(1.0f), RGB(0.0f), r,
                          LobeFlags::Specular | LobeFlags::Reflection};
    return LobeSample{-wo, RGB(1.0f), RGB(0.0f), 1 - r,
                      LobeFlags::Specular | LobeFlags::Transmission};
}

SpecularBranches ThinDielectricLobe::branches(Vec3 wo, TransportMode) const {
    if (wo.z <= 0) return {};
    const float r = reflectance(wo.z);
    SpecularBranches b;
    b.branch[b.count++] = {mirrorLocal(wo), RGB(r), LobeFlags::Specular | LobeFlags::Reflection};
    if (r < 1)
        b.branch[b.count++] = {-wo, RGB(1 - r), LobeFlags::Specular | LobeFlags::Transmission};
    return b;
}

}  // namespace pm
