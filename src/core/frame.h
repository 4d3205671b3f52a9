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
    Vec3 toWorld(Vec3 v) const { return s * v.x + t * v.y + n * v.z; }
    Vec3 toLocal(Vec3 v) const { return {dot(v, s), dot(v, t), dot(v, n)}; }
};

}  // namespace pm
