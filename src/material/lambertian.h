// Lambertian reflection and transmission: f = R / π on wo's side (or T / π on the other).
#pragma once

#include <optional>

#include "core/sampling.h"
#include "core/vec2.h"
#include "material/lobe.h"

namespace pm {

struct LambertianLobe {
    RGB albedoValue;            ///< R (or T): the lobe's albedo at every angle
    bool transmission = false;  ///< scatters to the side opposite wo

    LobeFlags flags() const {
        return LobeFlags::Diffuse |
               (transmission ? LobeFlags::Transmission : LobeFlags::Reflection);
    }
    RGB f(Vec3 wo, Vec3 wi, TransportMode) const {
        return sameHemisphere(wo, wi) != transmission ? albedoValue * kInvPi : RGB(0.0f);
    }
    float pdf(Vec3 wo, Vec3 wi, TransportMode) const {
        return sameHemisphere(wo, wi) != transmission ? absCosTheta(wi) * kInvPi : 0.0f;
    }
    /// Cosine-distributed; the weight f cos θ / pdf is R exactly.
    std::optional<LobeSample> sample(Vec3 wo, float, Vec2 u, TransportMode) const {
        Vec3 wi = sampleCosineHemisphere(u.x, u.y);
        if ((wo.z < 0) != transmission) wi.z = -wi.z;
        if (wi.z == 0) return std::nullopt;
        return LobeSample{wi, albedoValue, albedoValue * kInvPi, absCosTheta(wi) * kInvPi, flags()};
    }
    RGB albedo(Vec3, TransportMode) const { return albedoValue; }
};

}  // namespace pm
