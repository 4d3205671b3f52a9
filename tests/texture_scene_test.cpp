// Textures in scenes: the JSON "textures" object and materials naming them, an image texture
// rendered on a quad (red on the left where the image's left half is red), alpha cut-outs seen
// alike by camera and shadow rays, bump and normal maps bending the shading normal by their
// closed forms, OBJ/MTL maps, and the errors for bad textures.
#include <gtest/gtest.h>
#include <stb/stb_image_write.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "expect_error.h"
#include "io/scene_json.h"
#include "render/memory_estimate.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "scene/shading_point.h"
#include "temp_dir.h"
#include "test_scenes.h"

namespace pm {
namespace {

namespace fs = std::filesystem;

class TextureScene : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = test::freshTestDirectory("pm-texture-scene");
        // 2 × 1: red on the left, green on the right (8-bit sRGB codes 255 decode to 1).
        const unsigned char half[] = {255, 0, 0, 0, 255, 0};
        ASSERT_TRUE(stbi_write_png((dir_ / "half.png").c_str(), 2, 1, 3, half, 6));
        // A normal map of one texel (linear codes): n ∝ (2·218/255 − 1, 2·128/255 − 1, same).
        const unsigned char tilted[] = {218, 128, 218};
        ASSERT_TRUE(stbi_write_png((dir_ / "normal.png").c_str(), 1, 1, 3, tilted, 3));
    }
    void TearDown() override { fs::remove_all(dir_); }

    /// A scene of one 2 × 2 quad in the plane z = 0 facing the camera at z = 3 (u along +x,
    /// v along +y), its material `material`, with `textures` and extra `shapes`.
    SceneDescription scene(const std::string& textures, const std::string& material,
                           const std::string& quadExtra = "", const std::string& shapes = "") {
        return parseScene(R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0],
            "up": [0, 1, 0], "fov": 30, "width": 16, "height": 16},
            "textures": {)" + textures +
                              R"(},
            "materials": {"m": )" +
                              material +
                              R"(, "grey": {"diffuse": [0.5, 0.5, 0.5]}},
            "shapes": [{"type": "quad", "corner": [-1, -1, 0], "edge1": [2, 0, 0],
                        "edge2": [0, 2, 0], "material": "m")" +
                              quadExtra + "}" + shapes + R"(],
            "lights": [{"type": "point", "position": [0, 0, 2], "power": [20, 20, 20]}]})",
                          "t.json", dir_, nullptr);
    }

    /// The error message parsing `scene(...)` throws.
    std::string errorOf(const std::string& textures, const std::string& material,
                        const std::string& quadExtra = "") {
        return test::errorMessage([&] { scene(textures, material, quadExtra); });
    }

    fs::path dir_;
};

/// The shading point where the ray from (x, y, 3) straight down -z meets the scene.
std::optional<ShadingPoint> shadeAt(const Scene& scene, float x, float y) {
    SurfaceHit hit;
    if (!scene.intersect(Ray{Vec3(x, y, 3), Vec3(0, 0, -1), 0}, hit)) return std::nullopt;
    return ShadingPoint(scene, hit, Vec3(0, 0, 1), TransportMode::Radiance);
}

TEST_F(TextureScene, JsonTexturesAreLookedUpAtTheHit) {
    // A checkerboard of 2 × 2 squares over the quad, a scale of it, and a float texture for
    // the exponent.
    const Scene s(scene(R"("checks": {"type": "checkerboard", "tex1": [0.1, 0.1, 0.1],
                                     "tex2": [0.9, 0.9, 0.9], "uscale": 2, "vscale": 2},
                           "dim": {"type": "scale", "tex": "checks", "scale": 0.5},
                           "n": {"type": "bilerp", "v00": 10, "v10": 30, "v01": 10, "v11": 30})",
                        R"({"diffuse": "dim", "glossy": [0.1, 0.1, 0.1], "exponent": "n"})"));
    const JensenModel& m = test::jensen(s.materials().at(0));
    ASSERT_FALSE(m.diffuse.isConstant());
    ASSERT_FALSE(m.exponent.isConstant());
    TextureContext c;
    c.uv = Vec2(0.25f, 0.25f);  // s, t = 0.5: ⌊s⌋ + ⌊t⌋ = 0, tex1
    EXPECT_NEAR(s.textures().evaluate(m.diffuse, c).g, 0.05f, 1e-6f);
    c.uv = Vec2(0.75f, 0.25f);  // ⌊s⌋ = 1: tex2
    EXPECT_NEAR(s.textures().evaluate(m.diffuse, c).g, 0.45f, 1e-6f);
    EXPECT_NEAR(s.textures().evaluate(m.exponent, c), 10 + 20 * 0.75f, 1e-4f);
    // At a hit: the Lambertian lobe's albedo is the texel (the camera's footprint is far
    // smaller than a square: no blur away from the edges).
    std::optional<ShadingPoint> sp = shadeAt(s, -0.5f, -0.5f);
    ASSERT_TRUE(sp);
    EXPECT_NEAR(sp->bsdf().albedo(LobeFlags::Diffuse).g, 0.05f, 1e-4f);
    sp = shadeAt(s, 0.5f, -0.5f);
    ASSERT_TRUE(sp);
    EXPECT_NEAR(sp->bsdf().albedo(LobeFlags::Diffuse).g, 0.45f, 1e-4f);
}

TEST_F(TextureScene, AnImageWhoseLeftHalfIsRedRendersRedOnTheLeft) {
    SceneDescription d = scene(R"("img": {"type": "image", "file": "half.png", "filter": "point"})",
                               R"({"diffuse": "img"})");
    d.render.integrator = Integrator::Path;
    d.render.spp = 4;
    const Scene s(std::move(d));
    const Image image = render(s, Progress::Style::Quiet).image;
    // The quad fills the middle of the view; its left half (u < 1/2) is the image's left texel.
    for (int y = 5; y < 11; ++y) {
        const RGB left = image.at(5, y), right = image.at(10, y);
        EXPECT_GT(left.r, 0.05f) << y;
        EXPECT_EQ(left.g, 0) << y;
        EXPECT_GT(right.g, 0.05f) << y;
        EXPECT_EQ(right.r, 0) << y;
    }
}

TEST_F(TextureScene, PbrtModelsTakeTexturedParameters) {
    // A mix whose amount is 0 on the left half and 1 on the right (a checkerboard along u) of
    // grey and a conductor whose reflectance is the red | green image and whose roughness
    // ramps along u: the mix picks per hit, the conductor's parameters are the texels there.
    const Scene s(scene(R"("img": {"type": "image", "file": "half.png", "filter": "point"},
                           "amount": {"type": "checkerboard", "tex1": 0, "tex2": 1, "uscale": 2},
                           "ramp": {"type": "bilerp", "v00": 0, "v10": 0.5, "v01": 0, "v11": 0.5})",
                        R"({"type": "mix", "materials": ["grey", "metal"], "amount": "amount"},
                           "metal": {"type": "conductor", "reflectance": "img", "roughness": "ramp"})"));
    std::optional<ShadingPoint> left = shadeAt(s, -0.5f, 0), right = shadeAt(s, 0.5f, 0);
    ASSERT_TRUE(left && right);
    EXPECT_EQ(left->material().name, "grey");
    ASSERT_EQ(right->material().name, "metal");
    const auto& metal = std::get<ConductorModel>(right->material().model);
    ASSERT_TRUE(metal.reflectance && !metal.reflectance->isConstant());
    ASSERT_FALSE(metal.roughness.u.isConstant());
    TextureContext c;
    c.uv = Vec2(0.75f, 0.5f);  // the right texel, a quarter of the ramp from its end
    EXPECT_EQ(s.textures().evaluate(*metal.reflectance, c), RGB(0, 1, 0));
    EXPECT_NEAR(s.textures().evaluate(metal.roughness.u, c), 0.375f, 1e-6f);
    EXPECT_NEAR(s.textures().evaluate(metal.roughness.v, c), 0.375f, 1e-6f);
}

TEST_F(TextureScene, CoatedModelsTakeTexturedParametersPerHit) {
    // A coated diffuse whose base is the red | green image under a smooth clear coat: the
    // layered lobe's f at each hit carries only the texel's channel there (the coat's own
    // reflection is a delta lobe, outside f).
    const Scene s(scene(R"("img": {"type": "image", "file": "half.png", "filter": "point"})",
                        R"({"type": "coateddiffuse", "reflectance": "img"})"));
    const Vec3 wi = normalize(Vec3(0.3f, 0.2f, 1));
    std::optional<ShadingPoint> left = shadeAt(s, -0.5f, 0), right = shadeAt(s, 0.5f, 0);
    ASSERT_TRUE(left && right);
    const RGB fl = left->f(wi), fr = right->f(wi);
    EXPECT_GT(fl.r, 0.0f);
    EXPECT_EQ(fl.g, 0.0f);
    EXPECT_EQ(fr.r, 0.0f);
    EXPECT_GT(fr.g, 0.0f);

    // A coated conductor's coat and conductor parameters, each a texture, at a hit.
    const Scene c(scene(
        R"("img": {"type": "image", "file": "half.png", "filter": "point"},
           "ramp": {"type": "bilerp", "v00": 0, "v10": 0.5, "v01": 0, "v11": 0.5},
           "etas": {"type": "bilerp", "v00": [1, 1, 1], "v10": [2, 2, 2], "v01": [1, 1, 1],
                    "v11": [2, 2, 2]})",
        R"({"type": "coatedconductor", "interface.roughness": "ramp", "thickness": "ramp",
            "albedo": "img", "g": "ramp", "conductor.eta": "etas", "conductor.k": "img",
            "conductor.roughness": "ramp"})"));
    std::optional<ShadingPoint> hit = shadeAt(c, 0.5f, 0);
    ASSERT_TRUE(hit);
    const auto& m = std::get<CoatedConductorModel>(hit->material().model);
    TextureContext at;
    at.uv = Vec2(0.75f, 0.5f);  // the right texel, a quarter of the ramp from its end
    for (const FloatParam* p :
         {&m.coat.roughness.u, &m.coat.thickness, &m.coat.g, &m.conductor.roughness.v}) {
        ASSERT_FALSE(p->isConstant());
        EXPECT_NEAR(c.textures().evaluate(*p, at), 0.375f, 1e-6f);
    }
    for (const RGBParam* p : {&m.coat.albedo, &m.conductor.k}) {
        ASSERT_FALSE(p->isConstant());
        EXPECT_EQ(c.textures().evaluate(*p, at), RGB(0, 1, 0));
    }
    ASSERT_FALSE(m.conductor.eta.isConstant());
    EXPECT_NEAR(c.textures().evaluate(m.conductor.eta, at).g, 1.75f, 1e-6f);
}

TEST_F(TextureScene, AlphaCutOutsLetCameraAndShadowRaysThrough) {
    // The quad's left half is cut out (a checkerboard of alpha 0 | 1 along u); a grey floor
    // lies behind it at z = -1.
    const std::string floor =
        R"(, {"type": "quad", "corner": [-4, -4, -1], "edge1": [8, 0, 0], "edge2": [0, 8, 0],
              "material": "grey"})";
    const Scene s(scene(R"("cut": {"type": "checkerboard", "tex1": 0, "tex2": 1,
                                  "uscale": 2, "vscale": 1})",
                        R"({"diffuse": [0.5, 0.5, 0.5]})", R"(, "alpha": "cut")", floor));
    SurfaceHit hit;
    ASSERT_TRUE(s.intersect(Ray{Vec3(-0.5f, 0, 3), Vec3(0, 0, -1), 0}, hit));
    EXPECT_NEAR(hit.p.z, -1, 1e-4f);  // through the hole, onto the floor
    ASSERT_TRUE(s.intersect(Ray{Vec3(0.5f, 0, 3), Vec3(0, 0, -1), 0}, hit));
    EXPECT_NEAR(hit.p.z, 0, 1e-4f);  // the solid half
    // Shadow rays (and photons, which trace with intersect) see the same.
    Ray through{Vec3(-0.5f, 0, 3), Vec3(0, 0, -1), 0, 3.5f};
    EXPECT_FALSE(s.occluded(through));
    Ray blocked{Vec3(0.5f, 0, 3), Vec3(0, 0, -1), 0, 3.5f};
    EXPECT_TRUE(s.occluded(blocked));
    // A constant alpha of 0 on a sphere: no hit at all.
    const Scene hidden(scene("", R"({"diffuse": [0.5, 0.5, 0.5]})", "",
                             R"(, {"type": "sphere", "center": [0, 0, 1], "radius": 0.5,
                                   "material": "grey", "alpha": 0})"));
    ASSERT_TRUE(hidden.intersect(Ray{Vec3(0, 0, 3), Vec3(0, 0, -1), 0}, hit));
    EXPECT_NEAR(hit.p.z, 0, 1e-4f);
}

TEST_F(TextureScene, BumpAndNormalMapsBendTheShadingNormal) {
    // Displacement d = a·u on a quad with ∂p/∂u = (2, 0, 0), ∂p/∂v = (0, 2, 0): the displaced
    // ∂p/∂u is (2, 0, a), so n = normalize((2, 0, a) × (0, 2, 0)) = normalize((−2a, 0, 4)).
    const float a = 0.5f;
    const Scene bumped(scene(R"("ramp": {"type": "bilerp", "v00": 0, "v10": 0.5, "v01": 0,
                                         "v11": 0.5})",
                             R"({"diffuse": [0.5, 0.5, 0.5], "displacement": "ramp"})"));
    std::optional<ShadingPoint> sp = shadeAt(bumped, 0.2f, 0.3f);
    ASSERT_TRUE(sp);
    const Vec3 expected = normalize(Vec3(-2 * a, 0, 4));
    EXPECT_NEAR(sp->ns.x, expected.x, 1e-4f);
    EXPECT_NEAR(sp->ns.y, expected.y, 1e-4f);
    EXPECT_NEAR(sp->ns.z, expected.z, 1e-4f);
    EXPECT_EQ(sp->ng, Vec3(0, 0, 1));  // the geometric normal stays
    // The normal map's texel in the tangent frame (x along ∂p/∂u, z the normal).
    const Scene mapped(scene("", R"({"diffuse": [0.5, 0.5, 0.5], "normal_map": "normal.png"})"));
    sp = shadeAt(mapped, 0.2f, 0.3f);
    ASSERT_TRUE(sp);
    const float t = 2 * 218 / 255.0f - 1, o = 2 * 128 / 255.0f - 1;
    const Vec3 n = normalize(Vec3(t, o, t));
    EXPECT_NEAR(sp->ns.x, n.x, 1e-5f);
    EXPECT_NEAR(sp->ns.y, n.y, 1e-5f);
    EXPECT_NEAR(sp->ns.z, n.z, 1e-5f);
}

TEST_F(TextureScene, ObjMtlMapsBecomeTextures) {
    test::writeFile(dir_ / "quad.obj",
                    "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
                    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl painted\nf 1/1 2/2 3/3 4/4\n");
    test::writeFile(dir_ / "quad.mtl", "newmtl painted\nKd 0.5 0.5 0.5\nmap_Kd half.png\n");
    auto load = [&] {
        return parseScene(R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0]},
            "shapes": [{"type": "obj", "file": "quad.obj"}],
            "lights": [{"type": "point", "position": [0, 0, 2], "power": [1, 1, 1]}]})",
                          "t.json", dir_, nullptr);
    };
    const Scene s(load());
    std::optional<ShadingPoint> left = shadeAt(s, -0.5f, 0), right = shadeAt(s, 0.5f, 0);
    ASSERT_TRUE(left && right);
    // Trilinear on a 2 × 1 image: the texel centres at u = 1/4 and 3/4 are pure.
    EXPECT_NEAR(left->bsdf().albedo(LobeFlags::Diffuse).r, 1, 0.02f);
    EXPECT_NEAR(left->bsdf().albedo(LobeFlags::Diffuse).g, 0, 0.02f);
    EXPECT_NEAR(right->bsdf().albedo(LobeFlags::Diffuse).g, 1, 0.02f);
    // A map that is not there: the shape's file, the material, the map and the image.
    test::writeFile(dir_ / "quad.mtl", "newmtl painted\nKd 0.5 0.5 0.5\nmap_Kd gone.png\n");
    const std::string e = test::errorMessage(load);
    EXPECT_NE(e.find("t.json:2:"), std::string::npos) << e;
    EXPECT_NE(e.find("quad.obj:painted': map_Kd"), std::string::npos) << e;
    EXPECT_NE(e.find("gone.png"), std::string::npos) << e;
}

TEST_F(TextureScene, AnImageIsDecodedOncePerEncodingAndCountedOnce) {
    // Two textures of half.png as sRGB (one filtered, one not) share one MIP map; a third reads
    // it linear: two images in all (here as a shape's alpha, which leaves the photon part of
    // the estimate alone), and the memory estimate counts each once.
    const std::string white = R"({"diffuse": [0.5, 0.5, 0.5]})";
    const Scene s(scene(R"("a": {"type": "image", "file": "half.png"},
                           "b": {"type": "image", "file": "half.png", "filter": "point",
                                 "wrap": "clamp"},
                           "c": {"type": "image", "file": "half.png", "encoding": "linear"},
                           "abc": {"type": "mix", "tex1": "a", "tex2": "b", "amount": "c"})",
                        white, R"(, "alpha": "abc")"));
    const MipMap one(TexelImage{TexelImage::Format::U8, 2, 1, 3, {255, 0, 0, 0, 255, 0}, {}, {}},
                     ColorEncoding{});
    EXPECT_EQ(s.textures().imageBytes(), 2 * one.bytes());
    const Scene plain(scene("", white));
    EXPECT_EQ(estimateMemory(s).bytes - estimateMemory(plain).bytes, 2 * one.bytes());
}

TEST_F(TextureScene, BadTexturesAreErrorsAtTheirPlace) {
    // An undefined name, with the names that are defined.
    EXPECT_EQ(errorOf(R"("a": {"type": "constant", "value": 0.5})", R"({"diffuse": "b"})"),
              "t.json:4:44: materials.m.diffuse: undefined texture 'b' (defined: a)");
    // A float texture where a colour is needed, and the reverse.
    EXPECT_EQ(errorOf(R"("f": {"type": "constant", "value": 0.5})", R"({"diffuse": "f"})"),
              "t.json:4:44: materials.m.diffuse: texture 'f' is a float texture (its values are "
              "numbers): a colour is needed here");
    EXPECT_EQ(errorOf(R"("c": {"type": "constant", "value": [0.5, 0.5, 0.5]})",
                      R"({"diffuse": [0.5, 0.5, 0.5]})", R"(, "alpha": "c")"),
              "t.json:6:71: shapes[0].alpha: texture 'c' is a colour texture (its values are "
              "[r, g, b]): a number is needed here");
    // A missing image and one that is no image: at the file name, naming the file.
    const std::string missing =
        errorOf(R"("i": {"type": "image", "file": "none.png"})", R"({"diffuse": "i"})");
    EXPECT_EQ(missing.rfind("t.json:3:57: textures.i.file: ", 0), 0u) << missing;
    EXPECT_NE(missing.find((dir_ / "none.png").string()), std::string::npos) << missing;
    test::writeFile(dir_ / "text.png", "not a PNG");
    const std::string unreadable =
        errorOf(R"("i": {"type": "image", "file": "text.png"})", R"({"diffuse": "i"})");
    EXPECT_NE(unreadable.find("text.png: cannot read the image"), std::string::npos) << unreadable;
    // A texture that refers to itself.
    EXPECT_NE(errorOf(R"("s": {"type": "scale", "tex": "s"})", R"({"diffuse": "s"})")
                  .find("texture 's' refers to itself (s -> s)"),
              std::string::npos);
}

}  // namespace
}  // namespace pm
