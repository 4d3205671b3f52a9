// A ray segment o + t d, t in [tnear, tfar].
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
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
/// tfar not NaN (RayK::valid() exactly). Branch-free, on the bits: for every ray of every pass.
inline bool traceable(const Ray& r) {
    // |v| as the bits of a non-negative float order like the values, and a NaN's lie above
    // the infinities': one unsigned maximum tests all six components.
    auto magnitude = [](float v) { return std::bit_cast<uint32_t>(v) & 0x7fffffffu; };
    const uint32_t most = std::max({magnitude(r.o.x), magnitude(r.o.y), magnitude(r.o.z),
                                    magnitude(r.d.x), magnitude(r.d.y), magnitude(r.d.z)});
    const uint32_t inf = std::bit_cast<uint32_t>(std::numeric_limits<float>::infinity());
    return (most <= std::bit_cast<uint32_t>(kMaxRayComponent)) &
           (std::max(magnitude(r.tnear), magnitude(r.tfar)) <= inf);
}

}  // namespace pm
