#include "io/pbrt/shapes.h"

#include <cmath>
#include <numbers>
#include <utility>

#include "core/error.h"
#include "io/ply_reader.h"
#include "scene/coordinate_limit.h"

namespace pm::pbrt {
namespace {

/// A shading normal through t, unit whatever the transform's scale; +z where a degenerate
/// transform flattens the mesh.
Vec3 worldNormal(const Transform& t, Vec3 n) {
    n = normalizeAnyScale(t.normal(n));
    return lengthSquared(n) > 0 ? n : Vec3(0, 0, 1);
}

/// Object-space mesh -> world, wound as pbrt orients the surface normal: toward the
/// shading normals where given, else the winding's, flipped by ReverseOrientation or by a
/// transform that swaps handedness (pbrt-v4 Triangle::InteractionFromIntersection).
TriangleMesh toWorld(TriangleMesh mesh, const Transform& t, bool reverse) {
    const bool swaps = t.det3() < 0;
    for (Vec3& p : mesh.positions) p = t.point(p);
    for (Vec3& n : mesh.normals) n = worldNormal(t, n);
    for (auto& tri : mesh.triangles) {
        const Vec3 &a = mesh.positions[tri[0]], &b = mesh.positions[tri[1]],
                   &c = mesh.positions[tri[2]];
        Vec3 n = cross(b - a, c - a);
        bool flip;
        if (!mesh.normals.empty()) {
            Vec3 ns = mesh.normals[tri[0]] + mesh.normals[tri[1]] + mesh.normals[tri[2]];
            flip = dot(n, ns) < 0;
        } else {
            // The winding normal of the world positions changes sign under a handedness swap;
            // pbrt flips it back, and flips it for ReverseOrientation.
            flip = reverse != swaps;
        }
        if (flip) mesh.swapWinding(size_t(&tri - mesh.triangles.data()));
    }
    return mesh;
}

/// Per-vertex texture coordinates: pbrt-v4's "point2 uv", or pbrt-v3's "float uv" / "st" as
/// pairs; empty if the shape has none. Throws unless there is one per vertex.
std::vector<std::array<float, 2>> texCoords(const ParameterDictionary& d, size_t nv) {
    const char* name = d.has("uv") ? "uv" : "st";
    const Parameter* p = d.find(name);
    if (!p) return {};
    std::vector<std::array<float, 2>> uvs;
    if (p->type == "float") {
        p->used = true;
        if (p->numbers.size() % 2 != 0)
            throw Error(p->loc, "\"" + std::string(name) + "\" must hold (u, v) pairs, got " +
                                    std::to_string(p->numbers.size()) + " values");
        for (size_t i = 0; i < p->numbers.size(); i += 2)
            uvs.push_back({float(p->numbers[i]), float(p->numbers[i + 1])});
    } else {
        uvs = d.getPoint2s(name);
    }
    if (uvs.size() != nv)
        throw Error(p->loc, "expected one \"" + std::string(name) + "\" per vertex (" +
                                std::to_string(nv) + "), got " + std::to_string(uvs.size()));
    for (const auto& uv : uvs)
        if (!std::isfinite(uv[0]) || !std::isfinite(uv[1]))
            throw Error(p->loc, "\"" + std::string(name) + "\" holds a non-finite value");
    return uvs;
}

std::vector<std::array<uint32_t, 3>> triangleIndices(const ParameterDictionary& d, size_t nv,
                                                     const FileLoc& loc, int perFace) {
    std::vector<int> idx = d.getInts("indices");
    if (idx.empty()) {
        if (nv == size_t(perFace)) {
            for (int i = 0; i < perFace; ++i) idx.push_back(i);
        } else {
            throw Error(
                loc, "\"indices\" is required (the mesh has " + std::to_string(nv) + " vertices)");
        }
    }
    const FileLoc& at = d.has("indices") ? d.find("indices")->loc : loc;
    if (idx.size() % perFace != 0)
        throw Error(at, "\"indices\" must hold a multiple of " + std::to_string(perFace) +
                            " values, got " + std::to_string(idx.size()));
    for (int i : idx)
        if (i < 0 || size_t(i) >= nv)
            throw Error(at, "\"indices\": vertex index " + std::to_string(i) +
                                " out of range (the mesh has " + std::to_string(nv) + " vertices)");
    std::vector<std::array<uint32_t, 3>> tris;
    for (size_t f = 0; f < idx.size(); f += perFace) {
        const auto v = [&](int k) { return uint32_t(idx[f + k]); };
        if (perFace == 3) {
            tris.push_back({v(0), v(1), v(2)});
        } else {
            // Bilinear patch p00 p10 p01 p11 -> (p00, p10, p11) and (p00, p11, p01): both wound
            // like the patch's normal dp/du × dp/dv.
            tris.push_back({v(0), v(1), v(3)});
            tris.push_back({v(0), v(3), v(2)});
        }
    }
    return tris;
}

/// A bilinear mesh without uvs: each patch gets its own four vertices with pbrt-v4's default
/// (0, 0), (1, 0), (0, 1), (1, 1) at p00, p10, p01, p11 (triangleIndices' two triangles per
/// patch, in order).
TriangleMesh unsharedPatches(TriangleMesh m) {
    TriangleMesh out;
    out.material = m.material;
    const std::array<std::array<float, 2>, 4> corner = {{{0, 0}, {1, 0}, {0, 1}, {1, 1}}};
    for (size_t f = 0; f + 1 < m.triangles.size(); f += 2) {
        // (p00, p10, p11) and (p00, p11, p01).
        const std::array<uint32_t, 4> v = {m.triangles[f][0], m.triangles[f][1],
                                           m.triangles[f + 1][2], m.triangles[f][2]};
        const auto base = uint32_t(out.positions.size());
        for (int k = 0; k < 4; ++k) {
            out.positions.push_back(m.positions[v[k]]);
            if (!m.normals.empty()) out.normals.push_back(m.normals[v[k]]);
            out.uvs.push_back(corner[k]);
        }
        out.triangles.push_back({base, base + 1, base + 3});
        out.triangles.push_back({base, base + 3, base + 2});
    }
    return out;
}

TriangleMesh meshFromParams(const ParameterDictionary& d, const FileLoc& loc, int perFace) {
    TriangleMesh m;
    m.positions = d.getPoint3s("P");
    if (m.positions.empty()) throw Error(loc, "\"point3 P\" is required");
    for (const Vec3& p : m.positions) {
        if (!isFinite(p)) throw Error(d.find("P")->loc, "\"P\" holds a non-finite value");
        if (!withinCoordinateLimit(p))
            throw Error(d.find("P")->loc,
                        "\"P\": " + beyondCoordinateLimit("a vertex at " + formatPoint(p)));
    }
    m.triangles = triangleIndices(d, m.positions.size(), loc, perFace);
    m.normals = d.getNormals("N");
    if (!m.normals.empty() && m.normals.size() != m.positions.size())
        throw Error(d.find("N")->loc, "expected one normal per vertex (" +
                                          std::to_string(m.positions.size()) + "), got " +
                                          std::to_string(m.normals.size()));
    m.uvs = texCoords(d, m.positions.size());
    if (perFace == 4 && m.uvs.empty()) m = unsharedPatches(std::move(m));
    // Tangents and face indices (Ptex) have nothing to drive.
    for (const char* p : {"S", "faceIndices"}) d.markUsed(p);
    return m;
}

TriangleMesh disk(float height, float radius, float inner) {
    // pbrt-v4 Disk: u = φ / 2π, v = (radius − r) / (radius − inner). The seam at φ = 2π has
    // its own vertices (u = 1), and a fan's centre one per triangle, at the u of its middle.
    TriangleMesh m;
    const int n = kDiskSegments;
    for (int i = 0; i <= n; ++i) {
        double phi = 2 * std::numbers::pi * i / n;
        float c = float(std::cos(phi)), s = float(std::sin(phi)), u = float(i) / n;
        if (i == n) c = 1, s = 0;  // the seam exactly where it began
        m.positions.push_back({radius * c, radius * s, height});
        m.uvs.push_back({u, 0});
        if (inner > 0) {
            m.positions.push_back({inner * c, inner * s, height});
            m.uvs.push_back({u, 1});
        }
    }
    if (inner > 0) {
        for (int i = 0; i < n; ++i) {
            uint32_t o0 = 2 * i, i0 = 2 * i + 1, o1 = 2 * (i + 1), i1 = o1 + 1;
            m.triangles.push_back({i0, o0, o1});
            m.triangles.push_back({i0, o1, i1});
        }
    } else {
        // A fan about the centre, wound counter-clockwise about +z: pbrt's disk normal.
        for (int i = 0; i < n; ++i) {
            uint32_t centre = uint32_t(m.positions.size());
            m.positions.push_back({0, 0, height});
            m.uvs.push_back({(i + 0.5f) / n, 1});
            m.triangles.push_back({centre, uint32_t(i), uint32_t(i + 1)});
        }
    }
    return m;
}

}  // namespace

double ShapeGeometry::area() const {
    double a = 0;
    for (const TriangleMesh& m : meshes)
        for (const auto& t : m.triangles)
            a += 0.5 * length(cross(m.positions[t[1]] - m.positions[t[0]],
                                    m.positions[t[2]] - m.positions[t[0]]));
    for (const Sphere& s : spheres) a += 4 * std::numbers::pi * double(s.radius) * s.radius;
    return a;
}

void transformMesh(TriangleMesh& mesh, const Transform& t) {
    for (Vec3& p : mesh.positions) p = t.point(p);
    for (Vec3& n : mesh.normals) n = worldNormal(t, n);
    if (t.det3() < 0)
        for (size_t i = 0; i < mesh.triangles.size(); ++i) mesh.swapWinding(i);
}

std::optional<ShapeGeometry> convertShape(const std::string& type, const ParameterDictionary& d,
                                          const Transform& objectToWorld, bool reverse,
                                          const FileLoc& loc, const PathResolver& resolve) {
    const Diagnostics& diag = d.diagnostics();
    ShapeGeometry g;
    if (type == "trianglemesh" || type == "bilinearmesh") {
        g.meshes.push_back(toWorld(meshFromParams(d, loc, type == "trianglemesh" ? 3 : 4),
                                   objectToWorld, reverse));
    } else if (type == "sphere") {
        float r = d.getFloat("radius", 1);
        if (!(r > 0)) throw Error(loc, "sphere radius must be > 0");
        float zmin = d.getFloat("zmin", -r), zmax = d.getFloat("zmax", r);
        float phimax = d.getFloat("phimax", 360);
        if (zmin > -r || zmax < r || phimax < 360) {
            diag.ignored(loc,
                         "partial sphere (zmin, zmax or phimax) is not supported: shape ignored");
            return std::nullopt;
        }
        Sphere s;
        s.center = objectToWorld.point({0, 0, 0});
        // The axes' lengths in double: a float's square overflows under a scale of 1e20.
        auto axis = [&](int c) {
            const auto& m = objectToWorld.m;
            return r * std::hypot(m[0][c], m[1][c], m[2][c]);
        };
        const double ax = axis(0), ay = axis(1), az = axis(2);
        s.radius = float((ax + ay + az) / 3);
        if (!(s.radius > 0) || !std::isfinite(s.radius) || !isFinite(s.center))
            throw Error(loc, "the transform makes the sphere degenerate");
        if (std::max({ax, ay, az}) > 1.0001f * std::min({ax, ay, az}))
            diag.approximated(loc,
                              "sphere under a non-uniform scale: rendered as a sphere of the "
                              "mean radius " +
                                  std::to_string(s.radius));
        // Its axes for the texture coordinates, made orthonormal; left-handed if t mirrors.
        const Vec3 z = normalize(objectToWorld.vector({0, 0, 1}));
        Vec3 x = objectToWorld.vector({1, 0, 0});
        x = normalize(x - z * dot(x, z));
        const Vec3 y = cross(z, x) * (objectToWorld.det3() < 0 ? -1.0f : 1.0f);
        if (isFinite(x) && isFinite(y) && isFinite(z)) s.axes = {x, y, z};
        g.spheres.push_back(s);
    } else if (type == "disk") {
        float height = d.getFloat("height", 0), radius = d.getFloat("radius", 1),
              inner = d.getFloat("innerradius", 0), phimax = d.getFloat("phimax", 360);
        if (!(radius > 0) || inner < 0 || inner >= radius)
            throw Error(loc, "disk needs radius > innerradius >= 0");
        if (phimax < 360) {
            diag.ignored(loc, "partial disk (phimax < 360) is not supported: shape ignored");
            return std::nullopt;
        }
        g.meshes.push_back(toWorld(disk(height, radius, inner), objectToWorld, reverse));
    } else if (type == "plymesh") {
        std::string file = d.getString("filename", "");
        if (file.empty()) throw Error(loc, "plymesh needs \"string filename\"");
        TriangleMesh mesh;
        try {
            mesh = readPly(resolve(file));
        } catch (const Error& e) {
            throw Error(d.find("filename")->loc, e.what());
        }
        g.meshes.push_back(toWorld(std::move(mesh), objectToWorld, reverse));
    } else {
        diag.ignored(loc, "shape \"" + type + "\" is not supported: shape ignored");
        d.markAllUsed();
        return std::nullopt;
    }
    return g;
}

}  // namespace pm::pbrt
