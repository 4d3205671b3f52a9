#include "io/obj_loader.h"

#include <gtest/gtest.h>

#include <map>
#include <utility>

#include "core/error.h"
#include "expect_error.h"
#include "temp_dir.h"

namespace pm {
namespace {

const std::filesystem::path kData = std::filesystem::path(PM_SOURCE_DIR) / "tests" / "data";

using test::expectError;

TEST(ObjLoader, PolygonWithoutNormalsIsFanTriangulatedAndFlat) {
    ObjModel m = loadObj(kData / "obj" / "quad_flat.obj", nullptr);
    ASSERT_EQ(m.meshes.size(), 1u);
    const TriangleMesh& mesh = m.meshes[0];
    EXPECT_EQ(mesh.positions.size(), 4u);
    ASSERT_EQ(mesh.triangles.size(), 2u);
    EXPECT_TRUE(mesh.normals.empty());
    EXPECT_EQ(mesh.material, -1);
    EXPECT_TRUE(m.materials.empty());
    // The fan keeps the polygon's winding: both triangles face +z.
    for (const auto& t : mesh.triangles) {
        Vec3 n = cross(mesh.positions[t[1]] - mesh.positions[t[0]],
                       mesh.positions[t[2]] - mesh.positions[t[0]]);
        EXPECT_GT(n.z, 0);
    }
}

TEST(ObjLoader, NormalsOfAnyScaleAreUnit) {
    // Their squares overflow or underflow a float: normalize() alone gave 0 or NaN.
    const std::filesystem::path dir = test::freshTestDirectory("pm-obj");
    test::writeFile(dir / "n.obj",
                    "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1e30\nvn 0 0 1e-30\nf 1//1 2//2 3//1\n");
    const ObjModel m = loadObj(dir / "n.obj", nullptr);
    std::filesystem::remove_all(dir);
    ASSERT_EQ(m.meshes.size(), 1u);
    ASSERT_EQ(m.meshes[0].normals.size(), 3u);
    for (Vec3 n : m.meshes[0].normals) EXPECT_EQ(n, Vec3(0, 0, 1));
}

TEST(ObjLoader, NormalsAreUnitAndSplitVerticesWhereTheyDiffer) {
    ObjModel m = loadObj(kData / "obj" / "tri_normals.obj", nullptr);
    ASSERT_EQ(m.meshes.size(), 1u);
    const TriangleMesh& mesh = m.meshes[0];
    EXPECT_EQ(mesh.triangles.size(), 2u);
    ASSERT_EQ(mesh.positions.size(), 5u);  // vertex 3 appears with two different normals
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    int tilted = 0;
    for (Vec3 n : mesh.normals) {
        EXPECT_NEAR(length(n), 1.0f, 1e-6f);
        if (std::abs(n.y - std::sqrt(0.5f)) < 1e-6f) ++tilted;
    }
    EXPECT_EQ(tilted, 1);
}

TEST(ObjLoader, MtlMaterialsMapToJensenCoefficients) {
    ObjModel m = loadObj(kData / "obj" / "two_materials.obj", nullptr);
    ASSERT_EQ(m.meshes.size(), 2u);
    ASSERT_EQ(m.materials.size(), 2u);
    std::map<std::string, std::pair<const Material*, const TriangleMesh*>> byName;
    for (const TriangleMesh& mesh : m.meshes) {
        ASSERT_GE(mesh.material, 0);
        byName[m.materials[mesh.material].name] = {&m.materials[mesh.material], &mesh};
    }
    const JensenModel& red = std::get<JensenModel>(byName.at("red").first->model);
    EXPECT_EQ(byName.at("red").second->triangles.size(), 2u);
    EXPECT_EQ(red.diffuse.value, RGB(0.6f, 0.1f, 0.1f));
    EXPECT_EQ(red.specular.value, RGB(0.2f, 0.2f, 0.2f));
    EXPECT_TRUE(red.transmission.value.isBlack());  // opaque (d = 1) despite no Tf
    const JensenModel& glass = std::get<JensenModel>(byName.at("glass").first->model);
    EXPECT_EQ(byName.at("glass").second->triangles.size(), 1u);
    // (1 - d) · Tf with d = 0.1, Tf = (1, 0.5, 1).
    EXPECT_NEAR(glass.transmission.value.r, 0.9f, 1e-6f);
    EXPECT_NEAR(glass.transmission.value.g, 0.45f, 1e-6f);
    EXPECT_NEAR(glass.transmission.value.b, 0.9f, 1e-6f);
    EXPECT_FLOAT_EQ(glass.ior, 1.33f);
}

TEST(ObjLoader, ShippedBunnyIsClosedAndWoundOutward) {
    ObjModel m = loadObj(std::filesystem::path(PM_SOURCE_DIR) / "scenes/meshes/bunny.obj", nullptr);
    ASSERT_EQ(m.meshes.size(), 1u);
    const TriangleMesh& mesh = m.meshes[0];
    EXPECT_EQ(mesh.triangles.size(), 320u);
    EXPECT_EQ(mesh.normals.size(), mesh.positions.size());
    // Closed: every undirected edge is shared by exactly two triangles, once in each direction.
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    float volume = 0;  // signed volume by the divergence theorem: > 0 if wound outward
    for (const auto& t : mesh.triangles) {
        for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
        volume +=
            dot(mesh.positions[t[0]], cross(mesh.positions[t[1]], mesh.positions[t[2]])) / 6.0f;
    }
    for (const auto& [e, count] : edges) {
        EXPECT_EQ(count, 1);
        EXPECT_EQ(edges.count({e.second, e.first}), 1u);
    }
    EXPECT_GT(volume, 0.0f);
}

TEST(ObjLoader, MissingFileIsAnErrorNamingIt) {
    expectError([] { loadObj(kData / "obj" / "nope.obj", nullptr); },
                {"nope.obj", "cannot open OBJ file"});
}

TEST(ObjLoader, OutOfRangeIndexIsAnError) {
    expectError([] { loadObj(kData / "obj" / "bad_index.obj", nullptr); },
                {"bad_index.obj", "vertex 9", "3 vertices"});
}

TEST(ObjLoader, UnparsableFaceIsAnError) {
    expectError([] { loadObj(kData / "obj" / "zero_index.obj", nullptr); },
                {"zero_index.obj", "cannot parse OBJ file"});
}

TEST(ObjLoader, FileWithoutTrianglesIsAnError) {
    expectError([] { loadObj(kData / "obj" / "no_faces.obj", nullptr); },
                {"no_faces.obj", "no triangles"});
}

TEST(ObjLoader, MissingMtlIsAWarningAndFacesHaveNoMaterial) {
    std::vector<std::string> warnings;
    ObjModel m = loadObj(kData / "obj" / "missing_mtl.obj", &warnings);
    ASSERT_EQ(m.meshes.size(), 1u);
    EXPECT_EQ(m.meshes[0].material, -1);
    ASSERT_FALSE(warnings.empty());
    EXPECT_NE(warnings[0].find("missing_mtl.obj"), std::string::npos);
}

TEST(ObjLoader, IlluminationModelsChooseTheLobes) {
    ObjModel m = loadObj(kData / "obj" / "mtl_models.obj", nullptr);
    std::map<std::string, size_t> byName;
    for (size_t i = 0; i < m.materials.size(); ++i) byName[m.materials[i].name] = i;
    ASSERT_EQ(m.emission.size(), m.materials.size());
    const JensenModel& phong = std::get<JensenModel>(
        m.materials[byName.at("phong")].model);  // illum 2: Ks is the highlight
    EXPECT_EQ(phong.glossy.value, RGB(0.3f));
    EXPECT_FLOAT_EQ(phong.exponent.value, 40.0f);
    EXPECT_TRUE(phong.specular.value.isBlack());
    const JensenModel& glass =
        std::get<JensenModel>(m.materials[byName.at("glass")].model);  // illum 7: Tf and Ni
    EXPECT_EQ(glass.transmission.value, RGB(0.9f, 0.8f, 0.7f));
    EXPECT_FLOAT_EQ(glass.ior, 1.45f);
    const JensenModel& matte =
        std::get<JensenModel>(m.materials[byName.at("matte")].model);  // illum 1: no Ks at all
    EXPECT_TRUE(matte.specular.value.isBlack());
    EXPECT_TRUE(matte.glossy.value.isBlack());
    EXPECT_EQ(m.emission[byName.at("lamp")], RGB(2, 3, 4));
    EXPECT_TRUE(m.emission[byName.at("matte")].isBlack());
}

}  // namespace
}  // namespace pm
