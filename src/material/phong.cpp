#include "material/phong.h"

#include <cmath>

#include "core/frame.h"
#include "core/sampling.h"
#include "material/specular.h"

namespace pm {

float PhongLobe::lobe(Vec3 wo, Vec3 wi) const {
    if (!sameHemisphere(wo, wi)) return 0.0f;
    float cosAlpha = dot(wi, mirrorLocal(wo));
    if (cosAlpha <= 0) return 0.0f;
    return (exponent + 2.0f) * (0.5f * kInvPi) * std::pow(cosAlpha, exponent);
}

float PhongLobe::pdf(Vec3 wo, Vec3 wi, TransportMode) const {
    float cosAlpha = dot(wi, mirrorLocal(wo));
    if (cosAlpha <= 0) return 0.0f;
    return (exponent + 1.0f) * (0.5f * kInvPi) * std::pow(cosAlpha, exponent);
}

std::optional<LobeSample> PhongLobe::sample(Vec3 wo, float, Vec2 u, TransportMode mode) const {
    // Inverting the cdf of (n + 1) cos^n α sin α: cos α = u1^(1 / (n + 1)).
    float cosAlpha = std::pow(u.x, 1.0f / (exponent + 1.0f));
    float sinAlpha = std::sqrt(std::max(0.0f, 1.0f - cosAlpha * cosAlpha));
    float phi = 2.0f * kPi * u.y;
    Vec3 local{sinAlpha * std::cos(phi), sinAlpha * std::sin(phi), cosAlpha};
    Vec3 wi = normalize(Frame(mirrorLocal(wo)).toWorld(local));
    if (!sameHemisphere(wo, wi)) return std::nullopt;
    // (n + 2)/(2π) cos^n α · cos θ / ((n + 1)/(2π) cos^n α): cos^n α cancels.
    RGB weight = g * ((exponent + 2.0f) / (exponent + 1.0f) * absCosTheta(wi));
    return LobeSample{wi, weight, f(wo, wi, mode), pdf(wo, wi, mode), flags()};
}

}  // namespace pm
