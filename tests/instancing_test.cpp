// Instancing through Embree (pbrt's ObjectBegin/End and ObjectInstance): one prototype kept
// once, instances as transforms; hits inside instances against the same scene with the copies
// written out, normals under mirroring and non-uniform scale against the closed form, bounds,
// projection-map targets and what the reader refuses.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "expect_error.h"
#include "io/pbrt/pbrt_scene.h"
#include "photon/projection_map.h"
#include "render/renderer.h"
#include "same_hit.h"
#include "scene/scene.h"
#include "scene/shading_point.h"
#include "test_scenes.h"

namespace pm {
namespace {

SceneDescription parse(const std::string& text, std::vector<std::string>* warnings = nullptr) {
    return parsePbrtScene(text, "t.pbrt", ".", warnings, false);
}

std::string errorOf(const std::string& text) {
    return test::errorMessage([&] { parse(text); });
}

const std::string kHead =
    "LookAt 0 3 -9  0 0.5 0  0 1 0\nCamera \"perspective\" \"float fov\" 45\n"
    "Film \"rgb\" \"integer xresolution\" 24 \"integer yresolution\" 24\nWorldBegin\n"
    "LightSource \"point\" \"point3 from\" [1 5 -3] \"rgb I\" [20 20 20]\n"
    "Shape \"trianglemesh\" \"point3 P\" [-10 0 -10 10 0 -10 10 0 10 -10 0 10]\n"
    "  \"integer indices\" [0 1 2 0 2 3]\n";

/// A closed prism with shading normals, a glass sphere, a mirror tile: orientation matters for
/// all three (inside/outside of the glass, the side of the shading normals).
const std::string kThing = R"(
  Material "diffuse" "rgb reflectance" [0.7 0.3 0.2]
  Shape "trianglemesh" "point3 P" [0 0 0  1 0 0  0 0 1  0 1 0]
    "integer indices" [0 2 1  0 1 3  0 3 2  1 2 3]
    "normal N" [-1 -1 -1  1 -0.2 -0.2  -0.2 -0.2 1  -0.2 1 -0.2]
  AttributeBegin
    Material "dielectric" "float eta" 1.5
    Translate 0.3 1.6 0.2
    Shape "sphere" "float radius" 0.35
  AttributeEnd
  Material "conductor" "rgb reflectance" [0.9 0.9 0.9] "float roughness" 0
  Shape "trianglemesh" "point3 P" [1.2 0 0  1.8 0 0  1.8 0.8 0.3] "integer indices" [0 1 2]
)";

/// Placements of the object: plain, mirrored, rotated and scaled (uniformly, so that the
/// flattened copy's sphere stays a sphere), mirrored and rotated.
const std::vector<std::string> kPlacements = {
    "Translate -2.5 0 0",
    "Translate 2.5 0 0 Scale -1 1 1",
    "Translate 0 0 2 Rotate 30 0 1 0 Scale 1.5 1.5 1.5",
    "Translate 0 0.2 -2 Rotate 45 1 0 1 Scale -0.6 0.6 0.6",
};

std::string instanced() {
    std::string s = kHead + "ObjectBegin \"thing\"" + kThing + "ObjectEnd\n";
    for (const std::string& p : kPlacements)
        s += "AttributeBegin " + p + " ObjectInstance \"thing\" AttributeEnd\n";
    return s;
}

std::string flattened() {
    std::string s = kHead;
    for (const std::string& p : kPlacements) s += "AttributeBegin " + p + kThing + "AttributeEnd\n";
    return s;
}

TEST(Instancing, AffineInverseNormalsAndBounds) {
    Affine3 t;  // a rotation, shear and scale with a translation; det = 6
    t.m = {{{0, -2, 0, 1}, {1, 0, 1, 2}, {0, 0, 3, 3}}};
    EXPECT_FLOAT_EQ(t.det(), 6);
    std::optional<Affine3> inv = t.inverse();
    ASSERT_TRUE(inv);
    for (Vec3 p : {Vec3(0, 0, 0), Vec3(1, -2, 3), Vec3(-5, 4, 0.5f)}) {
        EXPECT_LT(length(inv->point(t.point(p)) - p), 1e-5f);
        EXPECT_LT(length(t.point(inv->point(p)) - p), 1e-5f);
    }
    // A normal carried by the inverse transpose stays perpendicular to the mapped tangents.
    Vec3 n(0.3f, -0.4f, 0.87f), u = cross(n, Vec3(1, 0, 0)), v = cross(n, u);
    Vec3 nw = inv->transposedVector(n);
    EXPECT_NEAR(dot(nw, t.vector(u)), 0, 1e-5f);
    EXPECT_NEAR(dot(nw, t.vector(v)), 0, 1e-5f);
    Affine3 flat = t, tiny;
    flat.m[2][2] = 0;
    flat.m[1][2] = 0;
    EXPECT_FALSE(flat.inverse());
    tiny.m = {{{1e-39f, 0, 0, 0}, {0, 1e-39f, 0, 0}, {0, 0, 1e-39f, 0}}};
    EXPECT_FALSE(tiny.inverse());  // its inverse overflows float
    Bounds3 box;
    box.extend({0, 0, 0});
    box.extend({1, 1, 1});
    Bounds3 placed = transformBounds(t, box);
    EXPECT_EQ(placed.lo, Vec3(-1, 2, 3));
    EXPECT_EQ(placed.hi, Vec3(1, 4, 6));
    EXPECT_TRUE(transformBounds(t, Bounds3{}).empty());
}

TEST(Instancing, PbrtObjectsBecomeOnePrototypeAndItsInstances) {
    SceneDescription d = parse(instanced());
    ASSERT_EQ(d.prototypes.size(), 1u);
    EXPECT_EQ(d.prototypes[0].name, "thing");
    EXPECT_EQ(d.prototypes[0].meshes.size(), 2u);
    EXPECT_EQ(d.prototypes[0].spheres.size(), 1u);
    EXPECT_EQ(d.instances.size(), kPlacements.size());
    EXPECT_EQ(d.meshes.size(), 1u);  // the floor
    EXPECT_TRUE(d.spheres.empty());
    SceneDescription f = parse(flattened());
    EXPECT_TRUE(f.prototypes.empty());
    EXPECT_EQ(f.meshes.size(), 1 + 2 * kPlacements.size());
}

/// Rays from around the scene toward points spread over its instances.
std::vector<Ray> probeRays() {
    std::vector<Ray> rays;
    Rng rng(5, 0);
    for (int i = 0; i < 4000; ++i) {
        Vec3 o(rng.uniform() * 12 - 6, rng.uniform() * 5 + 0.05f, rng.uniform() * 12 - 6);
        Vec3 target(rng.uniform() * 7 - 3.5f, rng.uniform() * 2.5f, rng.uniform() * 6 - 3);
        rays.push_back({o, normalize(target - o)});
    }
    return rays;
}

TEST(Instancing, HitsEqualThoseOfTheFlattenedCopies) {
    Scene a(parse(instanced())), b(parse(flattened()));
    EXPECT_EQ(a.instances().size(), kPlacements.size());
    // The caustic map aims at the glass sphere and the mirror tile of every instance, as at
    // each copy's.
    EXPECT_EQ(projectionTargets(a, true).size(), 2 * kPlacements.size());
    EXPECT_EQ(projectionTargets(b, true).size(), 2 * kPlacements.size());
    // Both scenes hold the same surfaces, one transformed by Embree per ray, the other per
    // vertex when read: they agree to float rounding (relative 1e-4 of the scene's size).
    int hits = 0, instanceHits = 0, ng = 0;
    for (const Ray& r : probeRays()) {
        SurfaceHit ha, hb;
        bool ia = a.intersect(r, ha), ib = b.intersect(r, hb);
        ASSERT_EQ(ia, ib);
        EXPECT_EQ(a.occluded(r), b.occluded(r));
        if (!ia) continue;
        ++hits;
        // The glass's outside stays outside in mirrored instances, and the shading normals
        // stay on the geometric normal's side.
        test::expectSameHit(a, ha, b, hb, "ray " + std::to_string(hits));
        const JensenModel* floor = a.materials()[size_t(ha.material)].jensen();
        instanceHits += !floor || floor->diffuse != RGB(0.5f);  // the glass, or not the floor
        ng += dot(ha.ng, r.d) > 0;  // hits from behind the winding: both sides met
    }
    EXPECT_GT(instanceHits, 500);
    EXPECT_GT(ng, 50);
}

TEST(Instancing, RenderEqualsTheFlattenedCopies) {
    // The path tracer with one seed: both scenes give the same hits (test above), so each pixel
    // follows the same random stream through the same paths; only a path whose branch flips on
    // rounding differs. Asserted: 98% of pixels equal to 1e-3 relative.
    auto renderOf = [](const std::string& text) {
        SceneDescription d = parse(text);
        d.render.integrator = Integrator::Path;
        d.render.spp = 8;
        d.render.seed = 3;
        Scene scene(std::move(d));
        return render(scene, Progress::Style::Quiet).image;
    };
    Image a = renderOf(instanced()), b = renderOf(flattened());
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    size_t same = 0;
    double mean = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        float x = a.pixels[i].average(), y = b.pixels[i].average();
        same += std::abs(x - y) <= 1e-3f * std::max(std::abs(y), 1e-3f);
        mean += y;
    }
    EXPECT_GT(mean, 0);
    EXPECT_GE(double(same), 0.98 * double(a.pixels.size()));
}

TEST(Instancing, PhotonMapperAndSppmSeeTheFlattenedCopies) {
    // Photons differ between the two (projection maps bound an instance by its placed box, a
    // copy by its triangles), so the images agree within noise only. Photon-map noise is
    // correlated between pixels, so σ of an image mean comes from the spread of the means over
    // seeds: K seeds per scene, the pooled sample variance s² (2K − 2 degrees of freedom); the
    // difference of the two averages has σ = s √(2 / K); tolerance 4 σ.
    constexpr int kSeeds = 4;
    for (Integrator integrator : {Integrator::PhotonMap, Integrator::Sppm}) {
        auto meanOf = [&](const std::string& text, uint64_t seed) {
            SceneDescription d = parse(text);
            d.camera.width = d.camera.height = 16;
            d.render.integrator = integrator;
            d.render.photons = 20000;
            d.render.causticPhotons = 10000;
            d.render.gatherRays = 16;
            d.render.spp = 4;
            d.render.passes = 4;
            d.render.photonsPerPass = 10000;
            d.render.seed = seed;
            Scene scene(std::move(d));
            return test::imageMean(render(scene, Progress::Style::Quiet).image);
        };
        double a[kSeeds], b[kSeeds], avgA = 0, avgB = 0;
        for (int k = 0; k < kSeeds; ++k) {
            avgA += (a[k] = meanOf(instanced(), uint64_t(k + 1))) / kSeeds;
            avgB += (b[k] = meanOf(flattened(), uint64_t(k + 1))) / kSeeds;
        }
        double ss = 0;
        for (int k = 0; k < kSeeds; ++k)
            ss += (a[k] - avgA) * (a[k] - avgA) + (b[k] - avgB) * (b[k] - avgB);
        double sigma = std::sqrt(ss / (2 * kSeeds - 2)) * std::sqrt(2.0 / kSeeds);
        EXPECT_GT(avgB, 0.01);
        EXPECT_NEAR(avgA, avgB, 4 * sigma)
            << (integrator == Integrator::Sppm ? "SPPM" : "photon map");
    }
}

/// Light reflected toward wo at the hit, by the scene's own direct-light estimate.
RGB directLight(const Scene& scene, const SurfaceHit& hit, Vec3 wo) {
    ShadingPoint sp(scene, hit, wo, TransportMode::Radiance);
    Rng rng(1, 0);
    return sp.directLight(rng);
}

TEST(Instancing, NormalsOfMirroredRotatedAndScaledInstancesGiveTheClosedForm) {
    // A diffuse tile of normal (0, 1, 1)/√2 in its own space under a point light: a hit in an
    // instance reflects L = ρ/π · I cos θ / d², θ from the world normal. The world normal is
    // sign(det T) · (T e1 × T e2) normalised, the transformed edges' normal turned back when T
    // mirrors (as the flattened copy is rewound); an error in the inverse transpose would tilt
    // it under the non-uniform scale.
    const float rho = 0.5f, intensity = 10;
    const Vec3 lightPos(0.3f, 6, 4);
    const Vec3 e1(1, 0, 0), e2(0, 1, -1);
    SceneDescription d;
    JensenModel m;
    m.diffuse = RGB(rho);
    d.materials.push_back(Material{"", m});
    Prototype tile;
    tile.name = "tile";
    TriangleMesh quad = makeQuad({-0.5f, -0.5f, 0.5f}, e1, e2, 0);
    tile.meshes.push_back(quad);
    d.prototypes.push_back(tile);
    auto rotationY = [](float deg) {
        float c = std::cos(deg * std::numbers::pi_v<float> / 180),
              s = std::sin(deg * std::numbers::pi_v<float> / 180);
        Affine3 r;
        r.m = {{{c, 0, s, 0}, {0, 1, 0, 0}, {-s, 0, c, 0}}};
        return r;
    };
    auto then = [](const Affine3& a, const Affine3& b) {  // a after b
        Affine3 r;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 4; ++j) {
                float v = j == 3 ? a.m[i][3] : 0;
                for (int k = 0; k < 3; ++k) v += a.m[i][k] * b.m[k][j];
                r.m[i][j] = v;
            }
        return r;
    };
    Affine3 mirrored;  // Scale -1 1 1, moved to x = -3
    mirrored.m = {{{-1, 0, 0, -3}, {0, 1, 0, 1}, {0, 0, 1, 0}}};
    Affine3 scaled;  // non-uniform scale (1, 1, 3), rotated 40° about y, moved to x = 3
    scaled.m = {{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 3, 0}}};
    scaled = then(rotationY(40), scaled);
    scaled.m[0][3] = 3;
    scaled.m[1][3] = 1;
    Affine3 both = then(mirrored, scaled);  // all three: mirror, rotation, non-uniform scale
    both.m[0][3] = 0;
    both.m[2][3] = -3;
    for (const Affine3& t : {mirrored, scaled, both}) d.instances.push_back({0, t});
    d.lights.push_back(Light::point(lightPos, RGB(4 * std::numbers::pi_v<float> * intensity)));
    Scene scene(std::move(d));

    for (size_t i = 0; i < scene.instances().size(); ++i) {
        const Affine3& t = scene.instances()[i].toWorld;
        Vec3 n = normalize(cross(t.vector(e1), t.vector(e2))) * (t.det() < 0 ? -1.0f : 1.0f);
        Vec3 p = t.point({0, 0, 0});  // the tile's centre
        // Seen from the light's side, so that the direct light arrives.
        Vec3 side = dot(lightPos - p, n) > 0 ? n : -n;
        Vec3 eye = p + side * 2 + Vec3(0.1f, 0.2f, 0);
        Ray ray{eye, normalize(p - eye)};
        SurfaceHit hit;
        ASSERT_TRUE(scene.intersect(ray, hit)) << "instance " << i;
        EXPECT_LT(length(hit.p - p), 1e-4f) << "instance " << i;
        EXPECT_LT(length(hit.ng - n), 1e-5f) << "instance " << i;
        EXPECT_EQ(hit.ns, hit.ng);
        Vec3 toLight = lightPos - p;
        float dist2 = lengthSquared(toLight);
        float cosTheta = std::abs(dot(normalize(toLight), n));
        float expected = rho / std::numbers::pi_v<float> * intensity * cosTheta / dist2;
        EXPECT_NEAR(directLight(scene, hit, -ray.d).r, expected, 1e-4f * expected)
            << "instance " << i;
    }
}

TEST(Instancing, AThousandInstancesKeepOneCopyOfTheMesh) {
    // A 20 × 20 grid (800 triangles) instanced 1000 times along x.
    std::string grid = "Shape \"trianglemesh\" \"point3 P\" [";
    std::string idx = "\"integer indices\" [";
    for (int j = 0; j <= 20; ++j)
        for (int i = 0; i <= 20; ++i)
            grid += std::to_string(i * 0.02) + " " + std::to_string(j * 0.02) + " 0 ";
    for (int j = 0; j < 20; ++j)
        for (int i = 0; i < 20; ++i) {
            int v = j * 21 + i;
            for (int k : {v, v + 1, v + 22, v, v + 22, v + 21}) idx += std::to_string(k) + " ";
        }
    std::string text = kHead + "ObjectBegin \"leaf\"\n" + grid + "]\n" + idx + "]\nObjectEnd\n";
    for (int i = 0; i < 1000; ++i)
        text += "AttributeBegin Translate " + std::to_string(i * 0.5) +
                " 1 0 ObjectInstance \"leaf\" AttributeEnd\n";
    SceneDescription d = parse(text);
    ASSERT_EQ(d.prototypes.size(), 1u);
    ASSERT_EQ(d.prototypes[0].meshes.size(), 1u);
    EXPECT_EQ(d.prototypes[0].meshes[0].triangles.size(), 800u);
    EXPECT_EQ(d.prototypes[0].meshes[0].positions.size(), 441u);
    EXPECT_EQ(d.instances.size(), 1000u);
    ASSERT_EQ(d.meshes.size(), 1u);
    size_t triangles = 0;
    for (const TriangleMesh& m : d.meshes) triangles += m.triangles.size();
    for (const Prototype& p : d.prototypes)
        for (const TriangleMesh& m : p.meshes) triangles += m.triangles.size();
    EXPECT_EQ(triangles, 2u + 800u);  // the floor and one copy of the grid

    Scene scene(std::move(d));
    // pbrt's x is ours mirrored: the last instance reaches x = −(999 · 0.5 + 0.4).
    EXPECT_NEAR(scene.bounds().lo.x, -499.9f, 1e-3f);
    // The last instance is hit where it stands.
    SurfaceHit hit;
    ASSERT_TRUE(scene.intersect({{-499.7f, 1.2f, -5}, {0, 0, 1}}, hit));
    EXPECT_NEAR(hit.t, 5, 1e-4f);
    EXPECT_NEAR(std::abs(hit.ng.z), 1.0f, 1e-6f);
    // Projection maps see every instance: the floor's chunk and one sphere per instance,
    // containing its grid (to a few float steps at |x| = 500: 4 · 500 · 2⁻²³).
    std::vector<BoundingSphere> targets = projectionTargets(scene, false);
    ASSERT_EQ(targets.size(), 1u + 1000u);
    const Instance& last = scene.instances().back();
    const BoundingSphere& s = targets.back();
    for (Vec3 p : scene.prototypes()[0].meshes[0].positions)
        EXPECT_LE(length(last.toWorld.point(p) - s.center), s.radius + 4 * 500 * 0x1p-23f);
    EXPECT_TRUE(projectionTargets(scene, true).empty());  // nothing specular
}

TEST(Instancing, WhatTheReaderRefuses) {
    const std::string head = kHead + "ObjectBegin \"a\" Shape \"sphere\" ObjectEnd\n";
    // pbrt-v4: "ObjectInstance can't be called inside instance definition".
    EXPECT_EQ(errorOf(head + "ObjectBegin \"b\"\nObjectInstance \"a\"\nObjectEnd\n"),
              "t.pbrt:10:1: ObjectInstance \"a\" inside the definition of \"b\": objects cannot be "
              "nested");
    EXPECT_EQ(errorOf(head + "ObjectInstance \"nope\"\n"), "t.pbrt:9:1: undefined object \"nope\"");
    EXPECT_EQ(errorOf(head + "ObjectEnd\n"),
              "t.pbrt:9:1: ObjectEnd without a matching ObjectBegin");
    EXPECT_EQ(errorOf(head + "ObjectBegin \"a\"\n"), "t.pbrt:9:1: object \"a\" is defined twice");
    EXPECT_EQ(errorOf(head + "ObjectBegin \"b\"\nAttributeBegin\nObjectEnd\n"),
              "t.pbrt:11:1: ObjectEnd closes the AttributeBegin at t.pbrt:10:1");

    std::vector<std::string> w;
    SceneDescription d = parse(head +
                                   "ObjectBegin \"lamp\"\n"
                                   "AreaLightSource \"diffuse\" \"rgb L\" [1 1 1]\n"
                                   "Shape \"sphere\"\n"
                                   "ObjectEnd\n"
                                   "ObjectInstance \"lamp\"\n"
                                   "ObjectBegin \"empty\" ObjectEnd ObjectInstance \"empty\"\n"
                                   "Scale 0 1 1 ObjectInstance \"a\"\n"
                                   "ObjectBegin \"open\"\n",
                               &w);
    // As pbrt-v4: the shape without its emission, with a warning.
    ASSERT_EQ(w.size(), 3u);
    EXPECT_EQ(w[0].rfind("t.pbrt:11:1: area lights inside ObjectBegin are ignored", 0), 0u) << w[0];
    EXPECT_EQ(w[1].rfind("t.pbrt:15:13: ObjectInstance \"a\": its transform is singular", 0), 0u)
        << w[1];
    EXPECT_EQ(w[2].rfind("t.pbrt:16:1: ObjectBegin has no matching end", 0), 0u) << w[2];
    EXPECT_EQ(d.lights.size(), 1u);  // the point light only
    ASSERT_EQ(d.instances.size(), 1u);
    EXPECT_EQ(d.prototypes.at(size_t(d.instances[0].prototype)).name, "lamp");
    EXPECT_EQ(d.prototypes[0].spheres.at(0).emitter, -1);
}

TEST(Instancing, SceneRefusesInvalidInstances) {
    SceneDescription d;
    d.materials.push_back(Material{});
    d.meshes.push_back(makeQuad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0));
    d.prototypes.push_back({"p", {makeQuad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0)}, {}});
    d.lights.push_back(Light::point({0, 0, 1}, RGB(1)));
    SceneDescription singular = d, missing = d;
    Affine3 flat;
    flat.m[2][2] = 0;
    singular.instances.push_back({0, flat});
    missing.instances.push_back({1, Affine3{}});
    auto messageOf = [](SceneDescription s) {
        try {
            Scene scene(std::move(s));
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(messageOf(singular), "instance 0: its transform is singular");
    EXPECT_EQ(messageOf(missing), "instance 0: no prototype 1");
}

}  // namespace
}  // namespace pm
