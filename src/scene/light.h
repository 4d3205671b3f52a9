// Light sources. Each answers the two questions the renderer asks of a light (design.md):
// emit a photon, and sample incident light at a point for direct lighting.
#pragma once

#include <vector>

#include "core/bounds.h"
#include "core/rgb.h"
#include "core/vec3.h"
#include "scene/shape.h"

namespace pm {

enum class LightType {
    Point,
    Spot,
    Area,         ///< a diffuse emitter on a surface: a quad, any triangle mesh, or a sphere
    Directional,  ///< parallel light from one direction
    Environment,  ///< uniform radiance arriving from every direction (an infinite light)
};

/// A photon leaving a light: origin, unit direction, and the light's whole power Φ. The tracer
/// divides by n_e (eq. 1) and multiplies by the projection-map factor (eq. 2).
struct EmittedPhoton {
    Vec3 origin;
    Vec3 direction;
};

/// Incident light at a point from one light sample.
struct LightSample {
    Vec3 wi;        ///< unit direction from the point toward the light
    float dist;     ///< distance to the sampled light point (infinity for directional, environment)
    RGB radiance;   ///< incident radiance divided by the solid-angle pdf of wi
    float pdf = 0;  ///< that solid-angle pdf; 0 for the delta lights (point, spot, directional)
};

/// One triangle of an area light, in world space.
struct EmitterTriangle {
    Vec3 p0, e1, e2;  ///< p0 + u e1 + v e2, u, v >= 0, u + v <= 1
    Vec3 normal;      ///< unit e1 × e2: the side a one-sided emitter lights
};

class Light {
  public:
    static Light point(Vec3 position, RGB power);
    /// halfAngleDeg in (0, 180]: `power` is what leaves through the cone.
    static Light spot(Vec3 position, Vec3 direction, float halfAngleDeg, RGB power);
    /// One-sided Lambertian quad emitting toward edge1 × edge2; the light brings its own
    /// (black) geometry to the scene (needsGeometry()).
    static Light area(Vec3 corner, Vec3 edge1, Vec3 edge2, RGB power);
    /// A diffuse emitter of radiance L on every triangle of `mesh` (which stays in the scene as
    /// geometry with its own material: set mesh.emitter to this light's index). One-sided
    /// emitters light the side of each triangle's winding normal. Triangles of zero area are
    /// skipped; throws pm::Error if none is left.
    static Light meshArea(const TriangleMesh& mesh, RGB radiance, bool twoSided);
    /// A diffuse emitter of radiance L on the outside of `sphere` (set sphere.emitter).
    static Light sphereArea(const Sphere& sphere, RGB radiance);
    /// Parallel light travelling along `direction`; irradiance in W/m² on a perpendicular
    /// surface. Needs setSceneBounds() before use.
    static Light directional(Vec3 direction, RGB irradiance);
    /// Radiance L arriving from every direction. Needs setSceneBounds() before use.
    static Light environment(RGB radiance);

    LightType type() const { return type_; }
    /// Point, spot and directional lights: no surface a ray can find, no solid-angle pdf.
    bool isDelta() const {
        return type_ == LightType::Point || type_ == LightType::Spot ||
               type_ == LightType::Directional;
    }
    /// Total emitted power Φ in W per channel.
    RGB power() const { return power_; }
    Vec3 position() const { return position_; }
    Vec3 direction() const { return direction_; }
    float cosHalfAngle() const { return cosHalfAngle_; }
    /// Unit normal of the first triangle of an area light (the whole light's, for a quad).
    Vec3 normal() const { return triangles_.empty() ? Vec3(0, 0, 1) : triangles_[0].normal; }
    /// Emitting surface area (of one side).
    float area() const { return area_; }
    bool twoSided() const { return twoSided_; }
    const std::vector<EmitterTriangle>& triangles() const { return triangles_; }
    /// True for Light::area: the scene adds the light's triangles as black geometry.
    bool needsGeometry() const { return needsGeometry_; }
    /// Whether a projection map may grid emit()'s `u` (the direction sample): true when the
    /// direction `u` gives does not depend on where on the light the photon starts (point,
    /// spot, directional, planar area lights); false for curved emitters and the environment.
    bool projectable() const { return projectable_; }

    /// Directional and environment lights start photons on a disc covering the scene's
    /// bounding sphere; their power follows from its area.
    void setSceneBounds(const Bounds3& bounds);

    /// Emits a photon. `u` (in [0,1)²) is the sample the projection map grids: the direction
    /// for point, spot and area lights, the position on the disc for directional light.
    /// Equal areas of `u` carry equal emission probability. `v` is the other sample
    /// (position on an area light or the environment's disc; unused otherwise).
    EmittedPhoton emit(float u1, float u2, float v1, float v2) const;

    /// Samples direct light arriving at x. Returns false if x receives nothing.
    bool sampleLi(Vec3 x, float u1, float u2, LightSample& out) const;
    /// Solid-angle density with which sampleLi(x, ...) picks the direction toward lightPoint
    /// on this light's surface (normal lightNormal, as the surface is wound), for multiple
    /// importance sampling; the environment's ignores the point; 0 for the delta lights.
    float pdfLi(Vec3 x, Vec3 lightPoint, Vec3 lightNormal) const;

    /// Radiance the light sends along w from a point of its surface whose geometric normal
    /// (as wound; outward for spheres) is n; the environment's along any w.
    RGB emittedRadiance(Vec3 w, Vec3 n) const;

    /// The centre the projection map looks from, and how far emission origins spread around it
    /// (the farthest vertex of an area light, 0 for point and spot lights).
    Vec3 projectionCenter() const { return position_; }
    float projectionSpread() const { return spread_; }

  private:
    /// Triangle of the area light that u falls in by area, with u rescaled to [0, 1) in it.
    size_t pickTriangle(float& u) const;
    bool sampleTriangles(Vec3 x, float u1, float u2, LightSample& out) const;
    bool sampleSphere(Vec3 x, float u1, float u2, LightSample& out) const;
    void finishArea(RGB radiance);

    LightType type_ = LightType::Point;
    RGB power_;
    RGB irradiance_;  ///< directional
    RGB radiance_;    ///< area and environment
    Vec3 position_;
    Vec3 direction_{0, 0, -1};
    float cosHalfAngle_ = -1.0f;
    std::vector<EmitterTriangle> triangles_;
    std::vector<float> cdf_;  ///< cumulative triangle areas / total, last = 1
    bool sphere_ = false;
    float radius_ = 0;  ///< sphere emitter
    float area_ = 0;
    float spread_ = 0;
    float discRadius_ = 0;
    bool twoSided_ = false;
    bool needsGeometry_ = false;
    bool projectable_ = true;
};

}  // namespace pm
