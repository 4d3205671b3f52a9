// The vocabulary every lobe speaks (src/material/bsdf.h holds them): what a path carries, what
// kind of scattering a lobe or one sampled event is, and a sampled direction with its weight.
// Lobes work in their local shading frame, z along the shading normal on the side of wo.
#pragma once

#include <cstdint>

#include "core/rgb.h"
#include "core/vec3.h"

namespace pm {

/// What a path carries (Veach's thesis, ch. 5): camera paths carry radiance, which refraction
/// scales by (η_i / η_t)², being compressed into a narrower cone; photon paths carry power
/// (importance's adjoint), which refraction does not scale.
enum class TransportMode { Radiance, Importance };

/// pbrt-v4's BxDFFlags: reflection or transmission, and diffuse, glossy or specular (a delta).
enum class LobeFlags : uint8_t {
    None = 0,
    Reflection = 1,
    Transmission = 2,
    Diffuse = 4,
    Glossy = 8,
    Specular = 16,
    NonDelta = Diffuse | Glossy,
    All = Reflection | Transmission | Diffuse | Glossy | Specular,
};

constexpr LobeFlags operator|(LobeFlags a, LobeFlags b) {
    return static_cast<LobeFlags>(static_cast<uint8_t>(a) | static_cast<uint8_t>(b));
}
constexpr LobeFlags operator&(LobeFlags a, LobeFlags b) {
    return static_cast<LobeFlags>(static_cast<uint8_t>(a) & static_cast<uint8_t>(b));
}
/// True if a and b share a flag.
constexpr bool any(LobeFlags a, LobeFlags b) { return (a & b) != LobeFlags::None; }
constexpr bool isSpecular(LobeFlags f) { return any(f, LobeFlags::Specular); }
constexpr bool isTransmission(LobeFlags f) { return any(f, LobeFlags::Transmission); }

/// A direction sampled from a lobe (local frame) or a BSDF (world).
struct LobeSample {
    Vec3 wi;        ///< unit direction toward where the light comes from (or the photon goes)
    RGB weight;     ///< f |cos θ_i| / pdf: the factor on the path's throughput or power
    RGB f;          ///< the BSDF value at wi (0 for a delta event)
    float pdf = 0;  ///< solid-angle density of wi (a delta event: its discrete probability)
    LobeFlags flags = LobeFlags::None;  ///< the event: one of R/T, one of D/G/S
};

/// Cosine of a local direction with the shading normal.
constexpr float cosTheta(Vec3 w) { return w.z; }
constexpr float absCosTheta(Vec3 w) { return w.z < 0 ? -w.z : w.z; }
constexpr bool sameHemisphere(Vec3 a, Vec3 b) { return a.z * b.z > 0; }

}  // namespace pm
