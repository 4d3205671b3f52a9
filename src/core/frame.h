// Orthonormal basis around a unit normal, for turning local samples into world directions.
#pragma once

#include <cmath>

#include "core/vec3.h"

namespace pm {

struct Frame {
    Vec3 s, t, n;

    /// Builds a basis around unit vector n (Duff et al. 2017, branchless ONB).
    explicit Frame(Vec3 n_) : n(n_) {
        float sign = std::copysign(1.0f, n.z);
        float a = -1.0f / (sign + n.z);
        float b = n.x * n.y * a;
        s = {1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
        t = {b, sign + n.y * n.y * a, -n.y};
    }
    /// The basis around unit n whose s follows `tangent` projected onto n's plane (Gram–Schmidt),
    /// t = n × s: a shading frame aligned with ∂p/∂u, so that anisotropic lobes turn with the
    /// surface. Frame(n) when the tangent is 0 or (nearly) along n.
    Frame(Vec3 n_, Vec3 tangent) : Frame(n_) {
        const Vec3 p = tangent - n * dot(n, tangent);
        const float len2 = lengthSquared(p);
        if (!(len2 > 1e-12f * lengthSquared(tangent))) return;
        s = p / std::sqrt(len2);
        t = cross(n, s);
    }
    Vec3 toWorld(Vec3 v) const { return s * v.x + t * v.y + n * v.z; }
    Vec3 toLocal(Vec3 v) const { return {dot(v, s), dot(v, t), dot(v, n)}; }
};

}  // namespace pm
