// Geometry as the scene file describes it, before it is handed to Embree.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/bounds.h"
#include "core/vec3.h"

namespace pm {

/// A triangle mesh (quads and OBJ files become these). Surfaces are two-sided.
struct TriangleMesh {
    std::vector<Vec3> positions;
    std::vector<std::array<uint32_t, 3>> triangles;
    std::vector<Vec3> normals;  ///< per-vertex shading normals, or empty for flat shading
    int material = -1;          ///< index into SceneDescription::materials
    int emitter = -1;           ///< index of the area light this mesh is, or -1
    /// Per-vertex texture coordinates (u, v) where the file has them (PLY), or empty. Read
    /// for completeness: no material uses textures yet.
    std::vector<std::array<float, 2>> uvs;
};

/// An exact sphere (Embree user geometry).
struct Sphere {
    Vec3 center;
    float radius = 1.0f;
    int material = -1;
    int emitter = -1;  ///< index of the area light this sphere is, or -1
};

/// Appends the two triangles of the parallelogram corner + [0,1]·edge1 + [0,1]·edge2,
/// wound so that their normal is edge1 × edge2.
TriangleMesh makeQuad(Vec3 corner, Vec3 edge1, Vec3 edge2, int material);

/// The box around the mesh's vertices.
Bounds3 boundsOf(const TriangleMesh& mesh);
/// The box around the sphere.
Bounds3 boundsOf(const Sphere& sphere);

}  // namespace pm
