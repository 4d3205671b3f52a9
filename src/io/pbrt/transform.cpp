#include "io/pbrt/transform.h"

#include <cmath>
#include <numbers>
#include <utility>

#include "core/error.h"

namespace pm::pbrt {

Transform Transform::operator*(const Transform& b) const {
    Transform r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += m[i][k] * b.m[k][j];
            r.m[i][j] = s;
        }
    return r;
}

Vec3 Transform::point(Vec3 p) const {
    double v[3];
    for (int i = 0; i < 3; ++i) v[i] = m[i][0] * p.x + m[i][1] * p.y + m[i][2] * p.z + m[i][3];
    double w = m[3][0] * p.x + m[3][1] * p.y + m[3][2] * p.z + m[3][3];
    if (w != 1.0 && w != 0.0)
        for (double& x : v) x /= w;
    return {float(v[0]), float(v[1]), float(v[2])};
}

Vec3 Transform::vector(Vec3 d) const {
    return {float(m[0][0] * d.x + m[0][1] * d.y + m[0][2] * d.z),
            float(m[1][0] * d.x + m[1][1] * d.y + m[1][2] * d.z),
            float(m[2][0] * d.x + m[2][1] * d.y + m[2][2] * d.z)};
}

Vec3 Transform::normal(Vec3 n) const {
    // (M^-1)^T n: the cofactor matrix of the 3x3 part is det · (M^-1)^T; the scale does not
    // matter for a direction, the sign does (keep det's sign out of it).
    auto c = [&](int r0, int r1, int c0, int c1) {
        return m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0];
    };
    double cof[3][3] = {{c(1, 2, 1, 2), -c(1, 2, 0, 2), c(1, 2, 0, 1)},
                        {-c(0, 2, 1, 2), c(0, 2, 0, 2), -c(0, 2, 0, 1)},
                        {c(0, 1, 1, 2), -c(0, 1, 0, 2), c(0, 1, 0, 1)}};
    double s = det3() < 0 ? -1.0 : 1.0;
    return {float(s * (cof[0][0] * n.x + cof[0][1] * n.y + cof[0][2] * n.z)),
            float(s * (cof[1][0] * n.x + cof[1][1] * n.y + cof[1][2] * n.z)),
            float(s * (cof[2][0] * n.x + cof[2][1] * n.y + cof[2][2] * n.z))};
}

Affine3 Transform::affine() const {
    Affine3 a;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) a.m[r][c] = float(m[r][c]);
    return a;
}

double Transform::det3() const {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

Transform Transform::inverse() const {
    // Gauss-Jordan with partial pivoting on [m | I].
    double a[4][8];
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            a[i][j] = m[i][j];
            a[i][j + 4] = i == j ? 1 : 0;
        }
    for (int col = 0; col < 4; ++col) {
        int pivot = col;
        for (int r = col + 1; r < 4; ++r)
            if (std::abs(a[r][col]) > std::abs(a[pivot][col])) pivot = r;
        if (!(std::abs(a[pivot][col]) > 1e-300)) throw Error("the transform is singular");
        for (int j = 0; j < 8; ++j) std::swap(a[col][j], a[pivot][j]);
        double inv = 1.0 / a[col][col];
        for (int j = 0; j < 8; ++j) a[col][j] *= inv;
        for (int r = 0; r < 4; ++r) {
            if (r == col) continue;
            double f = a[r][col];
            for (int j = 0; j < 8; ++j) a[r][j] -= f * a[col][j];
        }
    }
    Transform r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r.m[i][j] = a[i][j + 4];
    return r;
}

Transform Transform::translate(Vec3 d) {
    Transform t;
    t.m[0][3] = d.x;
    t.m[1][3] = d.y;
    t.m[2][3] = d.z;
    return t;
}

Transform Transform::scale(Vec3 s) {
    Transform t;
    t.m[0][0] = s.x;
    t.m[1][1] = s.y;
    t.m[2][2] = s.z;
    return t;
}

Transform Transform::rotate(double angleDeg, Vec3 axis) {
    double len =
        std::sqrt(double(axis.x) * axis.x + double(axis.y) * axis.y + double(axis.z) * axis.z);
    if (!(len > 0)) throw Error("Rotate about a zero axis");
    double x = axis.x / len, y = axis.y / len, z = axis.z / len;
    double th = angleDeg * std::numbers::pi / 180.0;
    double s = std::sin(th), c = std::cos(th);
    // Rodrigues' formula, as pbrt-v4's Rotate(sinTheta, cosTheta, axis).
    Transform t;
    t.m[0] = {x * x + (1 - x * x) * c, x * y * (1 - c) - z * s, x * z * (1 - c) + y * s, 0};
    t.m[1] = {x * y * (1 - c) + z * s, y * y + (1 - y * y) * c, y * z * (1 - c) - x * s, 0};
    t.m[2] = {x * z * (1 - c) - y * s, y * z * (1 - c) + x * s, z * z + (1 - z * z) * c, 0};
    return t;
}

Transform Transform::lookAt(Vec3 eye, Vec3 look, Vec3 up) {
    // Of any scale: an eye at 1e22 overflows the square of the view's length, not the view.
    Vec3 dir = normalizeAnyScale(look - eye);
    if (!(lengthSquared(dir) > 0)) throw Error("LookAt: the eye and the look-at point coincide");
    const Vec3 unitUp = normalizeAnyScale(up);
    if (!(lengthSquared(unitUp) > 0)) throw Error("LookAt: the up vector is zero");
    Vec3 c = cross(unitUp, dir);
    if (!(length(c) > 1e-6f))
        throw Error("LookAt: the up vector is parallel to the view direction");
    // pbrt is left-handed: right = up × dir; the columns of worldFromCamera are right, up,
    // dir and the eye.
    Vec3 right = normalize(c);
    Vec3 newUp = cross(dir, right);
    Transform worldFromCamera;
    for (int i = 0; i < 3; ++i) {
        worldFromCamera.m[i][0] = right[i];
        worldFromCamera.m[i][1] = newUp[i];
        worldFromCamera.m[i][2] = dir[i];
        worldFromCamera.m[i][3] = eye[i];
    }
    return worldFromCamera.inverse();
}

Transform Transform::fromColumnMajor(const std::array<double, 16>& v) {
    Transform t;
    for (int col = 0; col < 4; ++col)
        for (int row = 0; row < 4; ++row) t.m[row][col] = v[col * 4 + row];
    return t;
}

}  // namespace pm::pbrt
