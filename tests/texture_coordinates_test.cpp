// Texture coordinates and ∂p/∂u, ∂p/∂v at the hits Scene::intersect returns, per shape kind:
// quads (u along edge1, v along edge2), spheres (pbrt-v4's φ / 2π and (π − θ) / π), meshes with
// uvs from JSON, OBJ (vt), PLY and pbrt (uv, st), pbrt-v4's default per-triangle uvs (also
// after a winding swap), disks, bilinear patches, instances and the quads of area lights.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "expect_error.h"
#include "io/pbrt/pbrt_scene.h"
#include "io/scene_json.h"
#include "scene/scene.h"
#include "temp_dir.h"

namespace pm {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

SceneDescription json(const std::string& shapes, const std::string& dir = ".") {
    return parseScene(R"({"camera": {"position": [0, -5, 0], "look_at": [0, 0, 0], "up": [0, 0, 1]},
        "textures": {"checks": {"type": "checkerboard"}}, "materials": {"m": {"diffuse": "checks"}},
        "shapes": [)" + shapes +
                          R"(],
        "lights": [{"type": "point", "position": [0, -3, 3], "power": [1, 1, 1]}]})",
                      "t.json", dir, nullptr);
}

SceneDescription pbrtScene(const std::string& world) {
    return parsePbrtScene(
        "LookAt 0 0 -5  0 0 0  0 1 0\nCamera \"perspective\"\nWorldBegin\n"
        "LightSource \"point\" \"point3 from\" [0 0 -4] Texture \"checks\" \"spectrum\" "
        "\"checkerboard\" Material \"diffuse\" \"texture reflectance\" \"checks\"\n" +
            world,
        "t.pbrt", ".", nullptr, false);
}

// Every scene here has a texture: only a scene that reads a hit's uv and ∂p/∂u, ∂p/∂v gets them
// (Scene::readsSurfaceDerivatives, the last test).

/// The hit of the ray from `from` toward `to`; fails the test if there is none.
SurfaceHit hitOf(const Scene& scene, Vec3 from, Vec3 to) {
    SurfaceHit hit;
    EXPECT_TRUE(scene.intersect(Ray{from, normalize(to - from)}, hit));
    return hit;
}

void expectUv(const SurfaceHit& hit, float u, float v, const std::string& what) {
    EXPECT_NEAR(hit.uv.x, u, 1e-5f) << what;
    EXPECT_NEAR(hit.uv.y, v, 1e-5f) << what;
}

void expectVec(Vec3 a, Vec3 b, const std::string& what, float tol = 1e-4f) {
    EXPECT_LT(length(a - b), tol) << what << ": (" << a.x << ", " << a.y << ", " << a.z << ")";
}

TEST(TextureCoordinates, QuadRunsUAlongEdge1AndVAlongEdge2) {
    Scene scene(json(R"({"type": "quad", "corner": [-1, 0, -1], "edge1": [2, 0, 0],
                         "edge2": [0, 0, 4], "material": "m"})"));
    for (float u : {0.1f, 0.5f, 0.9f})
        for (float v : {0.2f, 0.7f}) {
            Vec3 p(-1 + 2 * u, 0, -1 + 4 * v);
            SurfaceHit hit = hitOf(scene, p + Vec3(0, -3, 0), p);
            expectUv(hit, u, v, "quad");
            expectVec(hit.dpdu, {2, 0, 0}, "dpdu");
            expectVec(hit.dpdv, {0, 0, 4}, "dpdv");
            expectVec(hit.shadingDpdu, hit.dpdu, "shading dpdu");
        }
}

TEST(TextureCoordinates, SphereAsPbrtV4) {
    const Vec3 c(0.5f, 1, -0.5f);
    const float r = 2;
    Scene scene(
        json(R"({"type": "sphere", "center": [0.5, 1, -0.5], "radius": 2, "material": "m"})"));
    // φ = atan2(y, x) about the centre, θ from +z.
    struct Case {
        Vec3 dir;
        float u, v;
    };
    const float s = std::sqrt(0.5f);
    for (const Case& k : {Case{{1, 0, 0}, 0.0f, 0.5f}, Case{{0, 1, 0}, 0.25f, 0.5f},
                          Case{{-1, 0, 0}, 0.5f, 0.5f}, Case{{0, -1, 0}, 0.75f, 0.5f},
                          Case{{s, 0, s}, 0.0f, 0.75f}, Case{{0, s, -s}, 0.25f, 0.25f}}) {
        SurfaceHit hit = hitOf(scene, c + k.dir * 10.0f, c);
        expectUv(hit, k.u, k.v, "sphere");
        // ∂p/∂u = 2π (−y, x, 0), ∂p/∂v = −π (z cos φ, z sin φ, −r sin θ).
        const Vec3 p = k.dir * r;
        const float rxy = std::sqrt(p.x * p.x + p.y * p.y);
        expectVec(hit.dpdu, Vec3(-p.y, p.x, 0) * (2 * kPi), "dpdu");
        expectVec(hit.dpdv, Vec3(p.z * p.x / rxy, p.z * p.y / rxy, -rxy) * -kPi, "dpdv");
    }
}

TEST(TextureCoordinates, JsonMeshUvsAndTheirDefault) {
    const std::string tri = R"("vertices": [[0, 0, 0], [1, 0, 0], [0, 0, 1]],
                               "triangles": [[0, 1, 2]], "material": "m")";
    Scene with(
        json(R"({"type": "mesh", )" + tri + R"(, "uvs": [[0.5, 0.5], [1, 0.5], [0.5, 2]]})"));
    Scene without(json(R"({"type": "mesh", )" + tri + "}"));
    // Barycentrics (0.5, 0.2, 0.3) at p = 0.2 p1 + 0.3 p2.
    const Vec3 p(0.2f, 0, 0.3f);
    SurfaceHit a = hitOf(with, p + Vec3(0, -1, 0), p);
    expectUv(a, 0.5f * 0.5f + 0.2f * 1 + 0.3f * 0.5f, 0.5f * 0.5f + 0.2f * 0.5f + 0.3f * 2, "uvs");
    expectVec(a.dpdu, {2, 0, 0}, "dpdu");  // u = 0.5 + x / 2
    expectVec(a.dpdv, {0, 0, 1.0f / 1.5f}, "dpdv");
    // pbrt-v4's default: (0, 0), (1, 0), (1, 1).
    SurfaceHit b = hitOf(without, p + Vec3(0, -1, 0), p);
    expectUv(b, 0.2f + 0.3f, 0.3f, "default");
}

TEST(TextureCoordinates, JsonUvsOfTheWrongLengthAreAnErrorAtTheirPlace) {
    std::string msg = test::errorMessage([] {
        json(R"({"type": "mesh", "vertices": [[0, 0, 0], [1, 0, 0], [0, 0, 1]],
                 "triangles": [[0, 1, 2]], "material": "m", "uvs": [[0, 0], [1, 0]]})");
    });
    EXPECT_NE(msg.find("t.json:4:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("expected one (u, v) per vertex (3), got 2"), std::string::npos) << msg;
    msg = test::errorMessage([] {
        json(R"({"type": "mesh", "vertices": [[0, 0, 0], [1, 0, 0], [0, 0, 1]],
                 "triangles": [[0, 1, 2]], "material": "m", "uvs": [[0, 0], [1, 0], [1]]})");
    });
    EXPECT_NE(msg.find("uvs[2]"), std::string::npos) << msg;
}

TEST(TextureCoordinates, ObjVtAndPlyUv) {
    const std::filesystem::path dir = test::freshTestDirectory("uv");
    test::writeFile(dir / "t.obj",
                    "v 0 0 0\nv 1 0 0\nv 0 0 1\nvt 0.25 0\nvt 0.75 0\nvt 0.25 1\nf 1/1 2/2 3/3\n");
    test::writeFile(dir / "t.ply",
                    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
                    "y\nproperty float z\nproperty float u\nproperty float v\nelement face "
                    "1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 0.25 0\n1 0 0 "
                    "0.75 0\n0 0 1 0.25 1\n3 0 1 2\n");
    for (const char* type : {"obj", "ply"}) {
        Scene scene(json(std::string(R"({"type": ")") + type + R"(", "file": "t.)" + type +
                             R"(", "material": "m"})",
                         dir.string()));
        const Vec3 p(0.2f, 0, 0.3f);
        SurfaceHit hit = hitOf(scene, p + Vec3(0, -1, 0), p);
        expectUv(hit, 0.25f + 0.5f * 0.2f, 0.3f, type);
        expectVec(hit.dpdu, {2, 0, 0}, type);
        expectVec(hit.dpdv, {0, 0, 1}, type);
    }
    std::filesystem::remove_all(dir);
}

TEST(TextureCoordinates, PbrtMeshUvStAndDefaultAfterAWindingSwap) {
    const std::string P = "\"point3 P\" [0 0 0  1 0 0  0 1 0] \"integer indices\" [0 1 2]";
    // pbrt's (x, y, z) is our (−x, y, z).
    const Vec3 p(-0.2f, 0.3f, 0);
    for (const char* uv :
         {"\"point2 uv\" [0.25 0  0.75 0  0.25 1]", "\"float uv\" [0.25 0 0.75 0 0.25 1]",
          "\"float st\" [0.25 0 0.75 0 0.25 1]"}) {
        Scene scene(pbrtScene("Shape \"trianglemesh\" " + P + " " + uv + "\n"));
        SurfaceHit hit = hitOf(scene, p + Vec3(0, 0, -1), p);
        expectUv(hit, 0.25f + 0.5f * 0.2f, 0.3f, uv);
        expectVec(hit.dpdu, {-2, 0, 0}, uv);
    }
    // Without uvs each triangle has (0, 0), (1, 0), (1, 1) at its vertices in the file's order,
    // whatever winding the mirror, ReverseOrientation or the normals give it.
    for (const char* how : {"", "ReverseOrientation ", "Scale 1 1 -1 "}) {
        Scene scene(pbrtScene(std::string(how) + "Shape \"trianglemesh\" " + P + "\n"));
        SurfaceHit hit = hitOf(scene, p + Vec3(0, 0, -1), p);
        expectUv(hit, 0.2f + 0.3f, 0.3f, how);
    }
    std::string msg = test::errorMessage(
        [&] { pbrtScene("Shape \"trianglemesh\" " + P + " \"point2 uv\" [0 0 1 0]\n"); });
    EXPECT_NE(msg.find("t.pbrt:5:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("expected one \"uv\" per vertex (3), got 2"), std::string::npos) << msg;
}

TEST(TextureCoordinates, PbrtSphereDiskAndBilinearPatch) {
    // A sphere turned so that its pole is pbrt's +y: the top, pbrt (0, 1, 0), is v = 1.
    Scene sphere(pbrtScene("Rotate -90 1 0 0 Shape \"sphere\" \"float radius\" 1\n"));
    EXPECT_NEAR(hitOf(sphere, {0, 5, 0}, {0, 0, 0}).uv.y, 1, 1e-5f) << "sphere pole";
    // Its x axis stays pbrt's +x (our −x): φ = 0 there, and φ = 90° at pbrt's object +y,
    // which the rotation takes to pbrt's −z.
    expectUv(hitOf(sphere, {-5, 0, 0}, {0, 0, 0}), 0, 0.5f, "sphere φ = 0");
    expectUv(hitOf(sphere, {0, 0, -5}, {0, 0, 0}), 0.25f, 0.5f, "sphere φ = 90°");

    // A disk: u = φ / 2π, v = (radius − r) / (radius − inner), at a vertex angle exactly.
    Scene disk(pbrtScene("Shape \"disk\" \"float radius\" 2 \"float innerradius\" 1\n"));
    const float phi = 2 * kPi * 8 / 64;  // a vertex of the 64-segment ring: exact there
    const Vec3 q(-1.5f * std::cos(phi), 1.5f * std::sin(phi), 0);
    expectUv(hitOf(disk, q + Vec3(0, 0, -1), q), 8.0f / 64, 0.5f, "disk");
    // Just below φ = 2π: u near 1, not interpolated across the seam toward 0.
    const float late = 2 * kPi * 63.5f / 64;
    const Vec3 s(-1.5f * std::cos(late), 1.5f * std::sin(late), 0);
    EXPECT_GT(hitOf(disk, s + Vec3(0, 0, -1), s).uv.x, 0.98f);

    // A bilinear patch without uvs: (0, 0), (1, 0), (0, 1), (1, 1) at p00, p10, p01, p11.
    Scene patch(pbrtScene("Shape \"bilinearmesh\" \"point3 P\" [0 0 0  2 0 0  0 1 0  2 1 0]\n"));
    expectUv(hitOf(patch, {-0.5f, 0.25f, -1}, {-0.5f, 0.25f, 0}), 0.25f, 0.25f, "patch");
    expectUv(hitOf(patch, {-1.5f, 0.75f, -1}, {-1.5f, 0.75f, 0}), 0.75f, 0.75f, "patch");
}

TEST(TextureCoordinates, InstancesCarryDpduIntoTheWorld) {
    SceneDescription d =
        parseScene(R"({"camera": {"position": [0, -5, 0], "look_at": [0, 0, 0], "up": [0, 0, 1]},
        "textures": {"checks": {"type": "checkerboard"}}, "materials": {"m": {"diffuse": "checks"}},
        "objects": {"q": [{"type": "quad", "corner": [0, 0, 0], "edge1": [1, 0, 0],
                           "edge2": [0, 0, 1], "material": "m"}]},
        "shapes": [{"type": "instance", "object": "q", "transform": [{"scale": [3, 1, 1]}]}],
        "lights": [{"type": "point", "position": [0, -3, 3], "power": [1, 1, 1]}]})",
                   "t.json", ".", nullptr);
    Scene scene(std::move(d));
    SurfaceHit hit = hitOf(scene, {1.5f, -1, 0.25f}, {1.5f, 0, 0.25f});
    expectUv(hit, 0.5f, 0.25f, "instance");
    expectVec(hit.dpdu, {3, 0, 0}, "dpdu");
    expectVec(hit.dpdv, {0, 0, 1}, "dpdv");
}

TEST(TextureCoordinates, AreaLightQuadsHaveTheQuadsUvs) {
    SceneDescription d = json(R"({"type": "quad", "corner": [-1, 0, -1], "edge1": [2, 0, 0],
                                  "edge2": [0, 0, 2], "material": "m"})");
    d.lights.push_back(Light::area({-1, 2, -1}, {2, 0, 0}, {0, 0, 2}, RGB(1)));
    Scene scene(std::move(d));
    SurfaceHit hit = hitOf(scene, {0.5f, 3, -0.5f}, {0.5f, 2, -0.5f});
    ASSERT_GE(hit.emitter, 0);
    expectUv(hit, 0.75f, 0.25f, "light");
    hit = hitOf(scene, {-0.5f, 3, 0.5f}, {-0.5f, 2, 0.5f});
    expectUv(hit, 0.25f, 0.75f, "light");
}

TEST(TextureCoordinates, OnlyASceneThatReadsThemComputesThem) {
    // Without a texture, an anisotropic material or an emission image nothing reads them: the
    // hits leave them zero (the photon tracer's hits would pay for them).
    const std::string quad = R"({"type": "quad", "corner": [-1, 0, -1], "edge1": [2, 0, 0],
                                 "edge2": [0, 0, 4], "material": "m"})";
    SceneDescription d = json(quad);
    d.textures = TextureSet();
    d.materials.at(0).jensen()->diffuse = RGBParam(RGB(0.5f));
    const Scene plain(std::move(d));
    EXPECT_FALSE(plain.readsSurfaceDerivatives());
    SurfaceHit hit = hitOf(plain, {0, -1, 0}, {0, 0, 0});
    expectUv(hit, 0, 0, "plain");
    expectVec(hit.dpdu, {0, 0, 0}, "plain dpdu");
    // An anisotropic conductor reads ∂p/∂u for its frame.
    d = json(quad);
    d.textures = TextureSet();
    ConductorModel metal;
    metal.eta = RGBParam(RGB(0.2f));
    metal.k = RGBParam(RGB(3.0f));
    metal.roughness = Roughness{FloatParam(0.1f), FloatParam(0.3f), false};
    d.materials.at(0).model = metal;
    const Scene anisotropic(std::move(d));
    EXPECT_TRUE(anisotropic.readsSurfaceDerivatives());
    hit = hitOf(anisotropic, {0, -1, 0}, {0, 0, 0});
    expectUv(hit, 0.5f, 0.25f, "anisotropic");
    expectVec(hit.dpdu, {2, 0, 0}, "anisotropic dpdu");
}

}  // namespace
}  // namespace pm
