// pbrt-v4 scenes -> SceneDescription: the Cornell box against its JSON twin (contents and a
// render), image orientation, Include, the materials, shapes and lights each maps to, and
// what is refused.
#include "io/pbrt/pbrt_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "io/pbrt/spectrum.h"
#include "render/renderer.h"
#include "render/sppm.h"
#include "scene/scene.h"
#include "temp_dir.h"
#include "test_scenes.h"

namespace pm {
namespace {

namespace fs = std::filesystem;

const fs::path kPbrtData = fs::path(PM_SOURCE_DIR) / "tests" / "data" / "pbrt";

SceneDescription parse(const std::string& text, std::vector<std::string>* warnings = nullptr,
                       bool strict = false) {
    return parsePbrtScene(text, "t.pbrt", ".", warnings, strict);
}

std::string errorOf(const std::string& text, bool strict = false) {
    try {
        std::vector<std::string> w;
        parse(text, &w, strict);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

/// A minimal world around `body`: a floor and a point light.
std::string world(const std::string& body) {
    return "WorldBegin\nLightSource \"point\" \"point3 from\" [0 1 0]\n"
           "Shape \"trianglemesh\" \"point3 P\" [-1 0 -1 1 0 -1 0 0 1]\n" +
           body;
}

class TempDir {
  public:
    TempDir() : path_(test::freshTestDirectory("pm-pbrt")) { fs::create_directory(path_ / "sub"); }
    ~TempDir() { fs::remove_all(path_); }
    fs::path write(const std::string& name, const std::string& text) const {
        std::ofstream(path_ / name) << text;
        return path_ / name;
    }
    const fs::path& path() const { return path_; }

  private:
    fs::path path_;
};

TEST(PbrtScene, CornellBoxMatchesItsJsonTwin) {
    std::vector<std::string> warnings;
    SceneDescription p = loadPbrtScene(kPbrtData / "cornell-box.pbrt", &warnings);
    SceneDescription j = test::shippedScene("cornell-box.json");
    EXPECT_TRUE(warnings.empty()) << warnings[0];
    ASSERT_EQ(p.meshes.size(), 6u);  // the light's quad is a mesh too, black as the JSON's
    EXPECT_EQ(p.meshes[5].emitter, 0);
    EXPECT_EQ(test::jensen(p.materials[p.meshes[5].material]).diffuse.value, RGB(0));
    ASSERT_EQ(p.spheres.size(), 2u);
    ASSERT_EQ(p.lights.size(), 1u);
    EXPECT_EQ(p.camera.width, 512);
    EXPECT_EQ(p.render.spp, 4);
    // The mirrored camera: pbrt's file needs no world mirror, so coordinates are the JSON's.
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(p.camera.position[i], j.camera.position[i], 1e-5);
        EXPECT_NEAR(p.camera.lookAt[i] - p.camera.position[i],
                    normalize(j.camera.lookAt - j.camera.position)[i], 1e-5);
        EXPECT_NEAR(p.camera.up[i], j.camera.up[i], 1e-5);
    }
    EXPECT_EQ(p.camera.fovDeg, j.camera.fovDeg);
    const Light &lp = p.lights[0], &lj = j.lights[0];
    EXPECT_EQ(lp.type(), LightType::Area);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(lp.power()[c], 30.0f, 1e-3);  // "power" 30
    EXPECT_NEAR(lp.area(), lj.area(), 1e-6);
    EXPECT_NEAR(dot(lp.normal(), lj.normal()), 1.0f, 1e-6);
    EXPECT_NEAR(lp.position().y, 1.98f, 1e-6);
    // Spheres and their materials.
    for (int s = 0; s < 2; ++s) {
        EXPECT_NEAR(length(p.spheres[s].center - j.spheres[s].center), 0, 1e-6);
        EXPECT_EQ(p.spheres[s].radius, j.spheres[s].radius);
    }
    // pbrt's smooth conductor of reflectance 0.95 for the JSON's mirror of 0.95 (its Fresnel
    // rises to 1 at grazing angles), its dielectric for the glass.
    const auto& mirror = std::get<ConductorModel>(p.materials[p.spheres[0].material].model);
    EXPECT_EQ(mirror.reflectance->value,
              test::jensen(j.materials[j.spheres[0].material]).specular.value);
    EXPECT_EQ(mirror.roughness.u.value, 0.0f);
    const auto& glass = std::get<DielectricModel>(p.materials[p.spheres[1].material].model);
    EXPECT_EQ(glass.eta, test::jensen(j.materials[j.spheres[1].material]).ior);
    EXPECT_EQ(test::jensen(p.materials[p.meshes[3].material]).diffuse.value,
              RGB(0.63f, 0.065f, 0.05f));
}

TEST(PbrtScene, OtherIntegratorsAreNotReadAndTheWarningNamesNone) {
    // The command line may choose any integrator after loading: the warning must not say the
    // scene renders with the photon mapper.
    std::vector<std::string> w;
    const SceneDescription d = parse(R"(Integrator "volpath" "integer maxdepth" [ 5 ]
        WorldBegin
        LightSource "point" "rgb I" [1 1 1]
        Shape "sphere" "float radius" 1)",
                                     &w);
    EXPECT_EQ(d.render.integrator, Integrator::Sppm);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_EQ(w[0],
              "t.pbrt:1:1: Integrator \"volpath\": only maxdepth is read; --integrator chooses "
              "(default sppm)");
    EXPECT_EQ(d.render.maxDepth, 5);
}

TEST(PbrtScene, MaxDepthBoundsEveryIntegratorAsInPbrt) {
    // pbrt-v4's maxdepth, whatever the integrator, and its default 5 when the file has none:
    // the path length changes the image (volumetric-caustic's fog at 7 against 64).
    const std::string scene = world("");
    EXPECT_EQ(parse("Integrator \"bdpt\" \"integer maxdepth\" [ 7 ]\n" + scene).render.maxDepth, 7);
    EXPECT_EQ(parse(scene).render.maxDepth, 5);
    EXPECT_EQ(parse("Integrator \"path\"\n" + scene).render.maxDepth, 5);
    std::vector<std::string> w;
    EXPECT_EQ(parse("Integrator \"path\" \"integer maxdepth\" 0\n" + scene, &w).render.maxDepth, 1);
    ASSERT_EQ(w.size(), 2u);
    EXPECT_EQ(w[0], "t.pbrt:1:19: maxdepth 0 (emitted light only) renders as maxdepth 1");
    EXPECT_EQ(errorOf("Integrator \"path\" \"integer maxdepth\" -2\n" + scene),
              "t.pbrt:1:19: maxdepth must be >= 0");
}

TEST(PbrtScene, PixelSamplesSetSppAndGatherRaysFollow) {
    // pixelsamples is a path tracer's budget: the photon mapper keeps a pixel's gather rays at
    // 512 (64 at 8 spp, 8 at coffee's 64) unless --gather-rays says otherwise.
    const SceneDescription d =
        parse("Sampler \"sobol\" \"integer pixelsamples\" [ 64 ]\n" + world(""));
    EXPECT_EQ(d.render.spp, 64);
    EXPECT_FALSE(d.render.gatherRays.has_value());
    EXPECT_EQ(d.render.gatherRaysPerHit(), 8);
    EXPECT_EQ(parse("Sampler \"sobol\" \"integer pixelsamples\" 8\n" + world(""))
                  .render.gatherRaysPerHit(),
              64);
}

TEST(PbrtScene, EveryDirective) {
    std::vector<std::string> w;
    SceneDescription d = loadPbrtScene(kPbrtData / "every-directive.pbrt", &w);
    // Nothing approximated (the coateddiffuse disk is pbrt-v4's layered BSDF).
    EXPECT_TRUE(w.empty()) << w.front();

    const RenderSettings& r = d.render;
    EXPECT_EQ(r.filter, PixelFilterDesc::defaults(PixelFilterType::Gaussian));
    EXPECT_EQ(r.integrator, Integrator::Sppm);
    EXPECT_EQ(r.passCount(), 8);
    // The iterations are SPPM's: the same file under --integrator path renders one pass.
    RenderSettings path = r;
    path.integrator = Integrator::Path;
    EXPECT_EQ(path.passCount(), 1);
    EXPECT_EQ(r.photonsPerPass, 5000);
    EXPECT_EQ(r.initialRadius, 0.05f);
    EXPECT_EQ(r.maxDepth, 7);
    EXPECT_EQ(r.seed, 3u);
    EXPECT_EQ(r.spp, 2);
    EXPECT_EQ(d.camera.width, 40);
    EXPECT_EQ(d.camera.height, 30);
    EXPECT_EQ(d.camera.fovDeg, 50);

    // Our world is pbrt's mirrored in x (the LookAt keeps handedness).
    auto near = [](Vec3 a, Vec3 b) { return length(a - b) < 1e-5f; };
    EXPECT_TRUE(near(d.camera.position, {0, 2, -6}));
    ASSERT_EQ(d.lights.size(), 5u);
    EXPECT_EQ(d.lights[0].type(), LightType::Point);
    EXPECT_TRUE(near(d.lights[0].position(), {0, 2, -6}));  // CoordSysTransform "camera"
    EXPECT_EQ(d.lights[1].type(), LightType::Spot);
    RGB spot = d.lights[1].power();  // blackbody of luminance 1 × power 10
    EXPECT_NEAR(0.2126f * spot.r + 0.7152f * spot.g + 0.0722f * spot.b, 10.0f, 1e-3);
    EXPECT_EQ(d.lights[2].type(), LightType::Directional);
    EXPECT_TRUE(near(d.lights[2].direction(), normalize(Vec3(1, -1, -1))));
    EXPECT_EQ(d.lights[3].type(), LightType::Environment);
    EXPECT_EQ(d.lights[4].type(), LightType::Area);
    EXPECT_TRUE(near(d.lights[4].normal(), {0, -1, 0}));  // ReverseOrientation in the includer
    EXPECT_NEAR(d.lights[4].power().r, 4 * 3.14159265f, 1e-4);  // π A L, A = 1

    ASSERT_EQ(d.meshes.size(), 3u);     // floor, disk, lamp
    ASSERT_EQ(d.instances.size(), 2u);  // of the one prototype "tri"
    ASSERT_EQ(d.prototypes.size(), 1u);
    ASSERT_EQ(d.spheres.size(), 2u);  // gold, glass (the interface sphere is no surface)
    auto mat = [&](int i) -> const Material& { return d.materials.at(i); };
    EXPECT_EQ(d.meshes[0].triangles.size(), 2u);
    // A scale texture of constants: folded into a constant.
    EXPECT_EQ(test::jensen(mat(d.meshes[0].material)).diffuse,
              RGBParam(RGB(0.25f, 0.125f, 0.0625f)));
    EXPECT_EQ(d.meshes[1].triangles.size(), 64u);
    Vec3 centre = d.meshes[1].positions.back();  // the fan's centre
    EXPECT_TRUE(near(centre, {-2, 1, 0}));
    const auto& t0 = d.meshes[1].triangles[0];
    Vec3 n = cross(d.meshes[1].positions[t0[1]] - d.meshes[1].positions[t0[0]],
                   d.meshes[1].positions[t0[2]] - d.meshes[1].positions[t0[0]]);
    EXPECT_LT(n.y, 0);  // Rotate 90 about x turned the disk's +z to -y
    EXPECT_EQ(std::get<CoatedDiffuseModel>(mat(d.meshes[1].material).model).reflectance.value,
              RGB(0.4f));
    const TriangleMesh& tri = d.prototypes[0].meshes.at(0);
    EXPECT_TRUE(near(d.instances[0].toWorld.point(tri.positions[1]), {-0.5f, 0.1f, 2}));
    EXPECT_TRUE(
        near(d.instances[1].toWorld.point(tri.positions[1]), {-1.5f, 0.1f, 2}));  // ConcatTransform
    // The mix texture (of constants: the same everywhere).
    EXPECT_EQ(d.textures.evaluate(test::jensen(mat(tri.material)).diffuse, TextureContext{}),
              RGB(0.25f));
    EXPECT_EQ(d.meshes[2].emitter, 4);

    EXPECT_TRUE(near(d.spheres[0].center, {1, 1, 0}));  // TransformBegin/End, Scale 2
    EXPECT_NEAR(d.spheres[0].radius, 0.5f, 1e-6);
    const auto& gold = std::get<ConductorModel>(mat(d.spheres[0].material).model);
    EXPECT_EQ(gold.eta.value, *pbrt::namedSpectrumRgb("metal-Au-eta"));
    EXPECT_TRUE(near(d.spheres[1].center, {0, 0.5f, -1}));  // Import
    EXPECT_EQ(std::get<DielectricModel>(mat(d.spheres[1].material).model).eta, 1.5f);
    // And it renders (SPPM, two passes).
    d.render.passes = 2;
    d.render.photonsPerPass = 2000;
    d.camera.width = d.camera.height = 8;
    Scene scene(std::move(d));
    SppmRenderer sppm(scene);
    SppmState state = sppm.initialState();
    SppmControl control;
    control.passes = 2;
    Stats stats;
    sppm.run(state, control, Progress::Style::Quiet, stats);
    Image image = sppm.image(state);
    EXPECT_GT(test::imageMean(image), 0.0);
}

/// Mean channel average over the columns [x0, x1) of the image.
double columnsMean(const Image& im, int x0, int x1, int channel) {
    double sum = 0;
    for (int y = 0; y < im.height; ++y)
        for (int x = x0; x < x1; ++x) sum += im.at(x, y)[channel];
    return sum / double((x1 - x0) * im.height);
}

TEST(PbrtScene, CornellBoxRendersAsItsJsonTwin) {
    // Both rendered by the path tracer (pixels independent), 16x16 at 64 spp, two seeds each.
    // The difference of two images' means has variance 2 σ²_mean; σ²_mean is estimated from
    // the JSON scene's two seeds: Σ(a − b)² / (2 N²) per image. Tolerance 4 σ of the
    // difference.
    auto renderOf = [](SceneDescription d, uint64_t seed) {
        d.camera.width = d.camera.height = 16;
        d.render.integrator = Integrator::Path;
        d.render.spp = 64;
        d.render.seed = seed;
        Scene scene(std::move(d));
        return render(scene, Progress::Style::Quiet).image;
    };
    SceneDescription pd = loadPbrtScene(kPbrtData / "cornell-box.pbrt", nullptr);
    SceneDescription jd = test::shippedScene("cornell-box.json");
    Image p = renderOf(pd, 7), j1 = renderOf(jd, 11), j2 = renderOf(jd, 12);
    const double n = double(j1.pixels.size());
    double sq = 0;
    for (size_t i = 0; i < j1.pixels.size(); ++i) {
        double d = j1.pixels[i].average() - j2.pixels[i].average();
        sq += d * d;
    }
    double sigmaMean = std::sqrt(sq / 2) / n;
    double tol = 4 * std::sqrt(2.0) * sigmaMean;
    EXPECT_NEAR(test::imageMean(p), test::imageMean(j1), tol);
    // The red wall on the left, the green one on the right, as in the JSON scene.
    EXPECT_GT(columnsMean(p, 0, 4, 0), columnsMean(p, 0, 4, 1));
    EXPECT_GT(columnsMean(p, 12, 16, 1), columnsMean(p, 12, 16, 0));
}

/// Where a sphere at pbrt x = -1 in front of the camera lands on a 100x100 film.
float screenX(const std::string& cameraTransform) {
    SceneDescription d =
        parse(cameraTransform +
              "\nCamera \"perspective\" \"float fov\" 60\n"
              "Film \"rgb\" \"integer xresolution\" 100 \"integer yresolution\" 100\n" +
              world("AttributeBegin Translate -1 0 0 Shape \"sphere\" \"float "
                    "radius\" 0.2 AttributeEnd\n"));
    Camera camera(d.camera);
    std::optional<FilmPoint> fp = camera.project(d.spheres.at(0).center);
    EXPECT_TRUE(fp.has_value());
    return fp ? fp->x : -1;
}

TEST(PbrtScene, ImageOrientationIsPbrts) {
    // pbrt is left-handed: looking along +z with up +y, camera +x (the image's right) is world
    // +x, so x = -1 is on the left of the image.
    EXPECT_LT(screenX("LookAt 0 0 -5  0 0 0  0 1 0"), 40.0f);
    // Looking along -z, world -x is on pbrt's right.
    EXPECT_GT(screenX("LookAt 0 0 5  0 0 0  0 1 0"), 60.0f);
    // The usual "Scale -1 1 1" before LookAt mirrors the image.
    EXPECT_GT(screenX("Scale -1 1 1 LookAt 0 0 -5  0 0 0  0 1 0"), 60.0f);
    // Up is up: a sphere above the axis is in the top half (film y grows downward).
    SceneDescription d = parse("LookAt 0 0 -5  0 0 0  0 1 0 Camera \"perspective\"\n" +
                               world("Translate 0 1 0 Shape \"sphere\" \"float radius\" 0.2"));
    EXPECT_LT(Camera(d.camera).project(d.spheres.at(0).center)->y, d.camera.height / 2.0f);
}

TEST(PbrtScene, ThinLens) {
    SceneDescription d = parse(
        "Scale 2 2 2 LookAt 0 0 -5  0 0 0  0 1 0\n"
        "Camera \"perspective\" \"float lensradius\" 0.1 "
        "\"float focaldistance\" 4\n" +
        world(""));
    // Camera-space lengths; the Scale 2 applied to world->camera halves them in the world.
    EXPECT_NEAR(d.camera.lensRadius, 0.05f, 1e-6);
    EXPECT_NEAR(d.camera.focalDistance, 2.0f, 1e-6);
    EXPECT_EQ(parse("Camera \"perspective\"\n" + world("")).camera.lensRadius, 0.0f);
}

TEST(PbrtScene, ImageOrientationRendered) {
    // A white sphere on pbrt's left under a spot from the camera: the left half is brighter.
    SceneDescription d = parse(
        "LookAt 0 0 -5  0 0 0  0 1 0 Camera \"perspective\" \"float fov\" 40\n"
        "Film \"rgb\" \"integer xresolution\" 16 \"integer yresolution\" 16\n"
        "WorldBegin LightSource \"point\" \"point3 from\" [0 0 -5] \"rgb I\" [20 20 20]\n"
        "Translate -1 0 0 Shape \"sphere\" \"float radius\" 0.6\n");
    d.render.integrator = Integrator::Path;
    d.render.spp = 4;
    Scene scene(std::move(d));
    Image im = render(scene, Progress::Style::Quiet).image;
    EXPECT_GT(columnsMean(im, 0, 8, 1), 10 * columnsMean(im, 8, 16, 1) + 1e-3);
}

TEST(PbrtScene, IncludeIsRelativeToTheIncludingFile) {
    TempDir dir;
    dir.write("sub/light.pbrt",
              "LightSource \"point\" \"point3 from\" [0 1 0]\nInclude \"shape.pbrt\"\n");
    dir.write("sub/shape.pbrt", "Shape \"sphere\"\n");
    fs::path main = dir.write("main.pbrt", "WorldBegin\nImport \"sub/light.pbrt\"\n");
    SceneDescription d = loadPbrtScene(main, nullptr);
    EXPECT_EQ(d.lights.size(), 1u);
    EXPECT_EQ(d.spheres.size(), 1u);
}

TEST(PbrtScene, IncludeCycleAndMissingFileAreErrorsAtTheInclude) {
    TempDir dir;
    fs::path a = dir.write("a.pbrt", "WorldBegin\nInclude \"b.pbrt\"\n");
    dir.write("b.pbrt", "\n  Include \"a.pbrt\"\n");
    try {
        loadPbrtScene(a, nullptr);
        FAIL();
    } catch (const Error& e) {
        std::string what = e.what();
        EXPECT_EQ(e.loc().file, (dir.path() / "b.pbrt").string());
        EXPECT_EQ(e.loc().line, 2);
        EXPECT_NE(what.find("Include cycle"), std::string::npos) << what;
    }
    fs::path m = dir.write("m.pbrt", "WorldBegin\nInclude \"nope.pbrt\"\n");
    try {
        loadPbrtScene(m, nullptr);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.loc().line, 2);
        EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
    }
}

TEST(PbrtScene, PlyMeshesResolveFromTheIncludingFileOrTheMainFile) {
    TempDir dir;
    fs::copy_file(fs::path(PM_SOURCE_DIR) / "tests/data/ply/quad_uv.ply", dir.path() / "roof.ply");
    // pbrt-v4 resolves paths against the main file's directory: "roof.ply" from sub/ is found
    // there.
    dir.write("sub/geometry.pbrt",
              "Translate 0 0 1\nShape \"plymesh\" \"string filename\" \"roof.ply\"");
    fs::path main = dir.write("main.pbrt", world("Include \"sub/geometry.pbrt\"\n"));
    SceneDescription d = loadPbrtScene(main, nullptr);
    ASSERT_EQ(d.meshes.size(), 2u);
    EXPECT_EQ(d.meshes[1].positions.size(), 5u);
    EXPECT_EQ(d.meshes[1].triangles.size(), 3u);
    EXPECT_EQ(d.meshes[1].positions[1], Vec3(-1, 0, 1));  // translated, x mirrored into ours

    fs::path missing =
        dir.write("missing.pbrt", world("Shape \"plymesh\" \"string filename\" \"no.ply\""));
    try {
        loadPbrtScene(missing, nullptr);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.loc().line, 4);
        EXPECT_EQ(e.loc().column, 17);
        EXPECT_NE(std::string(e.what()).find("no.ply"), std::string::npos) << e.what();
    }
}

TEST(PbrtScene, MaterialsMapToPbrtV4Models) {
    std::vector<std::string> w;
    SceneDescription d = parse(world(R"(
        Texture "grey" "spectrum" "constant" "rgb value" [0.2 0.3 0.4]
        Texture "r" "float" "constant" "float value" 0.09
        Material "diffuse" "texture reflectance" "grey"
        Shape "sphere"
        Material "conductor" "spectrum eta" "metal-Au-eta" "spectrum k" "metal-Au-k" "texture roughness" "r"
        Shape "sphere"
        Material "conductor" "rgb eta" [0.2 0.2 0.2] "rgb k" [3 3 3] "float uroughness" 0.1 "float vroughness" 0.4 "bool remaproughness" false
        Shape "sphere"
        Material "dielectric" "float eta" 1.33 "float roughness" 0.2
        Shape "sphere"
        Material "coateddiffuse" "rgb reflectance" [0.5 0.5 0.5] "float roughness" 0 "float thickness" 0.2 "rgb albedo" [0.3 0.3 0.3] "integer maxdepth" 30
        Shape "sphere"
        Material "thindielectric"
        Shape "sphere"
        Material "diffusetransmission" "rgb transmittance" [0.5 0.4 0.3] "float scale" 2
        Shape "sphere"
        Material "conductor"
        Shape "sphere"
        Material "dielectric" "spectrum eta" "glass-BK7"
        Shape "sphere"
        Material "interface"
        Shape "sphere"
    )"),
                               &w);
    ASSERT_EQ(d.spheres.size(), 9u);  // the interface shape is no surface
    auto m = [&](int s) { return d.materials[d.spheres[s].material].model; };
    EXPECT_EQ(std::get<JensenModel>(m(0)).diffuse.value, RGB(0.2f, 0.3f, 0.4f));
    const auto gold = std::get<ConductorModel>(m(1));
    EXPECT_EQ(gold.eta.value, *pbrt::namedSpectrumRgb("metal-Au-eta"));
    EXPECT_EQ(gold.k.value, *pbrt::namedSpectrumRgb("metal-Au-k"));
    EXPECT_FALSE(gold.reflectance);
    EXPECT_EQ(gold.roughness.u.value, 0.09f);  // the float texture's value, remapped at a hit
    EXPECT_TRUE(gold.roughness.remap);
    const auto rgb = std::get<ConductorModel>(m(2));
    EXPECT_EQ(rgb.k.value, RGB(3));
    EXPECT_EQ(rgb.roughness.u.value, 0.1f);
    EXPECT_EQ(rgb.roughness.v.value, 0.4f);
    EXPECT_FALSE(rgb.roughness.remap);
    const auto water = std::get<DielectricModel>(m(3));
    EXPECT_EQ(water.eta, 1.33f);
    EXPECT_EQ(water.roughness.u.value, 0.2f);
    const auto coated = std::get<CoatedDiffuseModel>(m(4));
    EXPECT_EQ(coated.reflectance.value, RGB(0.5f));
    EXPECT_EQ(coated.coat.eta, 1.5f);
    EXPECT_EQ(coated.coat.thickness.value, 0.2f);
    EXPECT_EQ(coated.coat.albedo.value, RGB(0.3f));
    EXPECT_EQ(coated.coat.g.value, 0.0f);
    EXPECT_EQ(coated.coat.maxDepth, 30);
    EXPECT_EQ(coated.coat.nSamples, 1);
    EXPECT_EQ(std::get<ThinDielectricModel>(m(5)).eta, 1.5f);
    const auto leaf = std::get<DiffuseTransmissionModel>(m(6));
    EXPECT_EQ(leaf.reflectance.value, RGB(0.25f));  // pbrt's default
    EXPECT_EQ(leaf.transmittance.value, RGB(0.5f, 0.4f, 0.3f));
    EXPECT_EQ(leaf.scale, 2.0f);
    EXPECT_EQ(std::get<ConductorModel>(m(7)).eta.value, *pbrt::namedSpectrumRgb("metal-Cu-eta"));
    EXPECT_NEAR(std::get<DielectricModel>(m(8)).eta, 1.5185f, 1e-4f);  // BK7 at 550 nm
    EXPECT_EQ(std::get<JensenModel>(d.materials[d.meshes[0].material].model).diffuse.value,
              RGB(0.5f));  // pbrt's default
    // Only the glass's dispersion is an approximation.
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("dispersion is not rendered"), std::string::npos) << w[0];
}

TEST(PbrtScene, CoatedConductorTakesPbrtV4sNames) {
    std::vector<std::string> w;
    SceneDescription d = parse(world(R"(
        Material "coatedconductor" "float interface.eta" 1.4 "float interface.roughness" 0.1 "spectrum conductor.eta" "metal-Au-eta" "spectrum conductor.k" "metal-Au-k" "float conductor.uroughness" 0.2 "float g" 0.5 "integer nsamples" 2
        Shape "sphere"
        Material "coatedconductor" "rgb reflectance" [0.9 0.6 0.3]
        Shape "sphere"
    )"),
                               &w);
    ASSERT_EQ(d.spheres.size(), 2u);
    const auto gold = std::get<CoatedConductorModel>(d.materials[d.spheres[0].material].model);
    EXPECT_EQ(gold.coat.eta, 1.4f);
    EXPECT_EQ(gold.coat.roughness.u.value, 0.1f);
    EXPECT_EQ(gold.conductor.eta.value, *pbrt::namedSpectrumRgb("metal-Au-eta"));
    EXPECT_EQ(gold.conductor.roughness.u.value, 0.2f);
    EXPECT_EQ(gold.conductor.roughness.v.value, 0.0f);
    EXPECT_EQ(gold.coat.g.value, 0.5f);
    EXPECT_EQ(gold.coat.nSamples, 2);
    // pbrt-v4's "reflectance" (not "conductor.reflectance"); copper and smooth by default.
    const auto tinted = std::get<CoatedConductorModel>(d.materials[d.spheres[1].material].model);
    ASSERT_TRUE(tinted.conductor.reflectance);
    EXPECT_EQ(tinted.conductor.reflectance->value, RGB(0.9f, 0.6f, 0.3f));
    EXPECT_EQ(tinted.coat.eta, 1.5f);
    EXPECT_TRUE(d.materials[d.spheres[1].material].mayBeSpecular(d.materials));
}

TEST(PbrtScene, CoatedMaterialsTakeTextures) {
    // Each textured parameter of the coat, the diffuse base and the conductor stays a texture
    // (looked up at each hit), with no approximation warning.
    std::vector<std::string> w;
    SceneDescription d = parse(world(R"(
        Texture "c" "spectrum" "checkerboard" "rgb tex1" [0.1 0.2 0.3] "rgb tex2" [0.9 0.9 0.9]
        Texture "f" "float" "checkerboard" "float tex1" 0.1 "float tex2" 0.3
        Material "coateddiffuse" "texture reflectance" "c" "texture roughness" "f" "texture thickness" "f" "texture albedo" "c" "texture g" "f"
        Shape "sphere"
        Material "coatedconductor" "texture interface.roughness" "f" "texture conductor.eta" "c" "texture conductor.k" "c" "texture conductor.roughness" "f"
        Shape "sphere"
        Material "coatedconductor" "texture reflectance" "c"
        Shape "sphere"
    )"),
                               &w);
    EXPECT_TRUE(w.empty()) << (w.empty() ? "" : w[0]);
    ASSERT_EQ(d.spheres.size(), 3u);
    auto model = [&](size_t i) { return d.materials[d.spheres[i].material].model; };
    TextureContext at;
    at.uv = Vec2(0.25f, 0.25f);  // the checkerboards' tex1
    auto expectFloat = [&](const FloatParam& p) {
        ASSERT_FALSE(p.isConstant());
        EXPECT_NEAR(d.textures.evaluate(p, at), 0.1f, 1e-6f);
    };
    auto expectColour = [&](const RGBParam& p) {
        ASSERT_FALSE(p.isConstant());
        EXPECT_EQ(d.textures.evaluate(p, at), RGB(0.1f, 0.2f, 0.3f));
    };
    const auto diffuse = std::get<CoatedDiffuseModel>(model(0));
    expectColour(diffuse.reflectance);
    expectFloat(diffuse.coat.roughness.u);
    expectFloat(diffuse.coat.roughness.v);
    expectFloat(diffuse.coat.thickness);
    expectColour(diffuse.coat.albedo);
    expectFloat(diffuse.coat.g);
    const auto metal = std::get<CoatedConductorModel>(model(1));
    expectFloat(metal.coat.roughness.u);
    expectColour(metal.conductor.eta);
    expectColour(metal.conductor.k);
    expectFloat(metal.conductor.roughness.u);
    const auto tinted = std::get<CoatedConductorModel>(model(2));
    ASSERT_TRUE(tinted.conductor.reflectance);
    expectColour(*tinted.conductor.reflectance);
}

TEST(PbrtScene, MixPicksNamedMaterialsByAmount) {
    SceneDescription d = parse(world(R"(
        MakeNamedMaterial "a" "string type" "diffuse"
        MakeNamedMaterial "b" "string type" "conductor"
        MakeNamedMaterial "ab" "string type" "mix" "string materials" ["a" "b"] "float amount" 0.3
        NamedMaterial "ab"
        Shape "sphere"
    )"));
    const MixModel& mix = std::get<MixModel>(d.materials[d.spheres.at(0).material].model);
    EXPECT_TRUE(d.materials[mix.materials[0]].jensen());
    EXPECT_TRUE(std::holds_alternative<ConductorModel>(d.materials[mix.materials[1]].model));
    EXPECT_EQ(mix.amount.value, 0.3f);
    EXPECT_EQ(
        errorOf(world(R"(MakeNamedMaterial "m" "string type" "mix" "string materials" ["a" "b"])")),
        "t.pbrt:4:43: mix: undefined named material \"a\"");
}

TEST(PbrtScene, PbrtV3MaterialsMapExactlyOrWithAWarning) {
    std::vector<std::string> w;
    SceneDescription d = parse(world(R"(
        Material "matte" "rgb Kd" [0.1 0.2 0.3]
        Shape "sphere"
        Material "glass" "float index" 1.4
        Shape "sphere"
        Material "plastic" "rgb Kd" [0.8 0.8 0.8] "rgb Ks" [0.4 0.4 0.4] "float roughness" 0.01
        Shape "sphere"
        Material "metal"
        Shape "sphere"
        Material "mirror"
        Shape "sphere"
    )"),
                               &w);
    auto m = [&](int s) { return d.materials[d.spheres.at(s).material].model; };
    EXPECT_EQ(std::get<JensenModel>(m(0)).diffuse.value, RGB(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(std::get<DielectricModel>(m(1)).eta, 1.4f);
    // Kd + Ks = 1.2 would reflect more than arrives: both scaled by 1 / 1.2.
    const auto plastic = std::get<JensenModel>(m(2));
    EXPECT_NEAR(plastic.diffuse.value.r, 0.8f / 1.2f, 1e-6);
    EXPECT_NEAR(plastic.glossy.value.r, 0.4f / 1.2f, 1e-6);
    EXPECT_NEAR(plastic.exponent.value, 198.0f, 1e-2);
    EXPECT_EQ(std::get<ConductorModel>(m(3)).roughness.u.value, 0.01f);  // v3's default
    EXPECT_EQ(std::get<JensenModel>(m(4)).specular.value, RGB(0.9f));
    ASSERT_EQ(w.size(), 2u);  // plastic, and its scaling
    EXPECT_NE(w[0].find("t.pbrt:9:9: pbrt-v3 material \"plastic\""), std::string::npos) << w[0];
}

TEST(PbrtScene, ShapesAndInstances) {
    SceneDescription d = parse(world(R"(
        Shape "disk" "float radius" 2
        Shape "disk" "float radius" 2 "float innerradius" 1
        ObjectBegin "pair"
          Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "normal N" [0 0 1 0 0 1 0 0 1]
          Translate 3 0 0
          Shape "sphere" "float radius" 0.5
        ObjectEnd
        Translate 0 10 0
        ObjectInstance "pair"
        Translate 0 10 0
        Scale 2 2 2
        ObjectInstance "pair"
    )"));
    ASSERT_EQ(d.meshes.size(), 3u);  // floor, 2 disks
    EXPECT_EQ(d.meshes[1].triangles.size(), size_t(64));
    EXPECT_EQ(d.meshes[2].triangles.size(), size_t(128));
    // The object once, placed twice (tests/instancing_test.cpp renders instances).
    ASSERT_EQ(d.prototypes.size(), 1u);
    ASSERT_EQ(d.prototypes[0].meshes.size(), 1u);
    EXPECT_EQ(d.prototypes[0].meshes[0].normals.size(), 3u);
    ASSERT_EQ(d.prototypes[0].spheres.size(), 1u);
    ASSERT_EQ(d.instances.size(), 2u);
    const Sphere& s = d.prototypes[0].spheres[0];
    // x mirrored into our world.
    EXPECT_NEAR(length(d.instances[0].toWorld.point(s.center) - Vec3(-3, 10, 0)), 0, 1e-5);
    EXPECT_NEAR(length(d.instances[1].toWorld.point(s.center) - Vec3(-6, 20, 0)), 0, 1e-5);
    EXPECT_NEAR(s.radius, 0.5f, 1e-6);
    EXPECT_NEAR(d.instances[1].toWorld.det(), -8.0f, 1e-5);  // Scale 2, and the mirror
}

TEST(PbrtScene, LightsAndTheirUnits) {
    SceneDescription d = parse(R"(WorldBegin
        LightSource "point" "rgb I" [1 2 3] "float scale" 2
        LightSource "point" "float power" 100
        LightSource "spot" "point3 from" [0 5 0] "point3 to" [0 0 0] "float coneangle" 30
            "float conedeltaangle" 0 "blackbody I" 3000
        LightSource "distant" "point3 from" [0 1 0] "point3 to" [0 0 0] "rgb L" [2 2 2]
        Shape "sphere"
    )");
    ASSERT_EQ(d.lights.size(), 4u);
    const float pi = 3.14159265f;
    EXPECT_NEAR(d.lights[0].power().b, 4 * pi * 6, 1e-3);  // Φ = 4π I scale
    EXPECT_NEAR(d.lights[1].power().g, 100, 1e-3);
    EXPECT_EQ(d.lights[2].type(), LightType::Spot);
    EXPECT_NEAR(d.lights[2].direction().y, -1, 1e-6);
    EXPECT_NEAR(d.lights[2].cosHalfAngle(), std::cos(30 * pi / 180), 1e-6);
    EXPECT_GT(d.lights[2].power().r, d.lights[2].power().b);  // 3000 K is warm
    EXPECT_EQ(d.lights[3].type(), LightType::Directional);
    EXPECT_NEAR(d.lights[3].direction().y, -1, 1e-6);
}

TEST(PbrtScene, SpotFalloffIsPbrts) {
    // pbrt-v4's spot: I by a smoothstep in cos θ from cos(coneangle − conedeltaangle) to
    // cos(coneangle); "power" divides by k_e = 2π ((1 − cos_start) + (cos_start − cos_end) / 2).
    SceneDescription d = parse(R"(WorldBegin
        LightSource "spot" "point3 from" [0 5 0] "point3 to" [0 0 0] "float coneangle" 30
            "float conedeltaangle" 10 "rgb I" [2 2 2]
        LightSource "spot" "float power" 50
        Shape "sphere"
    )");
    ASSERT_EQ(d.lights.size(), 2u);
    const float deg = 3.14159265f / 180;
    const Light& spot = d.lights[0];
    const double ke =
        2 * 3.14159265 * ((1 - std::cos(20 * deg)) + (std::cos(20 * deg) - std::cos(30 * deg)) / 2);
    EXPECT_NEAR(spot.power().g, 2 * ke, 1e-4);
    EXPECT_EQ(spot.spotFalloff(std::cos(19 * deg)), 1.0f);
    const float t =
        (std::cos(25 * deg) - std::cos(30 * deg)) / (std::cos(20 * deg) - std::cos(30 * deg));
    EXPECT_NEAR(spot.spotFalloff(std::cos(25 * deg)), t * t * (3 - 2 * t), 1e-5);
    EXPECT_EQ(spot.spotFalloff(std::cos(30.01f * deg)), 0.0f);
    EXPECT_NEAR(d.lights[1].power().g, 50, 1e-3);  // power is what leaves, falloff included
}

TEST(PbrtScene, PixelFilterIsRead) {
    // pbrt-v4's default when the file names none: Gaussian, radius 1.5, σ 0.5.
    EXPECT_EQ(parse(world("")).render.filter, PixelFilterDesc::defaults(PixelFilterType::Gaussian));
    std::vector<std::string> w;
    SceneDescription d =
        parse("PixelFilter \"mitchell\" \"float xradius\" 1.5 \"float B\" 0.5\n" + world(""), &w);
    EXPECT_TRUE(w.empty());
    EXPECT_EQ(d.render.filter.type, PixelFilterType::Mitchell);
    EXPECT_EQ(d.render.filter.radius, Vec2(1.5f, 2));
    EXPECT_EQ(d.render.filter.b, 0.5f);
    EXPECT_NEAR(d.render.filter.c, 1 / 3.0f, 1e-7f);
    d = parse("PixelFilter \"triangle\" \"float xradius\" 1 \"float yradius\" 1\n" + world(""));
    EXPECT_EQ(d.render.filter.radius, Vec2(1, 1));
    d = parse("PixelFilter \"sinc\" \"float tau\" 2\n" + world(""));
    EXPECT_EQ(d.render.filter.tau, 2.0f);
    EXPECT_EQ(d.render.filter.radius, Vec2(4, 4));
    EXPECT_EQ(
        errorOf("PixelFilter \"lanczos\"\n" + world("")),
        "t.pbrt:1:1: PixelFilter \"lanczos\": unknown filter (known: box, gaussian, mitchell, "
        "sinc, triangle)");
    EXPECT_EQ(errorOf("PixelFilter \"gaussian\" \"float sigma\" -1\n" + world("")),
              "t.pbrt:1:24: PixelFilter \"gaussian\": sigma must be a finite number > 0, got -1");
    EXPECT_EQ(errorOf("PixelFilter \"box\" \"float yradius\" 0\n" + world("")),
              "t.pbrt:1:19: PixelFilter \"box\": yradius must be in (0, 16] pixels, got 0");
    EXPECT_EQ(errorOf(world("PixelFilter \"box\"")),
              "t.pbrt:4:1: PixelFilter is not allowed after WorldBegin");
}

TEST(PbrtScene, EmissiveShapesAndTheEnvironment) {
    SceneDescription d = parse(R"(WorldBegin
        LightSource "infinite" "rgb L" [0.5 1 2] "float scale" 2
        AttributeBegin
          AreaLightSource "diffuse" "rgb L" [1 1 1] "float power" 50 "bool twosided" true
          Shape "disk" "float radius" 0.5
        AttributeEnd
        AttributeBegin
          AreaLightSource "diffuse" "blackbody L" 6500 "float scale" 3
          Translate 0 2 0
          Shape "sphere" "float radius" 0.25
        AttributeEnd
        Shape "sphere" "float radius" 0.1
    )");
    ASSERT_EQ(d.lights.size(), 3u);
    EXPECT_EQ(d.lights[0].type(), LightType::Environment);
    // Power of a two-sided emitter: pbrt's k_e = 2 π A, so Φ over both sides is `power`.
    EXPECT_EQ(d.lights[1].type(), LightType::Area);
    EXPECT_TRUE(d.lights[1].twoSided());
    EXPECT_NEAR(d.lights[1].power().g, 50, 0.05);
    ASSERT_EQ(d.meshes.size(), 1u);
    EXPECT_EQ(d.meshes[0].emitter, 1);
    // The sphere: Φ = π · 4π r² · L with L of luminance 3.
    ASSERT_EQ(d.spheres.size(), 2u);
    EXPECT_EQ(d.spheres[0].emitter, 2);
    EXPECT_EQ(d.spheres[1].emitter, -1);
    RGB phi = d.lights[2].power();
    const double pi = 3.14159265358979;
    EXPECT_NEAR(0.2126 * phi.r + 0.7152 * phi.g + 0.0722 * phi.b, pi * 4 * pi * 0.0625 * 3, 1e-2);
}

TEST(PbrtScene, AreaLightSideFollowsReverseOrientation) {
    // Wound with normal +y; ReverseOrientation makes it emit downward.
    const std::string quad =
        "Shape \"trianglemesh\" \"point3 P\" [0 1 0  0 1 1  1 1 1  1 1 0] \"integer indices\" [0 1 "
        "2 0 2 3]";
    auto normalY = [&](const std::string& pre) {
        SceneDescription d =
            parse("WorldBegin AttributeBegin " + pre + " AreaLightSource \"diffuse\" " + quad +
                  " AttributeEnd Shape \"sphere\"");
        return d.lights.at(0).normal().y;
    };
    EXPECT_NEAR(normalY(""), 1, 1e-6);
    EXPECT_NEAR(normalY("ReverseOrientation"), -1, 1e-6);
    // A handedness-swapping transform does not turn the light (pbrt flips the normal back).
    EXPECT_NEAR(normalY("Scale 1 1 -1"), 1, 1e-6);
}

TEST(PbrtScene, AreaLightFacingPbrtsPlusXFacesOurMinusX) {
    // Wound with normal +x in pbrt's world; the mirror into ours (x -> -x) must turn the
    // emitting side with the geometry, not only move the vertices.
    SceneDescription d = parse(
        "WorldBegin AreaLightSource \"diffuse\" Shape \"trianglemesh\" \"point3 P\" "
        "[1 0 0  1 1 0  1 0 1]");
    ASSERT_EQ(d.lights.size(), 1u);
    EXPECT_NEAR(d.lights[0].normal().x, -1, 1e-6);
    EXPECT_NEAR(d.meshes.at(0).positions[0].x, -1, 1e-6);
}

TEST(PbrtScene, UnsupportedStatementsWarnWithTheirPlace) {
    std::vector<std::string> w;
    parse(world("Shape \"cylinder\"\n"
                "Shape \"sphere\" \"float zmax\" 0.5\n"
                "Shape \"sphere\" \"float wobble\" 0.5\n"),
          &w);
    ASSERT_EQ(w.size(), 3u);
    EXPECT_EQ(w[0].rfind("t.pbrt:4:1: shape \"cylinder\" is not supported", 0), 0u) << w[0];
    EXPECT_EQ(w[1].rfind("t.pbrt:5:1: partial sphere", 0), 0u) << w[1];
    EXPECT_EQ(w[2], "t.pbrt:6:16: Shape \"sphere\": parameter \"float wobble\" is ignored");
    EXPECT_EQ(errorOf(world("Shape \"cylinder\""), true),
              "t.pbrt:4:1: shape \"cylinder\" is not supported: shape ignored (an error under "
              "--strict)");
}

TEST(PbrtScene, BadInputIsAnErrorAtItsPlace) {
    EXPECT_EQ(errorOf(world("Sphere \"x\"")), "t.pbrt:4:1: unknown directive 'Sphere'");
    EXPECT_EQ(errorOf(world("AttributeEnd")),
              "t.pbrt:4:1: AttributeEnd without a matching AttributeBegin");
    EXPECT_EQ(errorOf(world("AttributeBegin TransformEnd")),
              "t.pbrt:4:16: TransformEnd closes the AttributeBegin at t.pbrt:4:1");
    EXPECT_EQ(errorOf(world("Shape \"sphere\" \"string radius\" \"big\"")),
              "t.pbrt:4:16: parameter 'radius' must be float, not string");
    EXPECT_EQ(errorOf(world("NamedMaterial \"nope\"")),
              "t.pbrt:4:1: undefined named material \"nope\"");
    EXPECT_EQ(errorOf(world("Shape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] "
                            "\"integer indices\" [0 1 3]")),
              "t.pbrt:4:53: \"indices\": vertex index 3 out of range (the mesh has 3 vertices)");
    EXPECT_EQ(errorOf("Shape \"sphere\""), "t.pbrt:1:1: Shape is only allowed after WorldBegin");
    EXPECT_EQ(errorOf(""),
              "t.pbrt: no WorldBegin: the file describes no scene (Camera, then "
              "WorldBegin, then shapes and lights)");
    EXPECT_EQ(errorOf("WorldBegin Shape \"sphere\""),
              "t.pbrt: no lights: there is nothing to render");
    EXPECT_EQ(errorOf(world("Translate 1 2")),
              "t.pbrt:4:1: Translate: expected a number, got the end of the file");
}

TEST(PbrtScene, CoordinatesBeyondTheLimitAreErrorsAtTheirPlace) {
    // Finite, but rays from them abort Embree (scene/coordinate_limit.h). The CTM or an
    // instance transform can make them from small numbers: then the directive is the place.
    const std::string beyond = " is beyond ±1e17, the largest coordinate a scene can have";
    EXPECT_EQ(errorOf(world("Shape \"trianglemesh\" \"point3 P\" [0 0 0 1e22 0 0 0 1 0]"))
                  .rfind("t.pbrt:4:22: \"P\": a vertex at (1e+22, 0, 0)" + beyond, 0),
              0u);
    EXPECT_EQ(errorOf(world("Scale 1e20 1e20 1e20 Shape \"sphere\""))
                  .rfind("t.pbrt:4:22: Shape \"sphere\": the sphere at (0, 0, 0) of radius 1e+20" +
                             beyond,
                         0),
              0u);
    EXPECT_EQ(
        errorOf(world("Translate 0 0 1e20 Shape \"trianglemesh\" \"point3 P\" "
                      "[0 0 0 1 0 0 0 1 0]"))
            .rfind("t.pbrt:4:20: Shape \"trianglemesh\": a vertex at (0, 0, 1e+20)" + beyond, 0),
        0u);
    EXPECT_EQ(errorOf(world("ObjectBegin \"a\" Shape \"sphere\" ObjectEnd\n"
                            "Translate 0 1e20 0 ObjectInstance \"a\""))
                  .rfind("t.pbrt:5:20: ObjectInstance \"a\": the corner (-1, 1e+20, -1) of the "
                         "object's box" +
                             beyond,
                         0),
              0u);
    EXPECT_EQ(errorOf("LookAt 0 0 1e22  0 0 0  0 1 0\nCamera \"perspective\"\n" + world(""))
                  .rfind("t.pbrt:2:1: Camera: the camera position (0, 0, 1e+22)" + beyond, 0),
              0u);
    EXPECT_EQ(errorOf("Camera \"perspective\" \"float lensradius\" 1e30\n" + world(""))
                  .rfind("t.pbrt:1:22: Camera: the lens radius 1e+30" + beyond, 0),
              0u);
    EXPECT_EQ(
        errorOf(world("LightSource \"point\" \"point3 from\" [0 1e22 0]"))
            .rfind("t.pbrt:4:1: LightSource \"point\": the position (0, 1e+22, 0)" + beyond, 0),
        0u);
    EXPECT_EQ(
        errorOf(world("Scale 1e18 1 1 LightSource \"spot\" \"point3 from\" [1 0 0]"))
            .rfind("t.pbrt:4:16: LightSource \"spot\": the position (-1e+18, 0, 0)" + beyond, 0),
        0u);
}

TEST(PbrtScene, DirectionsOfAnyScaleAreUnitVectors) {
    // A camera transform that scales by 1e30, a distant light from 0 to 1e30: normalize()
    // alone gave 0 (their squares overflow a float), then NaN rays into Embree.
    const SceneDescription d =
        parse("Scale 1e-30 1e-30 1e-30 LookAt 0 0 5  0 0 0  0 1 0\nCamera \"perspective\"\n" +
              world("LightSource \"distant\" \"point3 to\" [0 -1e30 0]\n"
                    "LightSource \"spot\" \"point3 to\" [0 1e-30 0]"));
    EXPECT_EQ(d.lights.at(1).direction(), Vec3(0, -1, 0));
    EXPECT_EQ(d.lights.at(2).direction(), Vec3(0, 1, 0));
    EXPECT_NEAR(d.camera.position.z, 5, 1e-5f);
    const Ray r = Camera(d.camera).generateRay(640, 360);
    EXPECT_NEAR(r.d.z, -1, 1e-5f) << r.d.x << " " << r.d.y << " " << r.d.z;
}

}  // namespace
}  // namespace pm
