#include "io/scene_json.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/sampling.h"
#include "default_scene.h"
#include "io/json_locations.h"
#include "io/pbrt/spectrum.h"
#include "test_scenes.h"

namespace pm {
namespace {

const std::filesystem::path kData = std::filesystem::path(PM_SOURCE_DIR) / "tests" / "data";

// ---- JsonLocations ---------------------------------------------------------------------------

TEST(JsonLocations, IndexesValuesAndKeysByPointer) {
    const std::string text =
        "{\n"
        "  \"a\": [1, {\"b\": true}],\n"
        "  \"c/d\": {\"e~f\": \"x\\\"y\"},\n"
        "  \"\\u0067\": null\n"
        "}";
    JsonLocations loc(text);
    auto eq = [](TextPosition p, int line, int column) {
        return p.line == line && p.column == column;
    };
    EXPECT_TRUE(eq(loc.value(""), 1, 1));
    EXPECT_TRUE(eq(loc.key("/a"), 2, 3));
    EXPECT_TRUE(eq(loc.value("/a"), 2, 8));
    EXPECT_TRUE(eq(loc.value("/a/0"), 2, 9));
    EXPECT_TRUE(eq(loc.value("/a/1"), 2, 12));
    EXPECT_TRUE(eq(loc.key("/a/1/b"), 2, 13));
    EXPECT_TRUE(eq(loc.value("/a/1/b"), 2, 18));
    EXPECT_TRUE(eq(loc.value("/c~1d/e~0f"), 3, 18));  // RFC 6901 escapes in the pointer
    EXPECT_TRUE(eq(loc.value("/g"), 4, 13));          // key written as "\u0067"
    EXPECT_TRUE(eq(loc.value("/nope"), 0, 0));
}

TEST(JsonLocations, ColumnsCountUtf8Characters) {
    const std::string text = "{\"\xC3\xA9t\xC3\xA9\": 5}";  // {"été": 5}
    JsonLocations loc(text);
    EXPECT_EQ(loc.value("/\xC3\xA9t\xC3\xA9").column, 9);
}

// ---- The issue's example ---------------------------------------------------------------------

TEST(SceneJson, IssueExampleLoadsUnchanged) {
    std::vector<std::string> warnings;
    SceneDescription d =
        loadScene(std::filesystem::path(PM_SOURCE_DIR) / "scenes" / "example.json", &warnings);
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    EXPECT_EQ(d.camera.position, Vec3(0, 1, 3.5f));
    EXPECT_EQ(d.camera.lookAt, Vec3(0, 1, 0));
    EXPECT_FLOAT_EQ(d.camera.fovDeg, 40);
    EXPECT_EQ(d.camera.width, 512);
    EXPECT_EQ(d.render.photons, 200000);
    EXPECT_EQ(d.render.causticPhotons, 100000);
    EXPECT_EQ(d.render.k, 100);
    EXPECT_FLOAT_EQ(d.render.maxRadius, 0.1f);
    EXPECT_EQ(d.render.spp, 4);
    EXPECT_EQ(d.render.gatherRays, 64);

    ASSERT_EQ(d.materials.size(), 3u);
    EXPECT_EQ(d.materials[0].name, "white");
    EXPECT_EQ(test::jensen(d.materials[0]).diffuse.value, RGB(0.75f));
    EXPECT_TRUE(test::jensen(d.materials[0]).specular.value.isBlack());
    EXPECT_EQ(test::jensen(d.materials[1]).specular.value, RGB(0.95f));
    EXPECT_EQ(test::jensen(d.materials[2]).transmission.value, RGB(1.0f));
    EXPECT_FLOAT_EQ(test::jensen(d.materials[2]).ior, 1.5f);

    // quad + inline mesh + the bunny; the area light's quad is added by Scene, not here.
    ASSERT_EQ(d.meshes.size(), 3u);
    EXPECT_EQ(d.meshes[0].triangles.size(), 2u);
    EXPECT_EQ(d.meshes[1].triangles.size(), 1u);
    EXPECT_EQ(d.meshes[2].triangles.size(), 320u);
    for (const TriangleMesh& m : d.meshes) EXPECT_EQ(m.material, 0);
    ASSERT_EQ(d.spheres.size(), 1u);
    EXPECT_FLOAT_EQ(d.spheres[0].radius, 0.3f);
    EXPECT_EQ(d.spheres[0].material, 1);

    ASSERT_EQ(d.lights.size(), 4u);
    EXPECT_EQ(d.lights[0].type(), LightType::Point);
    EXPECT_EQ(d.lights[0].power(), RGB(50.0f));
    EXPECT_EQ(d.lights[1].type(), LightType::Spot);
    EXPECT_EQ(d.lights[1].power(), RGB(50.0f));
    EXPECT_NEAR(d.lights[1].cosHalfAngle(), std::cos(30 * kPi / 180), 1e-6f);
    EXPECT_EQ(d.lights[2].type(), LightType::Area);
    EXPECT_EQ(d.lights[2].power(), RGB(30.0f));
    EXPECT_FLOAT_EQ(d.lights[2].area(), 0.25f);
    EXPECT_EQ(d.lights[2].normal(), Vec3(0, -1, 0));  // edge1 × edge2 points down
    EXPECT_EQ(d.lights[3].type(), LightType::Directional);
    EXPECT_EQ(d.lights[3].direction(), Vec3(0, -1, 0));
    EXPECT_NE(d.source.find("example.json"), std::string::npos);
}

TEST(SceneJson, DefaultSceneParsesWithoutWarnings) {
    std::vector<std::string> warnings;
    SceneDescription d = parseScene(kDefaultSceneJson, "<built-in>", ".", &warnings);
    EXPECT_TRUE(warnings.empty());
    EXPECT_EQ(d.source, "<built-in>");
    EXPECT_EQ(d.meshes.size(), 5u);
    EXPECT_EQ(d.spheres.size(), 2u);
    EXPECT_EQ(d.lights.size(), 1u);
}

// A valid scene assembled from parts, one part per line (line 2 camera ... line 6 lights).
struct Parts {
    std::string camera = R"({"position": [0, 1, 3], "look_at": [0, 1, 0]})";
    std::string render = "{}";
    std::string materials = R"({"white": {"diffuse": [0.5, 0.5, 0.5]}})";
    std::string shapes =
        R"([{"type": "sphere", "center": [0, 1, 0], "radius": 0.5, "material": "white"}])";
    std::string lights = R"([{"type": "point", "position": [0, 2, 0], "power": [10, 10, 10]}])";
    std::string media;  ///< the top-level "media" when not empty

    std::string text() const {
        return "{\n" + (media.empty() ? "" : "\"media\": " + media + ",\n") +
               "\"camera\": " + camera + ",\n\"render\": " + render +
               ",\n\"materials\": " + materials + ",\n\"shapes\": " + shapes +
               ",\n\"lights\": " + lights + "\n}\n";
    }
};

SceneDescription parse(const std::string& text, std::vector<std::string>* warnings = nullptr) {
    return parseScene(text, "bad.json", kData, warnings);
}

/// "bad.json:line:col" of `text[offset]`.
std::string placeOf(const std::string& text, size_t offset) {
    int line = 1, col = 1;
    for (size_t i = 0; i < offset; ++i) {
        if (text[i] == '\n') {
            ++line;
            col = 1;
        } else {
            ++col;
        }
    }
    return "bad.json:" + std::to_string(line) + ":" + std::to_string(col) + ": ";
}

TEST(SceneJson, GatherRaysByDefaultKeepAPixelAt512) {
    // Unset, 64 per hit up to 8 spp and 512 / spp above it (at least 1); given, as given.
    auto perHit = [](const std::string& render) {
        Parts p;
        p.render = render;
        return parse(p.text()).render.gatherRaysPerHit();
    };
    EXPECT_EQ(perHit("{}"), 64);  // spp 4
    EXPECT_EQ(perHit(R"({"spp": 8})"), 64);
    EXPECT_EQ(perHit(R"({"spp": 64})"), 8);
    EXPECT_EQ(perHit(R"({"spp": 100})"), 5);
    EXPECT_EQ(perHit(R"({"spp": 4096})"), 1);
    EXPECT_EQ(perHit(R"({"spp": 64, "gather_rays": 64})"), 64);
    EXPECT_EQ(perHit(R"({"spp": 1, "gather_rays": 200})"), 200);
}

TEST(SceneJson, RenderBlockReadsEverySetting) {
    Parts p;
    p.render = R"({"photons": 5, "caustic_photons": 0, "k": 7, "max_radius": 0.25, "spp": 2,
        "gather_rays": 0, "mode": "photons", "projection_maps": false, "max_depth": 9,
        "seed": 1234567890123, "exposure": -1.5, "projection_resolution": 32,
        "caustic_filter": "gaussian", "caustic_k": 11, "caustic_max_radius": 0.05,
        "disc_coverage": false, "filter": {"type": "mitchell", "radius": [1, 2], "B": 0.2}})";
    p.camera = R"({"position": [0, 1, 3], "look_at": [0, 1, 0], "up": [0, 0, 1], "fov": 30,
        "width": 64, "height": 2e1})";
    p.camera = R"({"position": [1, 1, 3], "look_at": [0, 1, 0], "up": [0, 1, 0], "fov": 30,
        "width": 64, "height": 2e1})";
    SceneDescription d = parse(p.text());
    EXPECT_EQ(d.render.photons, 5);
    EXPECT_EQ(d.render.causticPhotons, 0);
    EXPECT_EQ(d.render.k, 7);
    EXPECT_FLOAT_EQ(d.render.maxRadius, 0.25f);
    EXPECT_EQ(d.render.spp, 2);
    EXPECT_EQ(d.render.gatherRays, 0);
    EXPECT_EQ(d.render.mode, RenderMode::Photons);
    EXPECT_FALSE(d.render.projectionMaps);
    EXPECT_EQ(d.render.maxDepth, 9);
    EXPECT_EQ(d.render.seed, 1234567890123u);
    EXPECT_FLOAT_EQ(d.render.exposure, -1.5f);
    EXPECT_EQ(d.render.projectionResolution, 32);
    EXPECT_EQ(d.render.causticFilter, EstimateFilter::Gaussian);
    EXPECT_EQ(d.render.causticK, 11);
    EXPECT_FLOAT_EQ(d.render.causticMaxRadius.value(), 0.05f);
    EXPECT_FALSE(d.render.discCoverage);
    EXPECT_EQ(d.render.filter.type, PixelFilterType::Mitchell);
    EXPECT_EQ(d.render.filter.radius, Vec2(1, 2));
    EXPECT_FLOAT_EQ(d.render.filter.b, 0.2f);
    EXPECT_FLOAT_EQ(d.render.filter.c, 1 / 3.0f);
    EXPECT_EQ(d.camera.width, 64);
    EXPECT_EQ(d.camera.height, 20);  // an integral float is an integer
    EXPECT_FLOAT_EQ(d.camera.fovDeg, 30);
}

TEST(SceneJson, DefaultsApplyWhenOptionalKeysAreAbsent) {
    SceneDescription d = parse(Parts{}.text());
    const RenderSettings defaults;
    EXPECT_EQ(d.render.photons, defaults.photons);
    EXPECT_EQ(d.render.k, defaults.k);
    EXPECT_EQ(d.render.mode, defaults.mode);
    EXPECT_TRUE(d.render.discCoverage);
    EXPECT_EQ(d.render.filter, PixelFilterDesc::defaults(PixelFilterType::Box));
    EXPECT_EQ(d.camera.up, Vec3(0, 1, 0));
    EXPECT_FLOAT_EQ(d.camera.fovDeg, CameraDesc{}.fovDeg);
    EXPECT_EQ(d.camera.width, CameraDesc{}.width);
}

TEST(SceneJson, PbrtMaterialTypesTakePbrtsParameterNames) {
    Parts p;
    p.materials = R"({"white": {"diffuse": [0.5, 0.5, 0.5]},
        "matte": {"type": "diffuse", "reflectance": 0.3},
        "gold": {"type": "conductor", "eta": "metal-Au-eta", "k": "metal-Au-k", "uroughness": 0.1, "vroughness": 0.3},
        "tinted": {"type": "conductor", "reflectance": [0.9, 0.6, 0.3], "roughness": 0.2, "remaproughness": false},
        "copper": {"type": "conductor"},
        "frosted": {"type": "dielectric", "eta": "glass-BK7", "roughness": 0.05},
        "sheet": {"type": "thindielectric", "eta": 1.33},
        "leaf": {"type": "diffusetransmission", "transmittance": [0.5, 0.4, 0.3], "scale": 2},
        "blend": {"type": "mix", "materials": ["matte", "gold"], "amount": 0.25},
        "plastic": {"type": "coateddiffuse", "reflectance": [0.7, 0.3, 0.1], "roughness": 0.05, "thickness": 0.1, "albedo": 0.5, "g": 0.2, "maxdepth": 20, "nsamples": 2},
        "lacquer": {"type": "coatedconductor", "interface.eta": 1.4, "interface.roughness": 0, "conductor.eta": "metal-Au-eta", "conductor.k": "metal-Au-k", "conductor.uroughness": 0.1, "conductor.vroughness": 0.2}})";
    std::vector<std::string> warnings;
    SceneDescription d = parse(p.text(), &warnings);
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    ASSERT_EQ(d.materials.size(), 11u);
    EXPECT_EQ(test::jensen(d.materials[1]).diffuse, RGB(0.3f));
    const auto& gold = std::get<ConductorModel>(d.materials[2].model);
    EXPECT_EQ(gold.eta.value, *pbrt::namedSpectrumRgb("metal-Au-eta"));
    EXPECT_EQ(gold.k.value, *pbrt::namedSpectrumRgb("metal-Au-k"));
    EXPECT_EQ(gold.roughness.u.value, 0.1f);
    EXPECT_EQ(gold.roughness.v.value, 0.3f);
    EXPECT_TRUE(gold.roughness.remap);
    EXPECT_TRUE(d.materials[2].anisotropic());
    const auto& tinted = std::get<ConductorModel>(d.materials[3].model);
    ASSERT_TRUE(tinted.reflectance);
    EXPECT_EQ(tinted.reflectance->value, RGB(0.9f, 0.6f, 0.3f));
    EXPECT_FALSE(tinted.roughness.remap);
    EXPECT_FALSE(d.materials[3].anisotropic());
    // pbrt-v4's default conductor is copper, smooth.
    const auto& copper = std::get<ConductorModel>(d.materials[4].model);
    EXPECT_EQ(copper.eta.value, *pbrt::namedSpectrumRgb("metal-Cu-eta"));
    EXPECT_EQ(copper.roughness.u.value, 0.0f);
    EXPECT_TRUE(d.materials[4].mayBeSpecular(d.materials));
    EXPECT_NEAR(std::get<DielectricModel>(d.materials[5].model).eta, 1.5185f, 1e-4f);
    EXPECT_EQ(std::get<ThinDielectricModel>(d.materials[6].model).eta, 1.33f);
    const auto& leaf = std::get<DiffuseTransmissionModel>(d.materials[7].model);
    EXPECT_EQ(leaf.reflectance.value, RGB(0.25f));  // pbrt's default
    EXPECT_EQ(leaf.transmittance.value, RGB(0.5f, 0.4f, 0.3f));
    EXPECT_EQ(leaf.scale, 2.0f);
    const auto& blend = std::get<MixModel>(d.materials[8].model);
    EXPECT_EQ(blend.materials[0], 1);
    EXPECT_EQ(blend.materials[1], 2);
    EXPECT_EQ(blend.amount.value, 0.25f);
    const auto& plastic = std::get<CoatedDiffuseModel>(d.materials[9].model);
    EXPECT_EQ(plastic.reflectance.value, RGB(0.7f, 0.3f, 0.1f));
    EXPECT_EQ(plastic.coat.eta, 1.5f);  // pbrt's default
    EXPECT_EQ(plastic.coat.roughness.u.value, 0.05f);
    EXPECT_EQ(plastic.coat.thickness.value, 0.1f);
    EXPECT_EQ(plastic.coat.albedo.value, RGB(0.5f));
    EXPECT_EQ(plastic.coat.g.value, 0.2f);
    EXPECT_EQ(plastic.coat.maxDepth, 20);
    EXPECT_EQ(plastic.coat.nSamples, 2);
    const auto& lacquer = std::get<CoatedConductorModel>(d.materials[10].model);
    EXPECT_EQ(lacquer.coat.eta, 1.4f);
    EXPECT_EQ(lacquer.coat.thickness.value, 0.01f);  // pbrt's default
    EXPECT_EQ(lacquer.coat.maxDepth, 10);
    EXPECT_EQ(lacquer.conductor.eta.value, *pbrt::namedSpectrumRgb("metal-Au-eta"));
    EXPECT_EQ(lacquer.conductor.roughness.v.value, 0.2f);
    EXPECT_TRUE(d.materials[10].anisotropic());
    EXPECT_TRUE(d.materials[10].mayBeSpecular(d.materials));  // the smooth coat's reflection
}

TEST(SceneJson, AreaLightPowerFromRadianceIsPiAL) {
    Parts p;
    p.lights = R"([{"type": "area", "corner": [0, 2, 0], "edge1": [0, 0, 0.5], "edge2": [0.4, 0, 0],
        "radiance": [1, 2, 3]}])";
    SceneDescription d = parse(p.text());
    ASSERT_EQ(d.lights.size(), 1u);
    const float a = 0.5f * 0.4f;
    EXPECT_NEAR(d.lights[0].power().r, kPi * a * 1, 1e-5f);
    EXPECT_NEAR(d.lights[0].power().g, kPi * a * 2, 1e-5f);
    EXPECT_NEAR(d.lights[0].power().b, kPi * a * 3, 1e-5f);
    EXPECT_EQ(d.lights[0].normal(), Vec3(0, 1, 0));
}

TEST(SceneJson, InlineMeshKeepsNormalizedNormals) {
    Parts p;
    p.shapes = R"([{"type": "mesh", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
        "triangles": [[0, 1, 2]], "normals": [[0, 0, 2], [0, 0, 1], [0, 3, 4]], "material": "white"}])";
    SceneDescription d = parse(p.text());
    ASSERT_EQ(d.meshes.size(), 1u);
    ASSERT_EQ(d.meshes[0].normals.size(), 3u);
    EXPECT_EQ(d.meshes[0].normals[0], Vec3(0, 0, 1));
    EXPECT_NEAR(d.meshes[0].normals[2].y, 0.6f, 1e-6f);
}

TEST(SceneJson, DirectionsOfAnyScaleAreUnitVectors) {
    // Their squares overflow or underflow a float: normalize() alone gave 0 (an abort in
    // Embree for a light's direction) or "must not be zero".
    Parts p;
    p.camera = R"({"position": [0, 1, 3], "look_at": [0, 1, 0], "up": [0, 1e30, 0]})";
    p.shapes = R"([{"type": "mesh", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
        "triangles": [[0, 1, 2]], "normals": [[0, 0, 1e30], [0, 0, 1e-30], [0, 0, 1]],
        "material": "white"}])";
    p.lights = R"([{"type": "directional", "direction": [0, -1e30, 0], "irradiance": [1, 1, 1]},
        {"type": "spot", "position": [0, 2, 0], "direction": [0, -1e-30, 0], "angle": 30,
         "power": [1, 1, 1]}])";
    SceneDescription d = parse(p.text());
    EXPECT_EQ(d.lights.at(0).direction(), Vec3(0, -1, 0));
    EXPECT_EQ(d.lights.at(1).direction(), Vec3(0, -1, 0));
    for (Vec3 n : d.meshes.at(0).normals) EXPECT_EQ(n, Vec3(0, 0, 1));
    const Ray r = Camera(d.camera).generateRay(1, 1);
    EXPECT_TRUE(isFinite(r.d) && std::abs(length(r.d) - 1) < 1e-6f) << r.d.x << " " << r.d.y;
}

TEST(SceneJson, CoordinatesAtTheLimitAreTaken) {
    Parts p;
    p.camera = R"({"position": [0, 1, 1e17], "look_at": [0, 1, -1e17], "lens_radius": 1e17})";
    p.shapes = R"([{"type": "sphere", "center": [0, 5e16, 0], "radius": 5e16, "material": "white"},
        {"type": "quad", "corner": [-1e17, 0, -1e17], "edge1": [2e17, 0, 0],
         "edge2": [0, 0, 2e17], "material": "white"}])";
    p.lights = R"([{"type": "point", "position": [0, -1e17, 0], "power": [1, 1, 1]}])";
    SceneDescription d = parse(p.text());
    EXPECT_EQ(d.spheres.at(0).radius, 5e16f);
    EXPECT_EQ(d.camera.lensRadius, 1e17f);
}

TEST(SceneJson, UnknownKeysWarnWithTheirPlace) {
    Parts p;
    p.shapes =
        R"([{"type": "sphere", "center": [0, 1, 0], "radius": 0.5, "material": "white", "colour": 1}])";
    p.render = R"({"photon": 10})";
    std::vector<std::string> warnings;
    const std::string text = p.text();
    parse(text, &warnings);
    ASSERT_EQ(warnings.size(), 2u);
    EXPECT_EQ(warnings[0],
              placeOf(text, text.find("\"photon\"")) + "unknown key 'photon' in render (ignored)");
    EXPECT_EQ(warnings[1], placeOf(text, text.find("\"colour\"")) +
                               "unknown key 'colour' in shapes[0] (sphere) (ignored)");
}

TEST(SceneJson, ZeroPowerLightWarns) {
    Parts p;
    p.lights = R"([{"type": "point", "position": [0, 2, 0], "power": [10, 10, 10]},
        {"type": "point", "position": [0, 2, 0], "power": [0, 0, 0]}])";
    std::vector<std::string> warnings;
    SceneDescription d = parse(p.text(), &warnings);
    EXPECT_EQ(d.lights.size(), 2u);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("bad.json:7:"), std::string::npos);
    EXPECT_NE(warnings[0].find("lights[1] (point): power is zero"), std::string::npos);
}

TEST(SceneJson, ObjWithoutMaterialUsesItsMtlMaterialsOnce) {
    Parts p;
    p.shapes = R"([{"type": "obj", "file": "obj/two_materials.obj"},
        {"type": "obj", "file": "obj/two_materials.obj"}])";
    SceneDescription d = parse(p.text());
    ASSERT_EQ(d.materials.size(), 3u);  // white + the two MTL materials, shared by both shapes
    EXPECT_EQ(d.meshes.size(), 4u);
    std::vector<std::string> names;
    for (const Material& m : d.materials) names.push_back(m.name);
    EXPECT_NE(std::find(names.begin(), names.end(), "obj/two_materials.obj:red"), names.end());
    EXPECT_NE(std::find(names.begin(), names.end(), "obj/two_materials.obj:glass"), names.end());
    EXPECT_EQ(d.meshes[0].material, d.meshes[2].material);
    EXPECT_EQ(d.meshes[1].material, d.meshes[3].material);
}

TEST(SceneJson, ObjKeIsAnEmitterOfPowerPiAL) {
    // The unit quad of mtl_models.obj with Ke (2, 3, 4): Φ = π · 1 · L per channel.
    const std::string text = R"({"camera": {"position": [0, -3, 1], "look_at": [0, 0, 0]},
  "shapes": [{"type": "obj", "file": "obj/mtl_models.obj"}], "lights": []})";
    SceneDescription d = parseScene(text, "s.json", kData, nullptr);
    ASSERT_EQ(d.lights.size(), 1u);
    EXPECT_NEAR(d.lights[0].power().r, kPi * 2, 1e-4f);
    EXPECT_NEAR(d.lights[0].power().b, kPi * 4, 1e-4f);
    int emitters = 0;
    for (const TriangleMesh& m : d.meshes) emitters += m.emitter == 0;
    EXPECT_EQ(emitters, 1);
}

TEST(SceneJson, ObjWithoutMtlLoadsGreyWithAWarning) {
    const std::string text = R"({"camera": {"position": [0, -3, 1], "look_at": [0, 0, 0]},
  "shapes": [{"type": "obj", "file": "obj/quad_flat.obj"}],
  "lights": [{"type": "point", "position": [0, 0, 2], "power": [1, 1, 1]}]})";
    std::vector<std::string> warnings;
    SceneDescription d = parseScene(text, "s.json", kData, &warnings);
    ASSERT_EQ(d.meshes.size(), 1u);
    EXPECT_EQ(test::jensen(d.materials.at(d.meshes[0].material)).diffuse.value, RGB(0.5f));
    bool named = false;
    for (const std::string& w : warnings)
        named = named || w.find("'obj/quad_flat.obj' has faces without an MTL material") !=
                             std::string::npos;
    EXPECT_TRUE(named);
}

TEST(SceneJson, ObjMaterialOverridesTheMtl) {
    Parts p;
    p.shapes = R"([{"type": "obj", "file": "obj/two_materials.obj", "material": "white"}])";
    SceneDescription d = parse(p.text());
    EXPECT_EQ(d.materials.size(), 1u);
    ASSERT_EQ(d.meshes.size(), 2u);
    EXPECT_EQ(d.meshes[0].material, 0);
    EXPECT_EQ(d.meshes[1].material, 0);
}

TEST(SceneJson, PlyShapeIsReadRelativeToTheSceneWithItsMaterial) {
    Parts p;
    p.materials =
        R"({"white": {"diffuse": [0.5, 0.5, 0.5]}, "grey": {"diffuse": [0.2, 0.2, 0.2]}})";
    p.shapes = R"([{"type": "ply", "file": "ply/quad_uv.ply", "material": "grey"}])";
    SceneDescription d = parse(p.text());
    ASSERT_EQ(d.meshes.size(), 1u);
    EXPECT_EQ(d.meshes[0].triangles.size(), 3u);
    EXPECT_EQ(d.meshes[0].uvs.size(), 5u);
    EXPECT_EQ(d.meshes[0].material, 1);
}

TEST(SceneJson, ShippedPlySceneHoldsTheBunny) {
    std::vector<std::string> warnings;
    SceneDescription d =
        loadScene(std::filesystem::path(PM_SOURCE_DIR) / "scenes" / "ply-mesh.json", &warnings);
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    ASSERT_EQ(d.meshes.size(), 6u);  // five walls and the PLY
    const TriangleMesh& bunny = d.meshes.back();
    EXPECT_EQ(bunny.triangles.size(), 320u);
    EXPECT_EQ(bunny.normals.size(), 162u);
    EXPECT_EQ(d.materials[bunny.material].name, "glass");
}

TEST(SceneJson, MediaBoundariesAndTheCameraMedium) {
    Parts p;
    p.media =
        R"({"fog": {"sigma_a": [0.01, 0.02, 0.03], "sigma_s": [0.5, 0.5, 0.5], "g": 0.3, "scale": 2},
                 "ink": {"sigma_a": [1, 2, 3]}})";
    p.camera = R"({"position": [0, 1, 3], "look_at": [0, 1, 0], "medium": "fog"})";
    p.shapes = R"([
        {"type": "sphere", "center": [0, 1, 0], "radius": 0.5, "material": "white", "interior": "ink"},
        {"type": "sphere", "center": [2, 1, 0], "radius": 0.5, "material": "none", "interior": "ink", "exterior": "ink"},
        {"type": "quad", "corner": [0, 0, 0], "edge1": [1, 0, 0], "edge2": [0, 0, 1], "material": "none", "interior": "ink"}])";
    p.lights = R"([{"type": "point", "position": [0, 2, 0], "power": [10, 10, 10]},
                   {"type": "point", "position": [0, 2, 0], "power": [10, 10, 10], "medium": "ink"}])";
    std::vector<std::string> warnings;
    SceneDescription d = parse(p.text(), &warnings);
    ASSERT_EQ(d.media.size(), 2u);
    EXPECT_EQ(d.media[0].name, "fog");
    EXPECT_FLOAT_EQ(d.media[0].phase().g(), 0.3f);
    EXPECT_FLOAT_EQ(d.media[0].at({0, 0, 0}).sigmaS.g, 1.0f);  // σs · scale
    EXPECT_FLOAT_EQ(d.media[0].at({0, 0, 0}).sigmaA.b, 0.06f);
    EXPECT_EQ(d.cameraMedium, 0);
    // "exterior" defaults to the camera's medium.
    EXPECT_EQ(d.spheres[0].media.inside, 1);
    EXPECT_EQ(d.spheres[0].media.outside, 0);
    EXPECT_EQ(d.spheres[1].material, -1);  // "none": a boundary only
    EXPECT_FALSE(d.spheres[1].media.isTransition());
    EXPECT_EQ(d.meshes[0].material, -1);
    ASSERT_EQ(d.lightMedia.size(), 2u);
    EXPECT_EQ(d.lightMedia[0], 0);
    EXPECT_EQ(d.lightMedia[1], 1);
    // The quad has ink inside but encloses nothing.
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("shapes[2] (quad): the shape has a medium inside but is not "
                               "closed"),
              std::string::npos)
        << warnings[0];
}

TEST(SceneJson, MissingSceneFileIsAnError) {
    try {
        loadScene(kData / "no-such-scene.json", nullptr);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("no-such-scene.json: cannot open scene file"),
                  std::string::npos)
            << e.what();
    }
}

TEST(SceneJson, SyntaxErrorInAFileNamesTheFileLineAndColumn) {
    const std::filesystem::path file = kData / "bad-trailing-comma.json";
    try {
        loadScene(file, nullptr);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.loc().file, file.string());
        EXPECT_EQ(e.loc().line, 5);  // the ']' after the trailing comma
        EXPECT_EQ(e.loc().column, 3);
        EXPECT_NE(e.message().find("invalid JSON"), std::string::npos) << e.what();
    }
}

// ---- Malformed scenes: each case, its message and its place ----------------------------------

struct BadCase {
    const char* name;
    std::string text;
    std::string marker;  ///< the error points at the first occurrence of this (empty: no check)
    std::vector<std::string> parts;  ///< substrings the message must contain
    int markerOffset = 0;
};

Parts with(std::string Parts::*part, std::string value) {
    Parts p;
    p.*part = std::move(value);
    return p;
}

std::vector<BadCase> badCases() {
    using P = Parts;
    const std::string sphere = R"({"type": "sphere", "center": [0, 1, 0], "material": "white")";
    // An inline triangle whose "transform" follows.
    auto transformed = [](const std::string& transform) {
        return with(&P::shapes,
                    R"([{"type": "mesh", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], )"
                    R"("triangles": [[0, 1, 2]], "material": "white", "transform": )" +
                        transform + "}]")
            .text();
    };
    // The top-level "objects" (placed before "shapes") and the scene's shapes.
    auto withObjects = [](const std::string& objects, const std::string& shapes) {
        std::string text = with(&P::shapes, shapes).text();
        return text.insert(text.find("\"shapes\""), "\"objects\": " + objects + ",\n");
    };
    const std::string tri = R"({"type": "mesh", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], )"
                            R"("triangles": [[0, 1, 2]], "material": "white")";
    return {
        {"TrailingComma",
         "{\"camera\": {\"position\": [0, 0, 0,]}}",
         ",]",
         {"invalid JSON", "unexpected ']'"},
         1},
        {"UnterminatedString",
         "{\"camera\": {\"position\": \"abc\n}}",
         "abc",
         {"invalid JSON", "invalid string"},
         2},
        {"EmptyFile", "", "", {"bad.json:1:1: invalid JSON", "unexpected end of input"}},
        {"NaNLiteral",
         with(&P::camera, R"({"position": [NaN, 0, 0], "look_at": [0, 1, 0]})").text(),
         "NaN",
         {"invalid JSON", "invalid literal"}},
        {"NumberOverflow",
         with(&P::shapes, "[" + sphere + ", \"radius\": 1e999}]").text(),
         "1e999",
         {"invalid JSON", "number overflow", "1e999"}},
        {"NumberBeyondFloat",
         with(&P::shapes, "[" + sphere + ", \"radius\": 1e39}]").text(),
         "1e39",
         {"shapes[0].radius: number 1e+39 is out of range"}},
        {"RootNotObject",
         "[1, 2]",
         "[",
         {"bad.json:1:1: the scene: expected an object, got an array"}},
        {"MissingCamera", "{\"lights\": []}", "{", {"the scene: missing 'camera'"}},
        {"DuplicateKey",
         with(&P::camera, R"({"position": [0, 1, 3], "look_at": [0, 1, 0], "fov": 40, "fov": 60})")
             .text(),
         "\"fov\": 60",
         {"duplicate key 'fov' (first at ", "a key may appear once"}},
        {"MissingCameraPosition",
         with(&P::camera, R"({"look_at": [0, 1, 0]})").text(),
         "{\"look_at",
         {"camera: missing 'position'"}},
        {"FovIsString",
         with(&P::camera, R"({"position": [0, 1, 3], "look_at": [0, 1, 0], "fov": "wide"})").text(),
         "\"wide\"",
         {"camera.fov: expected a number, got a string"}},
        {"FovTooWide",
         with(&P::camera, R"({"position": [0, 1, 3], "look_at": [0, 1, 0], "fov": 180})").text(),
         "180",
         {"camera.fov: must be in (0, 180) degrees, got 180"}},
        {"WidthZero",
         with(&P::camera, R"({"position": [0, 1, 3], "look_at": [0, 1, 0], "width": 0})").text(),
         "0}",
         {"camera.width: must be an integer from 1 to 16384, got 0"}},
        {"WidthFraction",
         with(&P::camera, R"({"position": [0, 1, 3], "look_at": [0, 1, 0], "width": 10.5})").text(),
         "10.5",
         {"camera.width: expected an integer, got 10.5"}},
        {"UpParallelToView",
         with(&P::camera, R"({"position": [0, 3, 0], "look_at": [0, 1, 0], "up": [0, 2, 0]})")
             .text(),
         "[0, 2, 0]",
         {"camera.up:", "parallel to the view direction"}},
        {"PositionTwoNumbers",
         with(&P::camera, R"({"position": [0, 1], "look_at": [0, 1, 0]})").text(),
         "[0, 1]",
         {"camera.position: expected 3 values, got 2"}},
        {"LookAtIsPosition",
         with(&P::camera, R"({"position": [0, 1, 0], "look_at": [0, 1, 0]})").text(),
         "[0, 1, 0]}",
         {"camera.look_at: must differ from camera.position"}},
        {"KZero",
         with(&P::render, R"({"k": 0})").text(),
         "0}",
         {"render.k: must be an integer from 1 to 100000, got 0"}},
        {"PhotonsNegative",
         with(&P::render, R"({"photons": -5})").text(),
         "-5",
         {"render.photons: must be an integer from 0 to 2147483648, got -5"}},
        {"PhotonsTooMany",
         with(&P::render, R"({"photons": 3000000000})").text(),
         "3000000000",
         {"render.photons: must be an integer"}},
        {"UnknownMode",
         with(&P::render, R"({"mode": "fast"})").text(),
         "\"fast\"",
         {"render.mode: unknown mode 'fast' (known: full, photons)"}},
        {"ProjectionMapsNotBool",
         with(&P::render, R"({"projection_maps": "yes"})").text(),
         "\"yes\"",
         {"render.projection_maps: expected true or false, got a string"}},
        {"MaxRadiusNegative",
         with(&P::render, R"({"max_radius": -0.1})").text(),
         "-0.1",
         {"render.max_radius: must be > 0, got -0.1"}},
        {"EnergyNotConserved",
         with(&P::materials,
              R"({"shiny": {"diffuse": [0.5, 0.5, 0.5], "specular": [0.2, 0.6, 0.2]}})")
             .text(),
         "{\"diffuse",
         {"material 'shiny'", "= 1.1 > 1 in the green channel"}},
        {"CoefficientAboveOne",
         with(&P::materials, R"({"white": {"diffuse": [1.2, 0, 0]}})").text(),
         "1.2",
         {"materials.white.diffuse[0]: must be in [0, 1], got 1.2"}},
        {"IorZero",
         with(&P::materials, R"({"white": {"transmission": [1, 1, 1], "ior": 0}})").text(),
         "0}",
         {"materials.white.ior: must be > 0, got 0"}},
        {"UnknownMaterialType",
         with(&P::materials, R"({"white": {"type": "plastic"}})").text(),
         "\"plastic\"",
         {"materials.white.type: unknown material type 'plastic' (known: jensen, diffuse, "
          "conductor, dielectric, thindielectric, diffusetransmission, coateddiffuse, "
          "coatedconductor, mix)"}},
        {"UnknownMetalSpectrum",
         with(&P::materials, R"({"white": {"type": "conductor", "eta": "metal-Xx-eta"}})").text(),
         "\"metal-Xx",
         {"materials.white.eta: unknown eta spectrum 'metal-Xx-eta' (known: metal-Ag-eta"}},
        {"ConductorReflectanceAndEta",
         with(&P::materials, R"({"white": {"type": "conductor", "reflectance": 0.5, "eta": 1}})")
             .text(),
         "1}",
         {"materials.white.eta: a conductor takes 'reflectance' or 'eta' and 'k', not both"}},
        {"NegativeRoughness",
         with(&P::materials, R"({"white": {"type": "dielectric", "roughness": -0.1}})").text(),
         "-0.1",
         {"materials.white.roughness: must be >= 0, got -0.1"}},
        {"MixOfAnUndefinedMaterial",
         with(&P::materials, R"({"white": {"type": "mix", "materials": ["white", "nope"]}})")
             .text(),
         "\"nope\"",
         {"undefined material 'nope' in 'materials'"}},
        {"MixContainsItself",
         with(
             &P::materials,
             R"({"white": {"type": "mix", "materials": ["white", "grey"]}, "grey": {"diffuse": [0.5, 0.5, 0.5]}})")
             .text(),
         "\"white\", \"grey\"]",
         {"the mix contains itself"}},
        {"MixAmountAboveOne",
         with(&P::materials,
              R"({"white": {"type": "mix", "materials": ["a", "a"], "amount": 2}, "a": {}})")
             .text(),
         "2}",
         {"materials.white.amount: must be in [0, 1], got 2"}},
        {"MaterialsNotObject",
         with(&P::materials, "[]").text(),
         "[]",
         {"materials: expected an object, got an array"}},
        {"MissingRadius",
         with(&P::shapes, "[" + sphere + "}]").text(),
         sphere,
         {"shapes[0] (sphere): missing 'radius'"}},
        {"NegativeRadius",
         with(&P::shapes, "[" + sphere + ", \"radius\": -2}]").text(),
         "-2",
         {"shapes[0].radius: must be > 0, got -2"}},
        {"UnknownShapeType",
         with(&P::shapes, R"([{"type": "cube"}])").text(),
         "\"cube\"",
         {"shapes[0].type: unknown shape type 'cube' (known: quad, sphere, mesh, obj, ply, "
          "instance)"}},
        {"MissingShapeType",
         with(&P::shapes, R"([{"radius": 1}])").text(),
         "{\"radius",
         {"shapes[0]: missing 'type'"}},
        {"ShapeTypeNotString",
         with(&P::shapes, R"([{"type": 5}])").text(),
         "5}",
         {"shapes[0].type: expected a string, got a number"}},
        {"UndefinedMaterial",
         with(&P::shapes,
              R"([{"type": "sphere", "center": [0, 1, 0], "radius": 1, "material": "whte"}])")
             .text(),
         "\"whte\"",
         {"shapes[0].material: undefined material 'whte' (defined: white)"}},
        {"DegenerateQuad",
         with(
             &P::shapes,
             R"([{"type": "quad", "corner": [0, 0, 0], "edge1": [1, 0, 0], "edge2": [2, 0, 0], "material": "white"}])")
             .text(),
         "{\"type\": \"quad\"",
         {"shapes[0] (quad): degenerate quad"}},
        {"MeshIndexOutOfRange",
         with(
             &P::shapes,
             R"([{"type": "mesh", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "triangles": [[0, 1, 3]], "material": "white"}])")
             .text(),
         "3]]",
         {"shapes[0].triangles[0][2]: vertex index 3 out of range (the mesh has 3 vertices)"}},
        {"MeshNormalsCount",
         with(
             &P::shapes,
             R"([{"type": "mesh", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "triangles": [[0, 1, 2]], "normals": [[0, 0, 1]], "material": "white"}])")
             .text(),
         "[[0, 0, 1]]",
         {"shapes[0].normals: expected one normal per vertex (3), got 1"}},
        {"NoShapes", with(&P::shapes, "[]").text(), "{", {"no shapes"}},
        {"TransformUnknownOperation",
         transformed(R"([{"translate": [1, 0, 0]}, {"shear": [1, 0, 0]}])"),
         "[1, 0, 0]}]}",
         {"shapes[0].transform[1].shear: unknown transform operation 'shear' (known: translate, "
          "scale, rotate, matrix)"}},
        {"TransformTwoOperationsInOne",
         transformed(R"({"translate": [1, 0, 0], "scale": 2})"),
         "{\"translate",
         {"shapes[0].transform: a transform operation has exactly one key", "got 2"}},
        {"TransformNotAnObject",
         transformed(R"(["translate"])"),
         "\"translate\"",
         {"shapes[0].transform[0]: expected an object, got a string"}},
        {"TranslateTwoNumbers",
         transformed(R"({"translate": [1, 2]})"),
         "[1, 2]",
         {"shapes[0].transform.translate: expected 3 values, got 2"}},
        {"ScaleZero",
         transformed(R"([{"scale": [1, 0, 1]}])"),
         "[1, 0, 1]",
         {"shapes[0].transform[0].scale: a scale factor of 0 flattens the shape"}},
        {"ScaleBeyondFloat",
         transformed(R"({"scale": 1e39})"),
         "1e39",
         {"shapes[0].transform.scale: number 1e+39 is out of range"}},
        {"RotateZeroAxis",
         transformed(R"({"rotate": {"axis": [0, 0, 0], "angle": 90}})"),
         "[0, 0, 0], \"angle",
         {"shapes[0].transform.rotate.axis: the rotation axis must not be zero"}},
        {"RotateWithoutAngle",
         transformed(R"({"rotate": {"axis": [0, 0, 1]}})"),
         "{\"axis",
         {"shapes[0].transform.rotate: missing 'angle'"}},
        {"MatrixFifteenNumbers",
         transformed(R"({"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0]})"),
         "[1, 0, 0, 0, 0",
         {"shapes[0].transform.matrix: expected 16 values, got 15"}},
        {"MatrixProjective",
         transformed(R"({"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1]})"),
         "[1, 0, 0, 0, 0",
         {"shapes[0].transform.matrix: the last row must be 0 0 0 1 (an affine map), got 0 0 1 1"}},
        {"MatrixSingular",
         transformed(R"({"matrix": [1, 0, 0, 0, 2, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]})"),
         "[1, 0, 0, 0, 2",
         {"shapes[0].transform.matrix: the matrix is singular"}},
        {"TransformProductBeyondFloat",
         transformed(R"([{"scale": 1e30}, {"scale": 1e30}])"),
         "[{\"scale\": 1e30",
         {"shapes[0].transform: the transform is singular or beyond float range"}},
        {"QuadTransform",
         with(&P::shapes,
              R"([{"type": "quad", "corner": [0, 0, 0], "edge1": [1, 0, 0], "edge2": [0, 1, 0], )"
              R"("material": "white", "transform": {"scale": 2}}])")
             .text(),
         "{\"scale",
         {"shapes[0].transform: takes no transform (only mesh, obj, ply and instance shapes do): "
          "write its corner and edges where it goes"}},
        {"SphereTransform",
         with(&P::shapes, "[" + sphere + R"(, "radius": 1, "transform": {"scale": 2}}])").text(),
         "{\"scale",
         {"shapes[0].transform: takes no transform", "place it with center and radius"}},
        {"InstanceOfUndefinedObject",
         withObjects(R"({"thing": [)" + tri + "}]}", R"([{"type": "instance", "object": "thin"}])"),
         "\"thin\"",
         {"shapes[0].object: undefined object 'thin' (defined: thing)"}},
        {"InstanceWithoutObjects",
         with(&P::shapes, R"([{"type": "instance", "object": "thing"}])").text(),
         "\"thing\"",
         {"shapes[0].object: undefined object 'thing' (no objects are defined)"}},
        {"EmissiveShapeInObject",
         withObjects(R"({"lamp": [)" + tri + R"(, "emission": [1, 1, 1]}]})",
                     R"([{"type": "instance", "object": "lamp"}])"),
         "[1, 1, 1]}]}",
         {"objects.lamp[0].emission: shapes inside object 'lamp' cannot emit"}},
        {"InstanceEmits",
         withObjects(R"({"thing": [)" + tri + "}]}",
                     R"([{"type": "instance", "object": "thing", "emission": [1, 1, 1]}])"),
         "[1, 1, 1]",
         {"shapes[0].emission: an instance cannot emit (instances are no lights)"}},
        {"InstanceInsideObject",
         withObjects(R"({"a": [)" + tri + R"(}], "b": [{"type": "instance", "object": "a"}]})",
                     R"([{"type": "instance", "object": "b"}])"),
         "{\"type\": \"instance\", \"object\": \"a\"",
         {"objects.b[0] (instance): an instance inside object 'b': objects cannot be nested"}},
        {"EmptyObject",
         withObjects(R"({"thing": []})", R"([{"type": "instance", "object": "thing"}])"),
         "[]}",
         {"objects.thing: object 'thing' has no shapes"}},
        {"ObjMissing",
         with(&P::shapes, R"([{"type": "obj", "file": "obj/nope.obj", "material": "white"}])")
             .text(),
         "\"obj/nope.obj\"",
         {"shapes[0].file: ", "nope.obj: cannot open OBJ file"}},
        {"ObjBroken",
         with(&P::shapes, R"([{"type": "obj", "file": "obj/zero_index.obj", "material": "white"}])")
             .text(),
         "\"obj/zero_index.obj\"",
         {"zero_index.obj: cannot parse OBJ file"}},
        {"ObjMtlTooBright",
         with(&P::shapes, R"([{"type": "obj", "file": "obj/too_bright.obj"}])").text(),
         "\"obj/too_bright.obj\"",
         {"material 'obj/too_bright.obj:shiny' from the MTL file", "1.3 > 1 in the red channel"}},
        {"PlyMissing",
         with(&P::shapes, R"([{"type": "ply", "file": "ply/nope.ply", "material": "white"}])")
             .text(),
         "\"ply/nope.ply\"",
         {"shapes[0].file: ", "nope.ply: cannot open PLY file"}},
        {"PlyWithoutMaterial",
         with(&P::shapes, R"([{"type": "ply", "file": "ply/quad_uv.ply"}])").text(),
         "{\"type\": \"ply\"",
         {"shapes[0] (ply): missing 'material'"}},
        {"NoLights", with(&P::lights, "[]").text(), "{", {"no lights: there is nothing to render"}},
        {"LightsNotArray",
         with(&P::lights, "{ }").text(),
         "{ }",
         {"lights: expected an array, got an object"}},
        {"UnknownLightType",
         with(&P::lights, R"([{"type": "laser"}])").text(),
         "\"laser\"",
         {"unknown light type 'laser' (known: point, spot, area, directional, environment)"}},
        {"NegativePower",
         with(&P::lights, R"([{"type": "point", "position": [0, 2, 0], "power": [1, -1, 1]}])")
             .text(),
         "-1",
         {"lights[0].power[1]: must be >= 0, got -1"}},
        {"ZeroAreaLight",
         with(
             &P::lights,
             R"([{"type": "area", "corner": [0, 2, 0], "edge1": [0, 0, 0], "edge2": [1, 0, 0], "power": [1, 1, 1]}])")
             .text(),
         "{\"type\": \"area\"",
         {"lights[0] (area): zero-area light"}},
        {"AreaPowerAndRadiance",
         with(
             &P::lights,
             R"([{"type": "area", "corner": [0, 2, 0], "edge1": [0, 0, 1], "edge2": [1, 0, 0], "power": [1, 1, 1], "radiance": [1, 1, 1]}])")
             .text(),
         "{\"type\": \"area\"",
         {"lights[0] (area): needs exactly one of 'power'"}},
        {"SpotAngleTooWide",
         with(
             &P::lights,
             R"([{"type": "spot", "position": [0, 2, 0], "direction": [0, -1, 0], "angle": 200, "power": [1, 1, 1]}])")
             .text(),
         "200",
         {"lights[0].angle: the half-angle must be in (0, 180] degrees, got 200"}},
        {"SpotFalloffWiderThanTheCone",
         with(
             &P::lights,
             R"([{"type": "spot", "position": [0, 2, 0], "direction": [0, -1, 0], "angle": 30, "falloff": 40, "power": [1, 1, 1]}])")
             .text(),
         "40",
         {"lights[0].falloff: the falloff must be in [0, angle] degrees, got 40"}},
        {"FilterUnknown",
         with(&P::render, R"({"filter": "catmull-rom"})").text(),
         "\"catmull-rom\"",
         {"render.filter: unknown pixel filter 'catmull-rom' (known: box, triangle, gaussian, "
          "mitchell, sinc (or lanczos))"}},
        {"FilterBadRadius",
         with(&P::render, R"({"filter": {"type": "gaussian", "radius": [1, 0]}})").text(),
         "[1, 0]",
         {"render.filter.radius: yradius must be in (0, 16] pixels, got 0"}},
        {"FilterWithoutType",
         with(&P::render, R"({"filter": {"radius": 2}})").text(),
         "{\"radius\"",
         {"render.filter: missing 'type'"}},
        {"DirectionalZeroDirection",
         with(&P::lights,
              R"([{"type": "directional", "direction": [0, 0, 0], "irradiance": [1, 1, 1]}])")
             .text(),
         "[0, 0, 0]",
         {"lights[0].direction: direction must not be zero"}},
        {"NegativeSigma",
         with(&P::media, R"({"fog": {"sigma_s": [1, -1, 1]}})").text(),
         "-1",
         {"media.fog.sigma_s[1]: must be >= 0, got -1"}},
        {"AsymmetryOutOfRange",
         with(&P::media, R"({"fog": {"sigma_s": [1, 1, 1], "g": 1.5}})").text(),
         "1.5",
         {"media.fog.g: must be in (-1, 1)"}},
        {"UnknownMedium",
         with(
             &P::shapes,
             R"([{"type": "sphere", "center": [0, 1, 0], "radius": 0.5, "material": "white", "interior": "smoke"}])")
             .text(),
         "\"smoke\"",
         {"undefined medium 'smoke' (no media are defined)"}},
        {"GridOfTheWrongSize",
         with(
             &P::media,
             R"({"fog": {"type": "grid", "resolution": [2, 2, 2], "density": [1, 1, 1], "p0": [0, 0, 0], "p1": [1, 1, 1]}})")
             .text(),
         "[1, 1, 1]",
         {"media.fog.density: expected 8 values (resolution 2 × 2 × 2), got 3"}},
        {"BoundaryCannotEmit",
         with(
             &P::shapes,
             R"([{"type": "sphere", "center": [0, 1, 0], "radius": 0.5, "material": "none", "emission": [1, 1, 1]}])")
             .text(),
         "[1, 1, 1]}",
         {"material 'none' is no surface and cannot emit"}},
        {"MissingIrradiance",
         with(&P::lights, R"([{"type": "directional", "direction": [0, -1, 0]}])").text(),
         "{\"type\": \"directional\"",
         {"lights[0] (directional): missing 'irradiance'"}},

        // Coordinates beyond ±1e17 (scene/coordinate_limit.h): finite, but rays from them abort
        // Embree. Where the value is written; where a sum or a transform makes it, at the shape.
        {"CameraPositionBeyondTheLimit",
         with(&P::camera, R"({"position": [0, 1, 1e22], "look_at": [0, 1, 0]})").text(),
         "1e22",
         {"camera.position[2]: 1e+22 is beyond ±1e17, the largest coordinate a scene can have"}},
        {"LookAtBeyondTheLimit",
         with(&P::camera, R"({"position": [0, 1, 3], "look_at": [-1e30, 1, 0]})").text(),
         "-1e30",
         {"camera.look_at[0]: -1e+30 is beyond ±1e17"}},
        {"LensRadiusBeyondTheLimit",
         with(&P::camera, R"({"position": [0, 1, 3], "look_at": [0, 1, 0], "lens_radius": 1e30})")
             .text(),
         "1e30",
         {"camera.lens_radius: 1e+30 is beyond ±1e17"}},
        {"FocalDistanceBeyondTheLimit",
         with(&P::camera,
              R"({"position": [0, 1, 3], "look_at": [0, 1, 0], "focal_distance": 2e17})")
             .text(),
         "2e17",
         {"camera.focal_distance: 2e+17 is beyond ±1e17"}},
        {"SphereCenterBeyondTheLimit",
         with(&P::shapes,
              R"([{"type": "sphere", "center": [1e22, 1, 0], "radius": 1, "material": "white"}])")
             .text(),
         "1e22",
         {"shapes[0].center[0]: 1e+22 is beyond ±1e17"}},
        {"SphereRadiusBeyondTheLimit",
         with(&P::shapes,
              R"([{"type": "sphere", "center": [0, 1, 0], "radius": 1e30, "material": "white"}])")
             .text(),
         "1e30",
         {"shapes[0].radius: 1e+30 is beyond ±1e17"}},
        {"SphereReachesBeyondTheLimit",
         with(
             &P::shapes,
             R"([{"type": "sphere", "center": [0, 9e16, 0], "radius": 9e16, "material": "white"}])")
             .text(),
         "{\"type\": \"sphere\"",
         {"shapes[0] (sphere): the sphere at (0, 9e+16, 0) of radius 9e+16 is beyond ±1e17"}},
        {"QuadEdgeBeyondTheLimit",
         with(
             &P::shapes,
             R"([{"type": "quad", "corner": [0, 0, 0], "edge1": [1, 0, 0], "edge2": [0, 0, 1e30], "material": "white"}])")
             .text(),
         "{\"type\": \"quad\"",
         {"shapes[0] (quad): a vertex at (1, 0, 1e+30) is beyond ±1e17"}},
        {"QuadReachesBeyondTheLimit",
         with(
             &P::shapes,
             R"([{"type": "quad", "corner": [9e16, 0, 0], "edge1": [9e16, 0, 0], "edge2": [0, 0, 1], "material": "white"}])")
             .text(),
         "{\"type\": \"quad\"",
         {"shapes[0] (quad): a vertex at (1.8e+17, 0, 0) is beyond ±1e17"}},
        {"MeshVertexBeyondTheLimit",
         with(
             &P::shapes,
             R"([{"type": "mesh", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1e22, 0]], "triangles": [[0, 1, 2]], "material": "white"}])")
             .text(),
         "1e22",
         {"shapes[0].vertices[2][1]: 1e+22 is beyond ±1e17"}},
        {"TransformScalesBeyondTheLimit",
         transformed(R"([{"scale": [1e20, 1e20, 1e20]}])"),
         "[{\"scale\"",
         {"shapes[0].transform: after this transform, a vertex at (1e+20, 0, 0) is beyond ±1e17"}},
        {"InstanceTranslatesBeyondTheLimit",
         withObjects(
             R"({"thing": [)" + tri + "}]}",
             R"([{"type": "instance", "object": "thing", "transform": [{"translate": [0, -1e20, 0]}]}])"),
         "[{\"translate\"",
         {"shapes[0].transform: after this transform, the corner (0, -1e+20, 0) of the object's "
          "box is beyond ±1e17"}},
        {"PointLightBeyondTheLimit",
         with(&P::lights, R"([{"type": "point", "position": [0, 1e30, 0], "power": [1, 1, 1]}])")
             .text(),
         "1e30",
         {"lights[0].position[1]: 1e+30 is beyond ±1e17"}},
        {"SpotLightBeyondTheLimit",
         with(
             &P::lights,
             R"([{"type": "spot", "position": [-2e17, 2, 0], "direction": [0, -1, 0], "angle": 30, "power": [1, 1, 1]}])")
             .text(),
         "-2e17",
         {"lights[0].position[0]: -2e+17 is beyond ±1e17"}},
        {"AreaLightCornerBeyondTheLimit",
         with(
             &P::lights,
             R"([{"type": "area", "corner": [0, 1e30, 0], "edge1": [0, 0, 1], "edge2": [1, 0, 0], "power": [1, 1, 1]}])")
             .text(),
         "1e30",
         {"lights[0].corner[1]: 1e+30 is beyond ±1e17"}},
        {"AreaLightReachesBeyondTheLimit",
         with(
             &P::lights,
             R"([{"type": "area", "corner": [0, 2, 6e16], "edge1": [0, 0, 6e16], "edge2": [1, 0, 0], "power": [1, 1, 1]}])")
             .text(),
         "{\"type\": \"area\"",
         {"lights[0] (area): a vertex at (0, 2, 1.2e+17) is beyond ±1e17"}},
    };
}

// gtest prints a parameter's bytes unless told otherwise: name the case instead.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class BadScene : public testing::TestWithParam<BadCase> {};

TEST_P(BadScene, ThrowsItsMessageAtItsPlace) {
    const BadCase& c = GetParam();
    try {
        parse(c.text);
        FAIL() << "no error for " << c.name;
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(e.loc().file, "bad.json");
        for (const std::string& part : c.parts)
            EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
        if (!c.marker.empty()) {
            size_t at = c.text.find(c.marker);
            ASSERT_NE(at, std::string::npos) << "marker not in the text";
            EXPECT_EQ(what.rfind(placeOf(c.text, at + c.markerOffset), 0), 0u)
                << "expected at " << placeOf(c.text, at + c.markerOffset) << ", got: " << what;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(SceneJson, BadScene, testing::ValuesIn(badCases()),
                         [](const testing::TestParamInfo<BadCase>& info) {
                             return std::string(info.param.name);
                         });

}  // namespace
}  // namespace pm
