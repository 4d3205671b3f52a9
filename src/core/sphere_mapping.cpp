#include "core/sphere_mapping.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/sampling.h"

namespace pm {

Vec3 equalAreaSquareToSphere(Vec2 p) {
    // On [-1, 1]², |u| + |v| = r is the circle of latitude z = ±(1 − r²) (Clarberg's
    // square-to-disc map, lifted to the sphere by Lambert's equal-area projection); the
    // position along the diamond's edge is the longitude.
    const float u = 2 * p.x - 1, v = 2 * p.y - 1;
    const float au = std::abs(u), av = std::abs(v);
    const float signedDistance = 1 - (au + av);
    const float r = 1 - std::abs(signedDistance);
    const float phi = (r == 0 ? 1 : (av - au) / r + 1) * (kPi / 4);
    const float z = std::copysign(1 - r * r, signedDistance);
    const float s = r * std::sqrt(std::max(0.0f, 2 - r * r));
    return {std::copysign(std::cos(phi), u) * s, std::copysign(std::sin(phi), v) * s, z};
}

Vec2 equalAreaSphereToSquare(Vec3 d) {
    // The forward map solved for (|u|, |v|): r from z, the share of the quadrant's longitude
    // from the angle in (|x|, |y|); the southern hemisphere folds over the diamond's edges.
    const float r = std::sqrt(std::max(0.0f, 1 - std::abs(d.z)));
    const float share = std::atan2(std::abs(d.y), std::abs(d.x)) * (2 / kPi);
    float v = share * r, u = r - v;
    if (d.z < 0) {
        std::swap(u, v);
        u = 1 - u;
        v = 1 - v;
    }
    u = std::copysign(u, d.x);
    v = std::copysign(v, d.y);
    return {std::clamp(0.5f * (u + 1), 0.0f, 1.0f), std::clamp(0.5f * (v + 1), 0.0f, 1.0f)};
}

Vec3 equirectangularToSphere(Vec2 p) {
    const float theta = kPi * p.y, alpha = 2 * kPi * (p.x - 0.5f);
    const float sinTheta = std::sin(theta);
    return {sinTheta * std::sin(alpha), std::cos(theta), -sinTheta * std::cos(alpha)};
}

Vec2 sphereToEquirectangular(Vec3 d) {
    const float theta = std::acos(std::clamp(d.y, -1.0f, 1.0f));
    const float alpha = std::atan2(d.x, -d.z);
    return {std::clamp(alpha / (2 * kPi) + 0.5f, 0.0f, 1.0f), std::clamp(theta / kPi, 0.0f, 1.0f)};
}

}  // namespace pm
