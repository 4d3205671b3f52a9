// Light sources. Each answers the two questions the renderer asks of a light (design.md):
// emit a photon, and sample incident light at a point for direct lighting.
#pragma once

#include "core/bounds.h"
#include "core/rgb.h"
#include "core/vec3.h"

namespace pm {

enum class LightType { Point, Spot, Area, Directional };

/// A photon leaving a light: origin, unit direction, and the light's whole power Φ. The tracer
/// divides by n_e (eq. 1) and multiplies by the projection-map factor (eq. 2).
struct EmittedPhoton {
    Vec3 origin;
    Vec3 direction;
};

/// Incident light at a point from one light sample.
struct LightSample {
    Vec3 wi;       ///< unit direction from the point toward the light
    float dist;    ///< distance to the sampled light point (infinity for directional)
    RGB radiance;  ///< incident radiance divided by the solid-angle pdf of wi
};

class Light {
  public:
    static Light point(Vec3 position, RGB power);
    /// halfAngleDeg in (0, 180]: `power` is what leaves through the cone.
    static Light spot(Vec3 position, Vec3 direction, float halfAngleDeg, RGB power);
    /// One-sided Lambertian quad emitting toward edge1 × edge2.
    static Light area(Vec3 corner, Vec3 edge1, Vec3 edge2, RGB power);
    /// Parallel light travelling along `direction`; irradiance in W/m² on a perpendicular
    /// surface. Needs setSceneBounds() before use.
    static Light directional(Vec3 direction, RGB irradiance);

    LightType type() const { return type_; }
    /// Total emitted power Φ in W per channel.
    RGB power() const { return power_; }
    Vec3 position() const { return position_; }
    Vec3 direction() const { return direction_; }
    float cosHalfAngle() const { return cosHalfAngle_; }
    Vec3 corner() const { return corner_; }
    Vec3 edge1() const { return edge1_; }
    Vec3 edge2() const { return edge2_; }
    /// Unit normal of an area light (edge1 × edge2), the side it emits to.
    Vec3 normal() const { return normal_; }
    float area() const { return area_; }

    /// Directional lights start photons on a disc covering the scene's bounding sphere;
    /// their power is irradiance × disc area.
    void setSceneBounds(const Bounds3& bounds);

    /// Emits a photon. `u` (in [0,1)²) is the sample the projection map grids: the direction
    /// for point, spot and area lights, the position on the disc for directional light.
    /// Equal areas of `u` carry equal emission probability. `v` is the other sample
    /// (position on an area light; unused otherwise).
    EmittedPhoton emit(float u1, float u2, float v1, float v2) const;

    /// Samples direct light arriving at x. Returns false if x receives nothing.
    bool sampleLi(Vec3 x, float u1, float u2, LightSample& out) const;
    /// Solid-angle density with which sampleLi(x, ...) picks the direction toward lightPoint,
    /// a point on an area light (for multiple importance sampling); 0 for the delta lights.
    float pdfLi(Vec3 x, Vec3 lightPoint) const;

    /// Radiance an area light emits toward direction w leaving its surface (0 behind it).
    RGB emittedRadiance(Vec3 w) const;

    /// The centre the projection map looks from, and how far emission origins spread around it
    /// (half-diagonal of an area light, 0 for point and spot lights).
    Vec3 projectionCenter() const;
    float projectionSpread() const;

  private:
    LightType type_ = LightType::Point;
    RGB power_;
    RGB irradiance_;
    Vec3 position_;
    Vec3 direction_{0, 0, -1};
    float cosHalfAngle_ = -1.0f;
    Vec3 corner_, edge1_, edge2_, normal_;
    float area_ = 0;
    float discRadius_ = 0;
};

}  // namespace pm
