#include "io/obj_loader.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "core/error.h"
#include "io/file_bytes.h"
#include "io/words.h"
#include "scene/coordinate_limit.h"

namespace pm {
namespace {

RGB toRgb(const tinyobj::real_t* c) { return {c[0], c[1], c[2]}; }

/// Jensen's coefficients from the MTL fields this renderer understands (see obj_loader.h).
Material toMaterial(const tinyobj::material_t& m) {
    JensenModel out;
    out.diffuse = toRgb(m.diffuse);
    const int illum = m.illum;
    const bool mirror = illum == 3 || illum == 5 || illum == 7;
    const bool refracts = illum == 4 || illum == 6 || illum == 7;
    // illum 3/5/7: Ks is a mirror; illum 2: Ks is the Phong highlight of exponent Ns, our glossy
    // lobe; illum 0/1 have no specular term.
    if (mirror) {
        out.specular = toRgb(m.specular);
    } else if (illum == 2) {
        out.glossy = toRgb(m.specular);
        out.exponent = std::max(1.0f, static_cast<float>(m.shininess));
    }
    RGB filter = toRgb(m.transmittance);
    if (filter.isBlack()) filter = RGB(1.0f);
    // illum 4/6/7: glass of filter Tf and index Ni; otherwise a dissolve d < 1 lets (1 − d) Tf
    // through.
    // (With map_d the dissolve is the alpha cut-out instead, ObjMaps::d.)
    out.transmission = refracts                  ? filter
                       : m.alpha_texname.empty() ? filter * (1.0f - m.dissolve)
                                                 : RGB(0.0f);
    out.ior = (m.ior > 0 && m.ior != 1.0f) ? m.ior : 1.5f;
    return Material{m.name, out};
}

ObjMap mapOf(const std::string& texname, const tinyobj::texture_option_t& o,
             const std::filesystem::path& dir, float factor = 1) {
    ObjMap m;
    if (texname.empty()) return m;
    m.file = dir / texname;
    m.scale = Vec2(o.scale[0], o.scale[1]);
    m.offset = Vec2(o.origin_offset[0], o.origin_offset[1]);
    m.clamp = o.clamp;
    m.factor = factor;
    return m;
}

ObjMaps mapsOf(const tinyobj::material_t& m, const std::filesystem::path& dir) {
    return {mapOf(m.diffuse_texname, m.diffuse_texopt, dir),
            mapOf(m.specular_texname, m.specular_texopt, dir),
            mapOf(m.specular_highlight_texname, m.specular_highlight_texopt, dir,
                  std::max(1.0f, float(m.shininess))),
            mapOf(m.alpha_texname, m.alpha_texopt, dir, m.dissolve),
            mapOf(m.bump_texname, m.bump_texopt, dir, m.bump_texopt.bump_multiplier),
            mapOf(m.normal_texname, m.normal_texopt, dir)};
}

void addWarnings(const std::string& text, const std::string& file,
                 std::vector<std::string>* warnings) {
    if (!warnings) return;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);)
        if (!line.empty()) warnings->push_back(file + ": " + line);
}

/// A vertex of the file: its position, normal and texture coordinate indices.
struct VertexKey {
    int position, normal, texcoord;
    bool operator==(const VertexKey&) const = default;
};
struct VertexKeyHash {
    size_t operator()(const VertexKey& k) const {
        uint64_t h = (uint64_t(uint32_t(k.position)) << 32) | uint32_t(k.normal);
        return std::hash<uint64_t>()(h ^ (uint64_t(uint32_t(k.texcoord)) * 0x9E3779B97F4A7C15ull));
    }
};

/// Builds one mesh from the faces of one material group, sharing a vertex only where the
/// position, normal and texture coordinate indices all agree.
struct MeshBuilder {
    TriangleMesh mesh;
    std::unordered_map<VertexKey, uint32_t, VertexKeyHash> vertexOf;
    bool allNormals = true;
    bool allTexcoords = true;
    std::vector<std::array<tinyobj::index_t, 3>> faces;
};

/// What tinyobjloader does not check: it reads a coordinate that is no number ("nan", "1.0x",
/// "inf") as 0 without a word. Every word after v, vn and vt must be a finite number, and
/// after v within the coordinate limit (scene/coordinate_limit.h). Returns
/// the MTL libraries the file names (for each mtllib line, the first of its names that exists
/// beside the file, as tinyobjloader looks them up).
std::vector<std::filesystem::path> checkObjText(std::string_view text, const std::string& name,
                                                const std::filesystem::path& dir) {
    std::vector<std::filesystem::path> libraries;
    int lineNumber = 0;
    for (size_t at = 0; at <= text.size();) {
        const size_t end = std::min(text.find('\n', at), text.size());
        const std::vector<std::string_view> w = words(text.substr(at, end - at));
        at = end + 1;
        ++lineNumber;
        if (w.empty()) continue;
        if (w[0] == "v" || w[0] == "vn" || w[0] == "vt") {
            for (size_t k = 1; k < w.size() && !w[k].starts_with('#'); ++k) {
                std::string_view number = w[k].starts_with('+') ? w[k].substr(1) : w[k];
                float v = 0;
                auto [ptr, ec] = std::from_chars(number.data(), number.data() + number.size(), v);
                const std::string what =
                    std::string(w[0]) + " coordinate '" + std::string(w[k]) + "'";
                if (ec != std::errc() || ptr != number.data() + number.size() || !std::isfinite(v))
                    throw Error(FileLoc{name, lineNumber, 0}, what + " is not a finite number");
                if (w[0] == "v" && !withinCoordinateLimit(v))
                    throw Error(FileLoc{name, lineNumber, 0}, beyondCoordinateLimit(what));
            }
        } else if (w[0] == "mtllib") {
            for (size_t k = 1; k < w.size(); ++k) {
                std::error_code ec;
                const std::filesystem::path library = dir / std::string(w[k]);
                if (std::filesystem::is_regular_file(library, ec)) {
                    libraries.push_back(library);
                    break;
                }
            }
        }
    }
    return libraries;
}

}  // namespace

ObjModel loadObj(const std::filesystem::path& file, std::vector<std::string>* warnings) {
    const std::string name = file.string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
        throw Error(FileLoc{name}, "cannot open OBJ file (no such file)");
    std::vector<std::filesystem::path> libraries =
        checkObjText(readFileBytes(file), name, file.parent_path());

    tinyobj::ObjReaderConfig config;
    config.triangulate = false;  // triangulated below, after the indices are validated
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(name, config)) {
        std::string err = reader.Error();
        while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
        throw Error(FileLoc{name}, "cannot parse OBJ file: " + err);
    }
    addWarnings(reader.Warning(), name, warnings);

    const tinyobj::attrib_t& attrib = reader.GetAttrib();
    const auto numPositions = static_cast<int>(attrib.vertices.size() / 3);
    const auto numNormals = static_cast<int>(attrib.normals.size() / 3);
    const auto numTexcoords = static_cast<int>(attrib.texcoords.size() / 2);

    // Group the fan-triangulated faces by material.
    const auto& mtls = reader.GetMaterials();
    std::map<int, MeshBuilder> groups;
    size_t skipped = 0;
    for (const tinyobj::shape_t& shape : reader.GetShapes()) {
        const tinyobj::mesh_t& m = shape.mesh;
        size_t offset = 0;
        for (size_t f = 0; f < m.num_face_vertices.size(); ++f) {
            const size_t n = m.num_face_vertices[f];
            const auto* idx = &m.indices[offset];
            offset += n;
            for (size_t i = 0; i < n; ++i) {
                const std::string face =
                    "face " + std::to_string(f + 1) +
                    (shape.name.empty() ? std::string() : " of '" + shape.name + "'");
                if (idx[i].vertex_index < 0 || idx[i].vertex_index >= numPositions)
                    throw Error(FileLoc{name}, face + " refers to vertex " +
                                                   std::to_string(idx[i].vertex_index + 1) +
                                                   ", but the file has " +
                                                   std::to_string(numPositions) + " vertices");
                if (idx[i].normal_index >= numNormals)
                    throw Error(FileLoc{name}, face + " refers to normal " +
                                                   std::to_string(idx[i].normal_index + 1) +
                                                   ", but the file has " +
                                                   std::to_string(numNormals) + " normals");
                if (idx[i].texcoord_index >= numTexcoords)
                    throw Error(FileLoc{name}, face + " refers to texture coordinate " +
                                                   std::to_string(idx[i].texcoord_index + 1) +
                                                   ", but the file has " +
                                                   std::to_string(numTexcoords) + " of them");
            }
            if (n < 3) {
                ++skipped;
                continue;
            }
            int mat = m.material_ids[f];
            if (mat < 0 || mat >= static_cast<int>(mtls.size())) mat = -1;
            MeshBuilder& g = groups[mat];
            for (size_t i = 1; i + 1 < n; ++i) g.faces.push_back({idx[0], idx[i], idx[i + 1]});
        }
    }
    if (skipped > 0 && warnings)
        warnings->push_back(name + ": " + std::to_string(skipped) +
                            " faces with fewer than 3 vertices skipped");

    ObjModel model;
    model.materialLibraries = std::move(libraries);
    for (auto& [mat, g] : groups) {
        for (const auto& tri : g.faces)
            for (const auto& v : tri) {
                g.allNormals = g.allNormals && v.normal_index >= 0;
                g.allTexcoords = g.allTexcoords && v.texcoord_index >= 0;
            }
        for (const auto& tri : g.faces) {
            std::array<uint32_t, 3> out;
            for (int k = 0; k < 3; ++k) {
                const int vi = tri[k].vertex_index, ni = g.allNormals ? tri[k].normal_index : 0,
                          ti = g.allTexcoords ? tri[k].texcoord_index : 0;
                auto [it, added] = g.vertexOf.try_emplace(
                    VertexKey{vi, ni, ti}, static_cast<uint32_t>(g.mesh.positions.size()));
                if (added) {
                    const tinyobj::real_t* p = &attrib.vertices[3 * static_cast<size_t>(vi)];
                    g.mesh.positions.push_back({p[0], p[1], p[2]});
                    if (g.allTexcoords) {
                        const tinyobj::real_t* t = &attrib.texcoords[2 * static_cast<size_t>(ti)];
                        g.mesh.uvs.push_back({t[0], t[1]});
                    }
                    if (g.allNormals) {
                        const tinyobj::real_t* nn = &attrib.normals[3 * static_cast<size_t>(ni)];
                        Vec3 normal{nn[0], nn[1], nn[2]};
                        // Of any scale: the square of 1e30 would overflow to a zero normal.
                        normal = normalizeAnyScale(normal);
                        if (!isFinite(normal) || lengthSquared(normal) == 0)
                            throw Error(FileLoc{name}, "normal " + std::to_string(ni + 1) +
                                                           " is zero or not finite");
                        g.mesh.normals.push_back(normal);
                    }
                }
                out[k] = it->second;
            }
            g.mesh.triangles.push_back(out);
        }
        if (!g.allNormals && warnings && !attrib.normals.empty())
            warnings->push_back(name + ": some faces have no normals: their group is flat-shaded");
        if (!g.allTexcoords && warnings && !attrib.texcoords.empty())
            warnings->push_back(name +
                                ": some faces have no texture coordinates: their group gets the "
                                "default ones");
        if (mat >= 0) {
            const tinyobj::material_t& src = mtls[mat];
            for (const auto& [map, texname] : {std::pair{"map_Ka", &src.ambient_texname},
                                               {"disp", &src.displacement_texname},
                                               {"refl", &src.reflection_texname},
                                               {"map_Pr", &src.roughness_texname},
                                               {"map_Pm", &src.metallic_texname},
                                               {"map_Ps", &src.sheen_texname},
                                               {"map_Ke", &src.emissive_texname}})
                if (!texname->empty() && warnings)
                    warnings->push_back(name + ": " + map + " of material '" + src.name +
                                        "' is ignored");
            g.mesh.material = static_cast<int>(model.materials.size());
            model.materials.push_back(toMaterial(src));
            model.emission.push_back(toRgb(src.emission));
            model.maps.push_back(mapsOf(src, file.parent_path()));
        }
        model.meshes.push_back(std::move(g.mesh));
    }
    if (model.meshes.empty()) throw Error(FileLoc{name}, "OBJ file has no triangles");
    return model;
}

}  // namespace pm
