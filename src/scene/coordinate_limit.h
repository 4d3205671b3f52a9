// The largest coordinate a scene may have, and the one wording of every error about it.
// Embree traces a ray only if its origin and direction lie within ±kMaxRayComponent (core/ray.h);
// rays start farther out than the scene itself: directional and environment photons leave a disc
// two bounding radii outside it (Light::setSceneBounds), up to |center| + 3.003·R ≤ 6.2 × the
// largest coordinate. So coordinates stop at 1e17, which also keeps squared distances (≤ 1e35)
// far from float overflow. docs/scene-format.md, "Limits".
#pragma once

#include <cmath>
#include <optional>
#include <span>
#include <sstream>
#include <string>

#include "core/bounds.h"
#include "core/ray.h"
#include "core/vec3.h"
#include "scene/shape.h"

namespace pm {

inline constexpr float kMaxCoordinate = 1e17f;
static_assert(6.2f * kMaxCoordinate < kMaxRayComponent,
              "photons of directional and environment lights must stay traceable");

/// |v| <= kMaxCoordinate; false for NaN.
inline bool withinCoordinateLimit(float v) { return std::abs(v) <= kMaxCoordinate; }
inline bool withinCoordinateLimit(Vec3 p) {
    return withinCoordinateLimit(p.x) && withinCoordinateLimit(p.y) && withinCoordinateLimit(p.z);
}

/// "(1e+20, 0, 0)" for messages.
inline std::string formatPoint(Vec3 p) {
    std::ostringstream s;
    // + 0.0f makes -0 (pbrt's mirrored x) print as 0.
    s << '(' << p.x + 0.0f << ", " << p.y + 0.0f << ", " << p.z + 0.0f << ')';
    return s.str();
}

/// "<what> is beyond ±1e17, ...": the message of every loader that refuses a coordinate.
inline std::string beyondCoordinateLimit(const std::string& what) {
    static_assert(kMaxCoordinate == 1e17f, "the message names the limit");
    return what + " is beyond ±1e17, the largest coordinate a scene can have (Embree traces no " +
           "ray beyond ±1.8e18)";
}

/// Why these shapes reach beyond the limit (the first vertex or sphere that does), or nullopt.
inline std::optional<std::string> coordinateLimitProblem(std::span<const TriangleMesh> meshes,
                                                         std::span<const Sphere> spheres) {
    for (const TriangleMesh& m : meshes)
        for (Vec3 p : m.positions)
            if (!withinCoordinateLimit(p))
                return beyondCoordinateLimit("a vertex at " + formatPoint(p));
    for (const Sphere& s : spheres) {
        const Bounds3 b = boundsOf(s);
        if (!withinCoordinateLimit(b.lo) || !withinCoordinateLimit(b.hi)) {
            std::ostringstream what;
            what << "the sphere at " << formatPoint(s.center) << " of radius " << s.radius;
            return beyondCoordinateLimit(what.str());
        }
    }
    return std::nullopt;
}

/// Why a box reaches beyond the limit ("the corner (…) of <whose> box"), or nullopt.
inline std::optional<std::string> coordinateLimitProblem(const Bounds3& box,
                                                         const std::string& whose) {
    if (box.empty()) return std::nullopt;
    for (Vec3 corner : {box.lo, box.hi})
        if (!withinCoordinateLimit(corner))
            return beyondCoordinateLimit("the corner " + formatPoint(corner) + " of " + whose +
                                         " box");
    return std::nullopt;
}

}  // namespace pm
