// An area light's radiance from an image over its texture coordinates (pbrt-v4's
// DiffuseAreaLight with "filename": L(uv) = scale · the image bilinearly interpolated at
// (u, 1 − v), borders clamped, negative values 0), and a piecewise-constant distribution over
// small cells of the emitter's triangles in proportion to that radiance, so that photons leave
// in proportion to the radiance over the surface (Jensen eq. 1: photons of nearly equal power;
// each carries its exact share, EmittedPhoton::weight).
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "core/image.h"
#include "core/piecewise_constant.h"
#include "core/rgb.h"
#include "core/vec2.h"
#include "core/vec3.h"

namespace pm {

/// One triangle of an area light, in world space.
struct EmitterTriangle {
    Vec3 p0, e1, e2;           ///< p0 + u e1 + v e2, u, v >= 0, u + v <= 1
    Vec3 normal;               ///< unit e1 × e2: the side a one-sided emitter lights
    std::array<Vec2, 3> uv{};  ///< texture coordinates at p0, p0 + e1, p0 + e2

    Vec3 point(float b1, float b2) const { return p0 + e1 * b1 + e2 * b2; }
    Vec2 uvAt(float b1, float b2) const {
        return uv[0] + (uv[1] - uv[0]) * b1 + (uv[2] - uv[0]) * b2;
    }
};

class EmissionImage {
  public:
    /// `image` in linear RGB, `scale` applied to every texel. Cells follow the image's texels
    /// over each triangle's uv footprint (about four per texel, from 8² to 256² per triangle,
    /// at most 2²⁰ in all). Throws pm::Error (without a place) for an empty image or a NaN or
    /// infinite texel.
    EmissionImage(std::shared_ptr<const Image> image, RGB scale,
                  const std::vector<EmitterTriangle>& triangles);
    /// The same over a whole sphere of `radius` in its own texture coordinates (sphereUv:
    /// u = φ / 2π, v = (π − θ) / π): cells of equal Δu and equal Δ cos θ, about two per texel
    /// along each axis (between 16 × 8 and 1024 × 512).
    EmissionImage(std::shared_ptr<const Image> image, RGB scale, float radius);

    /// Radiance at texture coordinates uv.
    RGB radiance(Vec2 uv) const;
    /// ∫ L dA over the triangles (one side), by the midpoint rule on the cells.
    RGB integral() const { return integral_; }

    struct Point {
        size_t triangle;
        float b1, b2;   ///< barycentric coordinates: triangle.point(b1, b2)
        float pdfArea;  ///< density per unit area of the surface
    };
    /// A point drawn in proportion to the cells' radiance (channel mean) for u ∈ [0, 1)².
    Point sample(float u1, float u2) const;

    struct SpherePoint {
        Vec2 uv;        ///< the sphere's texture coordinates
        float pdfArea;  ///< density per unit area of the sphere
    };
    /// For the sphere's image: a point drawn as sample() draws one.
    SpherePoint sampleSphere(float u1, float u2) const;

  private:
    std::shared_ptr<const Image> image_;
    RGB scale_;
    RGB integral_;
    PiecewiseConstant1D cells_;        ///< every triangle's cells, triangle after triangle
    std::vector<size_t> firstCell_;    ///< per triangle, and the total at the end
    std::vector<int> side_;            ///< per triangle: its cells are side × side
    std::vector<float> triangleArea_;  ///< per triangle
    int columns_ = 0, rows_ = 0;  ///< a sphere's cells: Δu = 1 / columns, Δ cos θ = 2 / rows
    float cellArea_ = 0;          ///< the area of each of them
};

}  // namespace pm
