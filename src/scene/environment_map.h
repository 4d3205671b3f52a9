// The radiance of an environment image over the sphere of directions, looked up by the nearest
// texel (as pbrt-v4's ImageInfiniteLight), and sampled in proportion to it: a piecewise-constant
// distribution over the texels (pbrt-v4 PiecewiseConstant2D of each texel's channel mean times
// its solid angle), and uniformly in solid angle within the texel, so that a sample's radiance
// over its pdf is the same for every direction of a grey image.
#pragma once

#include "core/affine.h"
#include "core/image.h"
#include "core/piecewise_constant.h"
#include "core/rgb.h"
#include "core/vec2.h"
#include "core/vec3.h"

namespace pm {

enum class EnvironmentMapping {
    EqualArea,        ///< pbrt-v4's equal-area octahedral square; +z up in the light's space
    Equirectangular,  ///< latitude-longitude, twice as wide as high; +y up in the light's space
};

class EnvironmentMap {
  public:
    /// `image`: radiance in W/(m²·sr) per channel (negative values count as 0). `worldFromLight`:
    /// an orthogonal linear map (a rotation, or a rotation and a mirror; its translation is
    /// ignored) from the mapping's space to the world. Throws pm::Error (without a place) for an
    /// empty image, a non-square equal-area one, or a NaN or infinite texel.
    EnvironmentMap(Image image, EnvironmentMapping mapping, const Affine3& worldFromLight);

    EnvironmentMapping mapping() const { return mapping_; }
    const Image& image() const { return image_; }

    /// Radiance arriving from the unit world direction w (w points away from the scene).
    RGB radiance(Vec3 w) const;

    struct Sample {
        Vec3 wi;       ///< unit world direction toward the sky
        RGB radiance;  ///< radiance(wi)
        float pdf;     ///< solid-angle density of wi
    };
    /// A direction drawn with density pdf(wi) for u ∈ [0, 1)².
    Sample sample(Vec2 u) const;
    /// The solid-angle density with which sample() returns w.
    float pdf(Vec3 w) const;

    /// ∫ L dω over the sphere per channel (Σ texel radiance · texel solid angle).
    RGB integral() const { return integral_; }

  private:
    /// The texel a world direction falls in.
    void texelOf(Vec3 w, int& x, int& y) const;
    /// Solid angle of a texel of row y.
    float texelSolidAngle(int y) const;

    Image image_;
    EnvironmentMapping mapping_;
    Affine3 worldFromLight_;
    PiecewiseConstant2D distribution_;
    RGB integral_;
};

}  // namespace pm
