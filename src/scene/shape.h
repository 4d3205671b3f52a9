// Geometry as the scene file describes it, before it is handed to Embree.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/bounds.h"
#include "core/vec3.h"

namespace pm {

/// The media on the two sides of a shape (pbrt-v4's MediumInterface): indices into the
/// scene's media, -1 for none (vacuum). A shape with the same medium on both sides is no
/// boundary: a ray that crosses it stays in the medium it was in (pbrt-v4's rule, which lets
/// walls inside a fog leave the fog alone).
struct MediumInterface {
    int inside = -1;
    int outside = -1;  ///< on the side the geometric normal (as wound; outward for spheres) faces
    bool isTransition() const { return inside != outside; }
    /// The medium a ray leaving the surface along dir is in: the side dir points to, given the
    /// geometric normal ng as wound, or `current` if the shape is no boundary.
    int toward(Vec3 dir, Vec3 ng, int current) const {
        if (!isTransition()) return current;
        return dot(dir, ng) > 0 ? outside : inside;
    }
};

/// A triangle mesh (quads and OBJ files become these). Surfaces are two-sided.
struct TriangleMesh {
    std::vector<Vec3> positions;
    std::vector<std::array<uint32_t, 3>> triangles;
    std::vector<Vec3> normals;  ///< per-vertex shading normals, or empty for flat shading
    int material = -1;          ///< index into SceneDescription::materials; -1: no surface, only a
                                ///< medium boundary (material "none", pbrt's "interface")
    int emitter = -1;           ///< index of the area light this mesh is, or -1
    MediumInterface media{};
    /// Per-vertex texture coordinates (u, v) where the file has them (PLY), or empty. Read
    /// for completeness: no material uses textures yet.
    std::vector<std::array<float, 2>> uvs;
};

/// An exact sphere (Embree user geometry).
struct Sphere {
    Vec3 center;
    float radius = 1.0f;
    int material = -1;  ///< as TriangleMesh::material
    int emitter = -1;   ///< index of the area light this sphere is, or -1
    MediumInterface media{};
};

/// True if every edge of the mesh (vertices compared by position) is shared by exactly two
/// triangles: the mesh encloses a volume, as a shape with a medium inside must.
bool isClosed(const TriangleMesh& mesh);

/// Appends the two triangles of the parallelogram corner + [0,1]·edge1 + [0,1]·edge2,
/// wound so that their normal is edge1 × edge2.
TriangleMesh makeQuad(Vec3 corner, Vec3 edge1, Vec3 edge2, int material);

/// The box around the mesh's vertices.
Bounds3 boundsOf(const TriangleMesh& mesh);
/// The box around the sphere.
Bounds3 boundsOf(const Sphere& sphere);

}  // namespace pm
