// Jensen's glossy lobe: the normalised modified Phong BRDF g (n + 2) / (2π) cos^n α, α the angle
// between wi and the mirror direction of wo (Lafortune and Willems 1994).
#pragma once

#include <optional>

#include "core/vec2.h"
#include "material/lobe.h"

namespace pm {

struct PhongLobe {
    RGB g;               ///< reflectance scale per channel
    float exponent = 1;  ///< n > 0

    LobeFlags flags() const { return LobeFlags::Glossy | LobeFlags::Reflection; }
    /// The lobe per unit g: (n + 2) / (2π) cos^n α on wo's side, 0 beyond 90° from the mirror.
    float lobe(Vec3 wo, Vec3 wi) const;
    RGB f(Vec3 wo, Vec3 wi, TransportMode) const { return g * lobe(wo, wi); }
    /// (n + 1) / (2π) cos^n α over the whole sphere of directions.
    float pdf(Vec3 wo, Vec3 wi, TransportMode) const;
    /// A direction about the mirror direction with pdf(); below the surface its weight is 0, so
    /// the normalised lobe loses energy at grazing angles. That is the model, not a sampling
    /// error. Otherwise the weight is g (n + 2) / (n + 1) cos θ_i (cos^n α cancels).
    std::optional<LobeSample> sample(Vec3 wo, float uc, Vec2 u, TransportMode mode) const;
    /// g: the lobe's albedo at normal incidence, an upper bound at every angle (so that the
    /// photon roulette's survivor weight stays below (n + 2) / (n + 1)).
    RGB albedo(Vec3, TransportMode) const { return g; }
};

}  // namespace pm
