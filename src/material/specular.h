// The delta lobes of Jensen's material: a mirror of constant reflectance s, and a smooth
// dielectric of transmittance t whose Fresnel reflectance F moves F·t into reflection.
#pragma once

#include <optional>

#include "core/vec2.h"
#include "material/lobe.h"

namespace pm {

/// A specular event's direction and weight, for the camera pass that follows every branch.
struct SpecularBranch {
    Vec3 wi;
    RGB weight;  ///< the event's whole coefficient (not divided by a probability)
    LobeFlags flags;
};

/// Up to two branches of one delta lobe.
struct SpecularBranches {
    SpecularBranch branch[2];
    int count = 0;
};

constexpr Vec3 mirrorLocal(Vec3 w) { return {-w.x, -w.y, w.z}; }

struct MirrorLobe {
    RGB r;  ///< reflectance at every angle

    LobeFlags flags() const { return LobeFlags::Specular | LobeFlags::Reflection; }
    RGB f(Vec3, Vec3, TransportMode) const { return RGB(0.0f); }
    float pdf(Vec3, Vec3, TransportMode) const { return 0.0f; }
    std::optional<LobeSample> sample(Vec3 wo, float, Vec2, TransportMode) const {
        return LobeSample{mirrorLocal(wo), r, RGB(0.0f), 1.0f, flags()};
    }
    RGB albedo(Vec3, TransportMode) const { return r; }
    SpecularBranches branches(Vec3 wo, TransportMode) const {
        return {{{mirrorLocal(wo), r, flags()}}, 1};
    }
};

/// A smooth interface between wo's side (index 1) and the other (relative index eta = η_t/η_i),
/// scaled by t: reflection F·t, refraction (1 − F)·t, which carries 1/η² in radiance mode.
/// `events` may keep one of the two (pbrt-v4's BxDFReflTransFlags): the lobe is then that
/// part alone (a coat's reflection, src/material/layered.h), sampled with probability 1.
struct SmoothDielectricLobe {
    RGB t;
    float eta = 1.5f;
    LobeFlags events = LobeFlags::Reflection | LobeFlags::Transmission;

    LobeFlags flags() const {
        return LobeFlags::Specular | (events & (LobeFlags::Reflection | LobeFlags::Transmission));
    }
    RGB f(Vec3, Vec3, TransportMode) const { return RGB(0.0f); }
    float pdf(Vec3, Vec3, TransportMode) const { return 0.0f; }
    /// Reflection with probability F (uc < F), else refraction: weight t, or t/η² (radiance).
    /// With one event kept: that event, its weight t F (or t (1 − F), /η²) and probability 1;
    /// nullopt if it has none (refraction under total internal reflection).
    std::optional<LobeSample> sample(Vec3 wo, float uc, Vec2, TransportMode mode) const;
    RGB albedo(Vec3 wo, TransportMode mode) const;
    SpecularBranches branches(Vec3 wo, TransportMode mode) const;

  private:
    /// The refracted direction and the radiance factor; false under total internal reflection.
    bool refracted(Vec3 wo, TransportMode mode, Vec3& wt, float& scale) const;
};

}  // namespace pm
