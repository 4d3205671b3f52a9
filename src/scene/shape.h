// Geometry as the scene file describes it, before it is handed to Embree.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/bounds.h"
#include "core/vec2.h"
#include "core/vec3.h"
#include "texture/texture_param.h"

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
    /// Per-vertex texture coordinates (u, v), or empty: then each triangle has pbrt-v4's
    /// default (0, 0), (1, 0), (1, 1) at its vertices in the order the file gave them.
    std::vector<std::array<float, 2>> uvs;
    /// Per triangle of a mesh without uvs: its vertices 1 and 2 were swapped from the file's
    /// order (to wind it as its normal faces), so the default uvs keep following the file.
    /// Empty while no triangle is swapped.
    std::vector<bool> swappedFromFile;
    /// Alpha cut-out (scene/alpha_mask.h): 1 everywhere unless textured or below 1.
    FloatParam alpha{1.0f};

    /// Swaps vertices 1 and 2 of triangle i (reverses its winding), keeping track for the
    /// default texture coordinates.
    void swapWinding(size_t i);
    /// The texture coordinates of the three vertices of triangle i.
    std::array<Vec2, 3> triangleUvs(size_t i) const;
};

/// An exact sphere (Embree user geometry).
struct Sphere {
    Vec3 center;
    float radius = 1.0f;
    int material = -1;  ///< as TriangleMesh::material
    int emitter = -1;   ///< index of the area light this sphere is, or -1
    MediumInterface media{};
    /// The sphere's own axes in world space (unit, orthogonal; a left-handed set when its
    /// transform mirrors): z through its poles, x at φ = 0, for its texture coordinates.
    std::array<Vec3, 3> axes{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    FloatParam alpha{1.0f};  ///< alpha cut-out, as TriangleMesh::alpha
};

/// True if every edge of the mesh (vertices compared by position) is shared by exactly two
/// triangles: the mesh encloses a volume, as a shape with a medium inside must.
bool isClosed(const TriangleMesh& mesh);

/// The texture coordinates of the point at unit offset `local` (sphere axes, |local| = 1)
/// and ∂p/∂u, ∂p/∂v there in those axes, as pbrt-v4's full sphere: u = φ / 2π,
/// v = (π − θ) / π (v = 0 at the pole −z).
struct SphereUv {
    Vec2 uv;
    Vec3 dpdu, dpdv;
};
SphereUv sphereUv(Vec3 local, float radius);

/// Appends the two triangles of the parallelogram corner + [0,1]·edge1 + [0,1]·edge2,
/// wound so that their normal is edge1 × edge2; u runs along edge1, v along edge2.
TriangleMesh makeQuad(Vec3 corner, Vec3 edge1, Vec3 edge2, int material);

/// The box around the mesh's vertices.
Bounds3 boundsOf(const TriangleMesh& mesh);
/// The box around the sphere.
Bounds3 boundsOf(const Sphere& sphere);

}  // namespace pm
