// A ray segment o + t d, t in [tnear, tfar].
#pragma once

#include <cmath>
#include <limits>

#include "core/vec3.h"

namespace pm {

struct Ray {
    Vec3 o;
    Vec3 d;
    float tnear = 0.0f;
    float tfar = std::numeric_limits<float>::infinity();
};

/// The largest magnitude Embree 3 takes for a component of a ray's origin or direction: its
/// FLT_LARGE (kernels/common/ray.h, RayK::valid()). Debian's Embree keeps its assertions, so a
/// larger one (or a NaN) aborts the process instead of missing.
inline constexpr float kMaxRayComponent = 1.844e18f;

/// True if Embree can trace the ray: origin and direction within ±kMaxRayComponent, tnear and
/// tfar not NaN (RayK::valid() exactly). Branch-free enough for every ray of every pass.
inline bool traceable(const Ray& r) {
    constexpr float m = kMaxRayComponent;
    // Written as <= so that NaN fails every comparison.
    return std::abs(r.o.x) <= m && std::abs(r.o.y) <= m && std::abs(r.o.z) <= m &&
           std::abs(r.d.x) <= m && std::abs(r.d.y) <= m && std::abs(r.d.z) <= m &&
           !std::isnan(r.tnear) && !std::isnan(r.tfar);
}

}  // namespace pm
