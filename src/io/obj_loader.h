// Wavefront OBJ/MTL meshes via tinyobjloader: polygons fan-triangulated, per-vertex normals
// when every face of a material group has them, indices validated.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "material/material.h"
#include "scene/shape.h"

namespace pm {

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
    /// The MTL files read (SceneDescription::inputs).
    std::vector<std::filesystem::path> materialLibraries;
};

/// Loads `file` (an MTL it names is looked up beside it). Throws pm::Error naming the file for
/// a missing or unparsable file, an out-of-range index, a coordinate that is no finite number
/// (with its line), or a file
/// without triangles. Warnings (missing MTL, ignored texture maps, ...) go to `warnings`.
ObjModel loadObj(const std::filesystem::path& file, std::vector<std::string>* warnings);

}  // namespace pm
