// pbrt-v4 shapes -> triangle meshes and spheres in pbrt's world space, each triangle wound
// so that its normal (p1 − p0) × (p2 − p0) is pbrt's surface normal: the side a one-sided
// area light emits to (ReverseOrientation, handedness-swapping transforms and shading normals
// as pbrt-v4 resolves them).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/pbrt/parameters.h"
#include "io/pbrt/transform.h"
#include "scene/shape.h"

namespace pm::pbrt {

struct ShapeGeometry {
    std::vector<TriangleMesh> meshes;  ///< material and emitter unset
    std::vector<Sphere> spheres;
    /// The shape's surface area in world space (for an area light's "power").
    double area() const;
};

/// Disks become fans of this many triangles (rings for an inner radius).
constexpr int kDiskSegments = 64;

/// The geometry of Shape "type"; nullopt (after an "ignored" diagnostic) for shapes or
/// variants that are not supported. Throws pm::Error for malformed data (indices out of range,
/// counts that do not match, a PLY file that cannot be read).
std::optional<ShapeGeometry> convertShape(const std::string& type, const ParameterDictionary& d,
                                          const Transform& objectToWorld, bool reverse,
                                          const FileLoc& loc, const PathResolver& resolve);

/// Applies `t` to a mesh (positions, normals), keeping each triangle's normal the transformed
/// one: winding is swapped if t swaps handedness.
void transformMesh(TriangleMesh& mesh, const Transform& t);

}  // namespace pm::pbrt
