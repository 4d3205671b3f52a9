// Light sources. Each answers the two questions the renderer asks of a light (design.md):
// emit a photon, and sample incident light at a point for direct lighting.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "core/bounds.h"
#include "core/image.h"
#include "core/piecewise_constant.h"
#include "core/rgb.h"
#include "core/vec3.h"
#include "scene/emission_image.h"
#include "scene/environment_map.h"
#include "scene/shape.h"

namespace pm {

enum class LightType {
    Point,
    Spot,
    Area,         ///< a diffuse emitter on a surface: a quad, any triangle mesh, or a sphere
    Directional,  ///< parallel light from one direction
    Environment,  ///< radiance arriving from every direction (an infinite light), uniform or
                  ///< from an image
};

/// A photon leaving a light: origin, unit direction, and its power relative to the light's
/// whole power Φ, which the tracer divides by n_e (eq. 1) and multiplies by the projection-map
/// factor (eq. 2). `weight` is 1 for lights whose emission is sampled exactly in proportion to
/// their power; an image's photons carry L / (p Φ) per channel (radiance over the density of
/// the photon's origin and direction, in units of Φ), 1 on average and for a grey image exactly.
struct EmittedPhoton {
    Vec3 origin;
    Vec3 direction;
    RGB weight{1.0f};
};

/// Incident light at a point from one light sample.
struct LightSample {
    Vec3 wi;        ///< unit direction from the point toward the light
    float dist;     ///< distance to the sampled light point (infinity for directional, environment)
    RGB radiance;   ///< incident radiance divided by the solid-angle pdf of wi
    float pdf = 0;  ///< that solid-angle pdf; 0 for the delta lights (point, spot, directional)
};

class Light {
  public:
    static Light point(Vec3 position, RGB power);
    /// halfAngleDeg in (0, 180]: `power` is what leaves through the cone. With falloffDeg in
    /// (0, halfAngleDeg] the intensity falls smoothly to 0 over the outer falloffDeg degrees of
    /// the cone (pbrt-v4's spot: smoothstep from cos(halfAngle) to cos(halfAngle − falloff)),
    /// else the cone is hard.
    static Light spot(Vec3 position, Vec3 direction, float halfAngleDeg, RGB power,
                      float falloffDeg = 0);
    /// One-sided Lambertian quad emitting toward edge1 × edge2; the light brings its own
    /// (black) geometry to the scene (needsGeometry()).
    static Light area(Vec3 corner, Vec3 edge1, Vec3 edge2, RGB power);
    /// A diffuse emitter of radiance L on every triangle of `mesh` (which stays in the scene as
    /// geometry with its own material: set mesh.emitter to this light's index). One-sided
    /// emitters light the side of each triangle's winding normal. Triangles of zero area are
    /// skipped; throws pm::Error if none is left. With an `image`, the radiance at a point is
    /// `radiance` times the image at the mesh's texture coordinates there (EmissionImage; a
    /// mesh without uvs has pbrt-v4's (0, 0), (1, 0), (1, 1) on each triangle).
    static Light meshArea(const TriangleMesh& mesh, RGB radiance, bool twoSided,
                          std::shared_ptr<const Image> image = nullptr);
    /// A diffuse emitter of radiance L on the outside of `sphere` (set sphere.emitter); with
    /// an `image`, L times the image at the sphere's texture coordinates (sphereUv).
    static Light sphereArea(const Sphere& sphere, RGB radiance,
                            std::shared_ptr<const Image> image = nullptr);
    /// Parallel light travelling along `direction`; irradiance in W/m² on a perpendicular
    /// surface. Needs setSceneBounds() before use.
    static Light directional(Vec3 direction, RGB irradiance);
    /// Radiance L arriving from every direction. Needs setSceneBounds() before use.
    static Light environment(RGB radiance);
    /// Radiance from an environment image. Needs setSceneBounds() before use.
    static Light environment(std::shared_ptr<const EnvironmentMap> map);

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
    /// The environment's image, or nullptr (uniform, and every other light).
    const EnvironmentMap* environmentMap() const { return envMap_.get(); }
    /// Spot light: intensity toward a direction at cos θ from the axis, relative to the axis's
    /// (1 inside the inner cone, smoothstep across the falloff band, 0 outside).
    float spotFalloff(float cosTheta) const;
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
    /// importance sampling; for the environment lightPoint is the unit direction toward the sky
    /// (x is ignored); 0 for the delta lights.
    float pdfLi(Vec3 x, Vec3 lightPoint, Vec3 lightNormal) const;

    /// Radiance the light sends along w from a point of its surface whose geometric normal
    /// (as wound; outward for spheres) is n and texture coordinates uv (SurfaceHit::uv; read by
    /// an emitter with an image); the environment's along any w.
    RGB emittedRadiance(Vec3 w, Vec3 n, Vec2 uv = {}) const;
    /// The area light's image, or nullptr.
    const EmissionImage* emissionImage() const { return emissionImage_.get(); }

    /// The centre the projection map looks from, and how far emission origins spread around it
    /// (the farthest vertex of an area light, 0 for point and spot lights).
    Vec3 projectionCenter() const { return position_; }
    float projectionSpread() const { return spread_; }

  private:
    /// Triangle of the area light that u falls in by area, with u rescaled to [0, 1) in it.
    size_t pickTriangle(float& u) const { return triangleDistribution_.sampleDiscrete(u); }
    /// cos θ of a spot photon's direction from u ∈ [0, 1), with density ∝ spotFalloff.
    float sampleSpotCosine(float u) const;
    bool sampleTriangles(Vec3 x, float u1, float u2, LightSample& out) const;
    bool sampleSphere(Vec3 x, float u1, float u2, LightSample& out) const;
    /// A sphere emitter's outward unit normal at texture coordinates uv, and the inverse.
    Vec3 sphereNormal(Vec2 uv) const;
    Vec2 sphereUvAt(Vec3 normal) const;
    void finishArea(RGB radiance, std::shared_ptr<const Image> image = nullptr);

    LightType type_ = LightType::Point;
    RGB power_;
    RGB irradiance_;  ///< directional
    RGB radiance_;    ///< area and environment
    Vec3 position_;
    Vec3 direction_{0, 0, -1};
    float cosHalfAngle_ = -1.0f;     ///< spot: where the intensity reaches 0
    float cosFalloffStart_ = -1.0f;  ///< spot: where it starts to fall (= cosHalfAngle_: hard)
    std::shared_ptr<const EnvironmentMap> envMap_;
    std::shared_ptr<const EmissionImage> emissionImage_;  ///< area light: radiance over uv
    std::vector<EmitterTriangle> triangles_;
    PiecewiseConstant1D triangleDistribution_;  ///< by area
    bool sphere_ = false;
    float radius_ = 0;                  ///< sphere emitter
    std::array<Vec3, 3> sphereAxes_{};  ///< sphere emitter: Sphere::axes, for its image
    float area_ = 0;
    float spread_ = 0;
    float discRadius_ = 0;
    bool twoSided_ = false;
    bool needsGeometry_ = false;
    bool projectable_ = true;
};

}  // namespace pm
