// Wavefront OBJ/MTL meshes via tinyobjloader: polygons fan-triangulated, per-vertex normals
// when every face of a material group has them, indices validated.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/vec2.h"
#include "material/material.h"
#include "scene/shape.h"

namespace pm {

/// A texture map an MTL material names, with the options the renderer honours: -s (scale of
/// u, v), -o (offset), -clamp on.
struct ObjMap {
    std::filesystem::path file;  ///< beside the OBJ; empty: no map
    Vec2 scale{1, 1}, offset{0, 0};
    bool clamp = false;
    /// What the map's values are multiplied by: Ns for map_Ns, d for map_d, -bm for a bump
    /// map (the MTL specification's rule); 1 otherwise.
    float factor = 1;
};

/// The maps of one MTL material: map_Kd, map_Ks, map_Ns, map_d, map_bump (or bump), norm.
struct ObjMaps {
    ObjMap kd, ks, ns, d, bump, norm;
};

struct ObjModel {
    /// One mesh per material used by the faces; mesh.material indexes `materials`, or is -1
    /// for faces without a (known) `usemtl`.
    std::vector<TriangleMesh> meshes;
    /// The MTL materials the faces use, named as in the MTL file. Kd -> diffuse; Ks ->
    /// specular with illum 3, 5, 7, -> glossy of exponent Ns with illum 2 (ignored with 0, 1);
    /// Tf -> transmission with illum 4, 6, 7, else (1 - d) · Tf (Tf white when absent); Ni ->
    /// ior (1.5 when absent or 1). Not validated: the caller checks d + s + t + g <= 1.
    std::vector<Material> materials;
    /// Ke of each material (emitted radiance; black for none), parallel to `materials`.
    std::vector<RGB> emission;
    /// The texture maps of each material, parallel to `materials` (the caller loads them).
    std::vector<ObjMaps> maps;
    /// The MTL files read (SceneDescription::inputs).
    std::vector<std::filesystem::path> materialLibraries;
};

/// Loads `file` (an MTL it names is looked up beside it). Throws pm::Error naming the file for
/// a missing or unparsable file, an out-of-range index, a coordinate that is no finite number
/// (with its line), or a file without triangles. Warnings (missing MTL, texture maps the
/// renderer does not read, ...) go to `warnings`.
ObjModel loadObj(const std::filesystem::path& file, std::vector<std::string>* warnings);

}  // namespace pm
