// Warps from the unit square to directions and points, with their densities.
#pragma once

#include <cmath>
#include <numbers>

#include "core/vec3.h"

namespace pm {

inline constexpr float kPi = std::numbers::pi_v<float>;
inline constexpr float kInvPi = std::numbers::inv_pi_v<float>;

/// Uniform direction on the unit sphere; pdf 1 / 4π.
inline Vec3 sampleUniformSphere(float u1, float u2) {
    float z = 1.0f - 2.0f * u1;
    float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    float phi = 2.0f * kPi * u2;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

/// Uniform direction in the cone of half-angle acos(cosMax) around +z; pdf 1 / (2π(1 − cosMax)).
inline Vec3 sampleUniformCone(float u1, float u2, float cosMax) {
    float z = 1.0f - u1 * (1.0f - cosMax);
    float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    float phi = 2.0f * kPi * u2;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

/// Uniform point on the unit disk (concentric map, Shirley & Chiu 1997).
inline void sampleConcentricDisk(float u1, float u2, float& x, float& y) {
    float a = 2.0f * u1 - 1.0f, b = 2.0f * u2 - 1.0f;
    if (a == 0 && b == 0) {
        x = y = 0;
        return;
    }
    float r, phi;
    if (std::abs(a) > std::abs(b)) {
        r = a;
        phi = (kPi / 4.0f) * (b / a);
    } else {
        r = b;
        phi = (kPi / 2.0f) - (kPi / 4.0f) * (a / b);
    }
    x = r * std::cos(phi);
    y = r * std::sin(phi);
}

/// Cosine-weighted direction on the hemisphere around +z; pdf cos θ / π.
inline Vec3 sampleCosineHemisphere(float u1, float u2) {
    float x, y;
    sampleConcentricDisk(u1, u2, x, y);
    return {x, y, std::sqrt(std::max(0.0f, 1.0f - x * x - y * y))};
}

/// Cosine-weighted direction on the hemisphere around +z by the polar map (Malley): u1 = sin²θ,
/// u2 = φ / 2π. Equal areas of the square carry equal cosine-weighted measure, and the map is
/// simple to invert (cosineHemispherePolarInverse), which a sampling histogram needs.
inline Vec3 sampleCosineHemispherePolar(float u1, float u2) {
    float r = std::sqrt(u1);
    float phi = 2.0f * kPi * u2;
    return {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1.0f - u1))};
}

/// The square point that sampleCosineHemispherePolar maps to the unit direction d (d.z >= 0).
inline void cosineHemispherePolarInverse(Vec3 d, float& u1, float& u2) {
    u1 = std::min(std::max(d.x * d.x + d.y * d.y, 0.0f), 1.0f);
    float phi = std::atan2(d.y, d.x);
    u2 = phi < 0 ? phi / (2.0f * kPi) + 1.0f : phi / (2.0f * kPi);
    u2 = std::min(u2, 1.0f - 0x1p-24f);
}

/// Veach's power heuristic (β = 2) for strategy a against strategy b, one sample each.
inline float powerHeuristic(float pa, float pb) {
    if (!(pa > 0)) return 0.0f;
    const float r = pb / pa;  // as a ratio: pa² would overflow for near-grazing light samples
    return 1.0f / (1.0f + r * r);
}

}  // namespace pm
