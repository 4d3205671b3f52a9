// Affine maps of 3-space as a 3×4 matrix (linear part and translation): the placement of an
// instance, with its inverse for normals and object-space work.
#pragma once

#include <array>
#include <cmath>
#include <optional>

#include "core/bounds.h"
#include "core/vec3.h"

namespace pm {

struct Affine3 {
    /// Row-major: m[row][col]; columns 0-2 are the linear part L, column 3 the translation.
    std::array<std::array<float, 4>, 3> m{{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}};

    bool operator==(const Affine3&) const = default;

    Vec3 point(Vec3 p) const { return vector(p) + Vec3(m[0][3], m[1][3], m[2][3]); }
    Vec3 vector(Vec3 v) const {
        return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
                m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
                m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
    }
    /// Lᵀ v. Called on the inverse map, this carries normals: n' = (L⁻¹)ᵀ n keeps n' ⟂ the
    /// mapped surface and on the side n was, also when L mirrors (det < 0).
    Vec3 transposedVector(Vec3 v) const {
        return {m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z,
                m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z,
                m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z};
    }
    float det() const {
        return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
               m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
               m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    }
    /// The inverse map, or nullopt if L is singular or either map is not finite in floats.
    std::optional<Affine3> inverse() const {
        // Adjugate over the determinant, in double: instances may scale by large factors.
        auto a = [&](int r, int c) { return double(m[r][c]); };
        double cof[3][3];
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) {
                int r0 = (r + 1) % 3, r1 = (r + 2) % 3, c0 = (c + 1) % 3, c1 = (c + 2) % 3;
                cof[r][c] = a(r0, c0) * a(r1, c1) - a(r0, c1) * a(r1, c0);
            }
        double d = a(0, 0) * cof[0][0] + a(0, 1) * cof[0][1] + a(0, 2) * cof[0][2];
        if (!(std::abs(d) > 0) || !std::isfinite(d)) return std::nullopt;
        Affine3 inv;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) inv.m[r][c] = float(cof[c][r] / d);
        Vec3 t = inv.vector({m[0][3], m[1][3], m[2][3]});
        for (int r = 0; r < 3; ++r) inv.m[r][3] = -t[r];
        // A scale near float's limits has an inverse beyond them.
        for (const auto& row : inv.m)
            for (float v : row)
                if (!std::isfinite(v)) return std::nullopt;
        return inv;
    }
};

/// The box around the image of box b (its eight corners mapped).
inline Bounds3 transformBounds(const Affine3& t, const Bounds3& b) {
    Bounds3 out;
    if (b.empty()) return out;
    for (int i = 0; i < 8; ++i)
        out.extend(
            t.point({i & 1 ? b.hi.x : b.lo.x, i & 2 ? b.hi.y : b.lo.y, i & 4 ? b.hi.z : b.lo.z}));
    return out;
}

}  // namespace pm
