// The JSON scene's "transform" on mesh shapes and its "objects" with "instance" shapes:
// transformed positions and normals against hand-computed values, the order of composition,
// mirroring that keeps the facing, transformed OBJ/PLY files and their emitters, and instances
// hit exactly where the same meshes written out transformed are. The error cases are in
// scene_json_test.cpp's BadScene list.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/sampling.h"
#include "io/scene_json.h"
#include "same_hit.h"
#include "scene/scene.h"
#include "scene/shading_point.h"

namespace pm {
namespace {

const std::filesystem::path kData = std::filesystem::path(PM_SOURCE_DIR) / "tests" / "data";

SceneDescription parse(const std::string& shapes, const std::string& objects = "",
                       std::vector<std::string>* warnings = nullptr) {
    const std::string text =
        R"({"camera": {"position": [0, 1, 9], "look_at": [0, 1, 0]},
  "materials": {"white": {"diffuse": [0.5, 0.5, 0.5]}, "red": {"diffuse": [0.7, 0.2, 0.2]}},)" +
        (objects.empty() ? "" : "\n\"objects\": " + objects + ",") + "\n\"shapes\": " + shapes +
        R"(,
  "lights": [{"type": "point", "position": [0, 5, 0], "power": [10, 10, 10]}]})";
    return parseScene(text, "t.json", kData, warnings);
}

/// The inline triangle (1,0,0), (0,1,0), (0,0,1) with normals +x, (1,1,0)/√2 and +z.
std::string triangle(const std::string& transform) {
    return R"([{"type": "mesh", "vertices": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
    "triangles": [[0, 1, 2]], "normals": [[1, 0, 0], [1, 1, 0], [0, 0, 1]],
    "material": "white", "transform": )" +
           transform + "}]";
}

TriangleMesh transformed(const std::string& transform) {
    SceneDescription d = parse(triangle(transform));
    EXPECT_EQ(d.meshes.size(), 1u);
    return d.meshes.at(0);
}

void expectNear(Vec3 a, Vec3 b, const char* what) {
    // Single-precision results of a few products of exact inputs: 1e-6 of values of size ~1.
    EXPECT_LT(length(a - b), 1e-6f) << what << ": (" << a.x << ", " << a.y << ", " << a.z
                                    << ") vs (" << b.x << ", " << b.y << ", " << b.z << ")";
}

Vec3 windingNormal(const TriangleMesh& m, size_t t) {
    const auto& tri = m.triangles[t];
    const Vec3 p0 = m.positions[tri[0]], p1 = m.positions[tri[1]], p2 = m.positions[tri[2]];
    return normalize(cross(p1 - p0, p2 - p0));
}

TEST(JsonTransform, TranslateMovesPointsNotNormals) {
    TriangleMesh m = transformed(R"({"translate": [1, 2, 3]})");
    expectNear(m.positions[0], {2, 2, 3}, "p0");
    expectNear(m.positions[1], {1, 3, 3}, "p1");
    expectNear(m.positions[2], {1, 2, 4}, "p2");
    expectNear(m.normals[1], normalize(Vec3(1, 1, 0)), "n1");
}

TEST(JsonTransform, NonUniformScaleCarriesNormalsByTheInverseTranspose) {
    TriangleMesh m = transformed(R"([{"scale": [2, 1, 1]}])");
    expectNear(m.positions[0], {2, 0, 0}, "p0");
    expectNear(m.positions[1], {0, 1, 0}, "p1");
    // diag(1/2, 1, 1) (1, 1, 0) = (0.5, 1, 0), renormalised: (1, 2, 0)/√5.
    expectNear(m.normals[1], Vec3(1, 2, 0) / std::sqrt(5.0f), "n1");
    expectNear(m.normals[0], {1, 0, 0}, "n0");
    // The shading normals stay perpendicular to the transformed surface where they were.
    TriangleMesh u = transformed(R"({"scale": 3})");
    expectNear(u.positions[2], {0, 0, 3}, "uniform p2");
    expectNear(u.normals[1], normalize(Vec3(1, 1, 0)), "uniform n1");
}

TEST(JsonTransform, RotateNinetyDegreesAboutZMapsXToY) {
    // Counter-clockwise looking down +z toward the origin (right-handed, as pbrt and Mitsuba).
    TriangleMesh m = transformed(R"({"rotate": {"axis": [0, 0, 5], "angle": 90}})");
    expectNear(m.positions[0], {0, 1, 0}, "+x -> +y");
    expectNear(m.positions[1], {-1, 0, 0}, "+y -> -x");
    expectNear(m.positions[2], {0, 0, 1}, "z stays");
    expectNear(m.normals[0], {0, 1, 0}, "n0");
    expectNear(m.normals[1], normalize(Vec3(-1, 1, 0)), "n1");
}

TEST(JsonTransform, MatrixIsReadRowByRow) {
    // (x, y, z) -> (z + 5, x, y - 1): the translation is the fourth column.
    TriangleMesh m =
        transformed(R"({"matrix": [0, 0, 1, 5,  1, 0, 0, 0,  0, 1, 0, -1,  0, 0, 0, 1]})");
    expectNear(m.positions[0], {5, 1, -1}, "p0");
    expectNear(m.positions[1], {5, 0, 0}, "p1");
    expectNear(m.positions[2], {6, 0, -1}, "p2");
    // A rotation: normals turn with the points.
    expectNear(m.normals[2], {1, 0, 0}, "n2");
    expectNear(m.normals[1], normalize(Vec3(0, 1, 1)), "n1");
}

TEST(JsonTransform, OperationsApplyInTheOrderWritten) {
    // Scale first, then translate: 2 · (1, 0, 0) + (1, 0, 0).
    expectNear(transformed(R"([{"scale": 2}, {"translate": [1, 0, 0]}])").positions[0], {3, 0, 0},
               "scale then translate");
    // Translate first, then scale: 2 · ((1, 0, 0) + (1, 0, 0)).
    expectNear(transformed(R"([{"translate": [1, 0, 0]}, {"scale": 2}])").positions[0], {4, 0, 0},
               "translate then scale");
    // Rotate +x to +y, then move along x: (1, 1, 0); the other way round (2, 0, 0) -> (0, 2, 0).
    expectNear(
        transformed(R"([{"rotate": {"axis": [0, 0, 1], "angle": 90}}, {"translate": [1, 0, 0]}])")
            .positions[0],
        {1, 1, 0}, "rotate then translate");
    expectNear(
        transformed(R"([{"translate": [1, 0, 0]}, {"rotate": {"axis": [0, 0, 1], "angle": 90}}])")
            .positions[0],
        {0, 2, 0}, "translate then rotate");
    // An empty list is the identity.
    expectNear(transformed("[]").positions[1], {0, 1, 0}, "identity");
}

TEST(JsonTransform, MirroredMeshFacesAsTheHandFlattenedCopy) {
    // Mirrored in x, the triangle (0,0,0), (1,0,0), (0,1,0) (wound toward +z) is, written out by
    // hand with the same facing, (0,0,0), (-1,0,0), (0,1,0) wound [0, 2, 1].
    const std::string mirrored = R"([{"type": "mesh", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
    "triangles": [[0, 1, 2]], "normals": [[0, 0, 1], [1, 0, 1], [0, 0, 1]], "material": "white",
    "emission": [1, 1, 1], "transform": {"scale": [-1, 1, 1]}}])";
    const std::string byHand = R"([{"type": "mesh", "vertices": [[0, 0, 0], [-1, 0, 0], [0, 1, 0]],
    "triangles": [[0, 2, 1]], "normals": [[0, 0, 1], [-1, 0, 1], [0, 0, 1]], "material": "white",
    "emission": [1, 1, 1]}])";
    SceneDescription a = parse(mirrored), b = parse(byHand);
    ASSERT_EQ(a.meshes.size(), 1u);
    const TriangleMesh &ma = a.meshes[0], &mb = b.meshes[0];
    expectNear(windingNormal(ma, 0), {0, 0, 1}, "winding normal");
    expectNear(windingNormal(ma, 0), windingNormal(mb, 0), "as by hand");
    for (size_t i = 0; i < 3; ++i) {
        const uint32_t va = ma.triangles[0][i], vb = mb.triangles[0][i];
        expectNear(ma.positions[va], mb.positions[vb], "corner");
        expectNear(ma.normals[va], mb.normals[vb], "shading normal");
    }
    // The one-sided emitter still emits toward +z.
    ASSERT_EQ(a.lights.size(), 2u);  // the emitter (read with the shapes), then the point light
    expectNear(a.lights[0].normal(), {0, 0, 1}, "emitter side");
    expectNear(a.lights[0].normal(), b.lights[0].normal(), "emitter as by hand");
}

TEST(JsonTransform, ObjAndPlyFilesArePlaced) {
    SceneDescription d = parse(R"([
    {"type": "obj", "file": "obj/quad_flat.obj", "material": "white", "transform": {"translate": [0, 0, -2]}},
    {"type": "ply", "file": "ply/quad_uv.ply", "material": "white",
     "transform": [{"scale": [1, 2, 1]}, {"rotate": {"axis": [1, 0, 0], "angle": -90}}]}])");
    ASSERT_EQ(d.meshes.size(), 2u);
    expectNear(d.meshes[0].positions[2], {1, 1, -2}, "obj v3");
    // quad_uv.ply's (0.5, 1.5, 0): scaled to (0.5, 3, 0), then -90° about x takes +y to -z.
    expectNear(d.meshes[1].positions[3], {0.5f, 0, -3}, "ply v4");
    EXPECT_EQ(d.meshes[1].uvs.size(), 5u);  // texture coordinates are kept as they are
}

TEST(JsonTransform, ObjKeEmitterIsBuiltFromThePlacedMesh) {
    // mtl_models.obj's unit quad with Ke (2, 3, 4), scaled by 2: area 4, Φ = π · 4 · L.
    SceneDescription d =
        parse(R"([{"type": "obj", "file": "obj/mtl_models.obj", "transform": {"scale": 2}}])");
    ASSERT_EQ(d.lights.size(), 2u);
    EXPECT_NEAR(d.lights[0].power().r, kPi * 4 * 2, 1e-4f);
    EXPECT_NEAR(d.lights[0].power().b, kPi * 4 * 4, 1e-4f);
}

// ---- Objects and instances -------------------------------------------------------------------

/// A closed tetrahedron with shading normals and the quad of an OBJ file, in their own space.
const std::string kThing = R"([
    {"type": "mesh", "vertices": [[0, 0, 0], [1, 0, 0], [0, 0, 1], [0, 1, 0]],
     "triangles": [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
     "normals": [[-1, -1, -1], [1, -0.2, -0.2], [-0.2, -0.2, 1], [-0.2, 1, -0.2]],
     "material": "red", "transform": {"translate": [0, 0.1, 0.3]}},
    {"type": "obj", "file": "obj/quad_flat.obj", "material": "white"}])";

/// Plain, mirrored, rotated and scaled, mirrored and rotated. Uniform scales only: under a
/// non-uniform one, shading normals interpolated in the object's space (Embree's instances) and
/// those interpolated after transforming each vertex's normal (the written-out copy) differ.
const std::vector<std::string> kPlacements = {
    R"({"translate": [-2.5, 0, 0]})",
    R"([{"scale": [-1, 1, 1]}, {"translate": [2.5, 0, 0]}])",
    R"([{"scale": 1.5}, {"rotate": {"axis": [0, 1, 0], "angle": 30}}, {"translate": [0, 0, 2]}])",
    R"([{"scale": [-0.6, 0.6, 0.6]}, {"rotate": {"axis": [1, 0, 1], "angle": 45}}, {"translate": [0, 0.2, -2]}])",
};

std::string instanced() {
    std::string s = "[";
    for (size_t i = 0; i < kPlacements.size(); ++i)
        s += std::string(i ? ", " : "") +
             R"({"type": "instance", "object": "thing", "transform": )" + kPlacements[i] + "}";
    return s + "]";
}

/// The same meshes written out, each with its placement after its own transform.
std::string flattened() {
    std::string s = "[";
    for (size_t i = 0; i < kPlacements.size(); ++i) {
        const std::string p = kPlacements[i][0] == '['
                                  ? kPlacements[i].substr(1, kPlacements[i].size() - 2)
                                  : kPlacements[i];
        s += std::string(i ? ", " : "") + R"(
    {"type": "mesh", "vertices": [[0, 0, 0], [1, 0, 0], [0, 0, 1], [0, 1, 0]],
     "triangles": [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
     "normals": [[-1, -1, -1], [1, -0.2, -0.2], [-0.2, -0.2, 1], [-0.2, 1, -0.2]],
     "material": "red", "transform": [{"translate": [0, 0.1, 0.3]}, )" +
             p + R"(]},
    {"type": "obj", "file": "obj/quad_flat.obj", "material": "white", "transform": )" +
             kPlacements[i] + "}";
    }
    return s + "]";
}

TEST(JsonInstances, AnObjectBecomesOnePrototypeAndItsInstances) {
    SceneDescription d = parse(instanced(), R"({"thing": )" + kThing + "}");
    ASSERT_EQ(d.prototypes.size(), 1u);
    EXPECT_EQ(d.prototypes[0].name, "thing");
    EXPECT_EQ(d.prototypes[0].meshes.size(), 2u);
    EXPECT_TRUE(d.meshes.empty());
    EXPECT_EQ(d.instances.size(), kPlacements.size());
    for (const Instance& i : d.instances) EXPECT_EQ(i.prototype, 0);
    // The first placement is a translation: the 3×4 matrix holds it exactly.
    Affine3 shift;
    shift.m[0][3] = -2.5f;
    EXPECT_EQ(d.instances[0].toWorld, shift);
    SceneDescription f = parse(flattened());
    EXPECT_TRUE(f.prototypes.empty());
    EXPECT_EQ(f.meshes.size(), 2 * kPlacements.size());
}

TEST(JsonInstances, UnusedObjectsWarnAndAddNothing) {
    std::vector<std::string> warnings;
    SceneDescription d = parse(triangle("[]"), R"({"thing": )" + kThing + "}", &warnings);
    EXPECT_TRUE(d.prototypes.empty());
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("t.json:3:22: object 'thing' is never instanced"), std::string::npos)
        << warnings[0];
}

TEST(JsonInstances, TheKeOfAnObjInsideAnObjectIsIgnoredWithAWarning) {
    std::vector<std::string> warnings;
    SceneDescription d =
        parse(R"([{"type": "instance", "object": "lamp"}])",
              R"({"lamp": [{"type": "obj", "file": "obj/mtl_models.obj"}]})", &warnings);
    EXPECT_EQ(d.lights.size(), 1u);  // the point light only
    ASSERT_EQ(d.prototypes.size(), 1u);
    for (const TriangleMesh& m : d.prototypes[0].meshes) EXPECT_EQ(m.emitter, -1);
    bool named = false;
    for (const std::string& w : warnings)
        named =
            named || w.find(
                         "objects.lamp[0] (obj): the Ke of 'obj/mtl_models.obj' inside "
                         "object 'lamp' is ignored (instances are no lights)") != std::string::npos;
    EXPECT_TRUE(named);
}

TEST(JsonInstances, HitsEqualThoseOfTheMeshesWrittenOutTransformed) {
    Scene a(parse(instanced(), R"({"thing": )" + kThing + "}")), b(parse(flattened()));
    EXPECT_EQ(a.instances().size(), kPlacements.size());
    // One scene is transformed by Embree per ray, the other per vertex when read: they agree
    // to float rounding (1e-3 of a scene ~5 units across, as instancing_test.cpp).
    Rng rng(7, 0);
    int hits = 0, behind = 0;
    for (int i = 0; i < 4000; ++i) {
        Vec3 o(rng.uniform() * 12 - 6, rng.uniform() * 5 - 1, rng.uniform() * 12 - 6);
        Vec3 target(rng.uniform() * 7 - 3.5f, rng.uniform() * 2 - 0.5f, rng.uniform() * 6 - 3);
        Ray r{o, normalize(target - o)};
        SurfaceHit ha, hb;
        const bool ia = a.intersect(r, ha), ib = b.intersect(r, hb);
        ASSERT_EQ(ia, ib) << "ray " << i;
        if (!ia) continue;
        ++hits;
        test::expectSameHit(a, ha, b, hb, "ray " + std::to_string(i));
        behind += dot(ha.ng, r.d) > 0;
    }
    EXPECT_GT(hits, 500);
    EXPECT_GT(behind, 50);  // both sides of the surfaces were met
}

}  // namespace
}  // namespace pm
