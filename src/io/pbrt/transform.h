// 4x4 affine transforms as pbrt builds them (pbrt-v4 util/transform.h): the matrices of
// Translate, Scale, Rotate and LookAt, products, inverse, and application to points,
// directions and normals.
#pragma once

#include <array>

#include "core/affine.h"
#include "core/vec3.h"

namespace pm::pbrt {

struct Transform {
    std::array<std::array<double, 4>, 4> m{
        {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}};

    /// Row-major: m[row][col]; points are column vectors, so `a * b` applies b first.
    Transform operator*(const Transform& b) const;
    bool operator==(const Transform&) const = default;

    Vec3 point(Vec3 p) const;
    Vec3 vector(Vec3 d) const;
    /// Normals transform by the inverse transpose.
    Vec3 normal(Vec3 n) const;
    /// Determinant of the upper-left 3x3: negative if the transform swaps handedness.
    double det3() const;
    /// The upper three rows in single precision (the projective row is dropped).
    Affine3 affine() const;
    /// Throws pm::Error (without a place) if the matrix is singular.
    Transform inverse() const;

    static Transform translate(Vec3 d);
    static Transform scale(Vec3 s);
    /// `angleDeg` about `axis` (need not be unit), as pbrt's Rotate.
    static Transform rotate(double angleDeg, Vec3 axis);
    /// cameraFromWorld for an eye at `eye` looking at `look` (pbrt's LookAt). Throws pm::Error
    /// if up is parallel to the view direction or eye == look.
    static Transform lookAt(Vec3 eye, Vec3 look, Vec3 up);
    /// The matrix of pbrt's Transform / ConcatTransform: 16 numbers, column by column.
    static Transform fromColumnMajor(const std::array<double, 16>& v);
};

}  // namespace pm::pbrt
