// pbrt-v4's ThinDielectricBxDF: a sheet of dielectric so thin that light leaves where it enters.
// Per angle, the single-interface R = F(cos θ_o) and T = 1 − R become, summed over the
// interreflections between the two faces, R' = R + T² R / (1 − R²) and T' = 1 − R' (the same
// angle at both faces); reflection is the mirror direction, transmission passes straight
// through (−ω_o, no refraction and so no η² on radiance).
#pragma once

#include <optional>

#include "core/vec2.h"
#include "material/lobe.h"
#include "material/specular.h"

namespace pm {

struct ThinDielectricLobe {
    float eta = 1.5f;  ///< the sheet's index relative to the outside

    LobeFlags flags() const {
        return LobeFlags::Specular | LobeFlags::Reflection | LobeFlags::Transmission;
    }
    RGB f(Vec3, Vec3, TransportMode) const { return RGB(0.0f); }
    float pdf(Vec3, Vec3, TransportMode) const { return 0.0f; }
    /// Reflection with probability R' (uc < R'), else transmission: weight 1 either way.
    std::optional<LobeSample> sample(Vec3 wo, float uc, Vec2 u, TransportMode mode) const;
    /// R' + T' = 1 at every angle.
    RGB albedo(Vec3 wo, TransportMode) const { return RGB(wo.z > 0 ? 1.0f : 0.0f); }
    SpecularBranches branches(Vec3 wo, TransportMode mode) const;
    /// R' at cos θ_o.
    float reflectance(float cosTheta) const;
};

}  // namespace pm
