// Emissive shapes (triangle meshes, spheres, one- and two-sided) and the environment light:
// their power, emission and light sampling against closed forms, and renders of both.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "io/scene_json.h"
#include "render/path_integrator.h"
#include "render/renderer.h"
#include "scene/light.h"
#include "scene/scene.h"
#include "test_scenes.h"

namespace pm {
namespace {

/// A regular n-gon of circumradius R in the plane z = h, wound so its normal is -z (facing
/// down) unless `up`.
TriangleMesh polygon(int n, float R, float h, bool up) {
    TriangleMesh m;
    m.positions.push_back({0, 0, h});
    for (int i = 0; i < n; ++i) {
        float a = 2 * kPi * static_cast<float>(i) / static_cast<float>(n);
        m.positions.push_back({R * std::cos(a), R * std::sin(a), h});
    }
    for (uint32_t i = 0; i < static_cast<uint32_t>(n); ++i) {
        uint32_t a = 1 + i, b = 1 + (i + 1) % static_cast<uint32_t>(n);
        m.triangles.push_back(up ? std::array<uint32_t, 3>{0, a, b}
                                 : std::array<uint32_t, 3>{0, b, a});
    }
    return m;
}

/// Irradiance at x on a surface of normal n, by N light samples: mean of (L/p) cos θ and its
/// standard error; also checks each sample's pdf against pdfLi.
struct Irradiance {
    double mean, sigma;
};
Irradiance irradiance(const Light& light, Vec3 x, Vec3 n, int samples) {
    Rng rng(3, 4);
    double sum = 0, sum2 = 0;
    for (int i = 0; i < samples; ++i) {
        LightSample ls;
        double v = 0;
        if (light.sampleLi(x, rng.uniform(), rng.uniform(), ls)) {
            v = std::max(0.0f, dot(ls.wi, n)) * ls.radiance.average();
            if (light.type() == LightType::Area) {
                // The point sampled lies on the light; pdfLi agrees with the sample's pdf.
                Vec3 p = x + ls.wi * ls.dist;
                Vec3 ln = light.triangles().empty() ? normalize(p - light.position())
                                                    : light.triangles()[0].normal;
                EXPECT_NEAR(light.pdfLi(x, p, ln), ls.pdf, 1e-3f * ls.pdf);
            }
        }
        sum += v;
        sum2 += v * v;
    }
    double mean = sum / samples;
    return {mean, std::sqrt(std::max(0.0, sum2 / samples - mean * mean) / samples)};
}

TEST(Emitter, MeshPowerIsPiLAPerSide) {
    TriangleMesh disc = polygon(64, 1.0f, 0, true);
    const float area = 0.5f * 64 * std::sin(2 * kPi / 64);  // the 64-gon's area
    Light one = Light::meshArea(disc, RGB(2.0f), false);
    Light two = Light::meshArea(disc, RGB(2.0f), true);
    EXPECT_NEAR(one.area(), area, 1e-5f);
    EXPECT_NEAR(one.power().g, kPi * 2 * area, 1e-4f);
    EXPECT_NEAR(two.power().g, 2 * kPi * 2 * area, 1e-4f);
    EXPECT_TRUE(one.projectable());  // planar: one normal
    Sphere s{{1, 2, 3}, 0.5f, 0};
    Light sphere = Light::sphereArea(s, RGB(1.0f));
    EXPECT_NEAR(sphere.power().g, kPi * 4 * kPi * 0.25f, 1e-4f);
    EXPECT_FALSE(sphere.projectable());
    TriangleMesh degenerate;
    degenerate.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    degenerate.triangles = {{0, 1, 2}};
    EXPECT_THROW(Light::meshArea(degenerate, RGB(1.0f), false), Error);
}

TEST(Emitter, DiscIrradianceOnItsAxis) {
    // A disc of radius R at height h facing down gives E = π L R² / (R² + h²) on its axis;
    // the 256-gon's area is 1 − 1e-4 of the disc's, and cosine-weighted a little less.
    const float R = 1.0f, h = 0.8f, L = 3.0f;
    Light down = Light::meshArea(polygon(256, R, h, false), RGB(L), false);
    const double expected = kPi * L * R * R / (R * R + h * h);
    Irradiance e = irradiance(down, {0, 0, 0}, {0, 0, 1}, 200000);
    EXPECT_NEAR(e.mean, expected, 4 * e.sigma + 2e-4 * expected);
    // One-sided: wound upward it lights nothing below; two-sided it lights both sides.
    Light up = Light::meshArea(polygon(256, R, h, true), RGB(L), false);
    EXPECT_EQ(irradiance(up, {0, 0, 0}, {0, 0, 1}, 1000).mean, 0.0);
    Light both = Light::meshArea(polygon(256, R, h, true), RGB(L), true);
    Irradiance b = irradiance(both, {0, 0, 0}, {0, 0, 1}, 200000);
    EXPECT_NEAR(b.mean, expected, 4 * b.sigma + 2e-4 * expected);
}

TEST(Emitter, SphereIrradianceIsPiLSin2) {
    // A sphere of radius a whose centre lies at distance d along the normal: E = π L a²/d².
    // Cone sampling gives each sample radiance L·Ω; the cosine's spread is the only noise.
    const float a = 0.3f, d = 1.2f, L = 2.0f;
    Light light = Light::sphereArea(Sphere{{0, 0, d}, a, 0}, RGB(L));
    Irradiance e = irradiance(light, {0, 0, 0}, {0, 0, 1}, 100000);
    const double expected = kPi * L * a * a / (d * d);
    EXPECT_NEAR(e.mean, expected, 4 * e.sigma + 1e-4 * expected);
    LightSample ls;
    EXPECT_FALSE(light.sampleLi({0, 0, d + 0.1f}, 0.5f, 0.5f, ls));  // inside: nothing
}

TEST(Emitter, EmissionStartsOnTheSurfaceWithCosineDirections) {
    Sphere s{{1, 2, 3}, 0.5f, 0};
    Light sphere = Light::sphereArea(s, RGB(1.0f));
    Light two = Light::meshArea(polygon(8, 1.0f, 0, true), RGB(1.0f), true);
    Rng rng(5, 6);
    const int n = 100000;
    double cosSphere = 0, cosTwo = 0;
    int below = 0;
    for (int i = 0; i < n; ++i) {
        EmittedPhoton e = sphere.emit(rng.uniform(), rng.uniform(), rng.uniform(), rng.uniform());
        Vec3 normal = (e.origin - s.center) / s.radius;
        EXPECT_NEAR(length(e.origin - s.center), s.radius, 1e-5f);
        cosSphere += dot(normal, e.direction);
        EmittedPhoton t = two.emit(rng.uniform(), rng.uniform(), rng.uniform(), rng.uniform());
        EXPECT_NEAR(t.origin.z, 0.0f, 1e-6f);
        cosTwo += std::abs(t.direction.z);
        below += t.direction.z < 0;
    }
    // A cosine lobe has E[cos θ] = 2/3, σ = √(1/2 − 4/9) = 0.236; 4σ/√n on the mean.
    const double tol = 4 * 0.236 / std::sqrt(n);
    EXPECT_NEAR(cosSphere / n, 2.0 / 3.0, tol);
    EXPECT_NEAR(cosTwo / n, 2.0 / 3.0, tol);
    // Two-sided: half the photons leave each side (binomial σ = √n / 2).
    EXPECT_NEAR(below, n / 2, 4 * std::sqrt(n) / 2);
}

/// A diffuse sphere of albedo 0.5 under a uniform environment of radiance 1: every point of a
/// convex object sees the whole environment over its hemisphere, E = π, so L = ρ = 0.5; the
/// background shows the environment itself, L = 1.
const char* kEnvironmentScene = R"({
  "camera": {"position": [0, -4, 0], "look_at": [0, 0, 0], "up": [0, 0, 1], "fov": 20,
             "width": 32, "height": 32},
  "render": {"photons": 400000, "caustic_photons": 0, "k": 100, "max_radius": 0.1, "spp": 4,
             "gather_rays": 32},
  "materials": {"grey": {"diffuse": [0.5, 0.5, 0.5]}},
  "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.5, "material": "grey"}],
  "lights": [{"type": "environment", "radiance": [1, 1, 1]}]
})";

/// Mean of the pixels whose centre ray hits the sphere well inside its silhouette, and of the
/// pixels whose ray misses it.
std::pair<double, double> sphereAndBackground(const Scene& scene, const Image& image) {
    double sphere = 0, background = 0;
    int ns = 0, nb = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            Ray r = scene.camera().generateRay(x + 0.5f, y + 0.5f);
            // Distance of the ray from the centre, against the radius 0.5.
            float miss = length(cross(r.d, -r.o));
            if (miss < 0.4f) {
                sphere += image.at(x, y).average();
                ++ns;
            } else if (miss > 0.6f) {
                background += image.at(x, y).average();
                ++nb;
            }
        }
    return {sphere / ns, background / nb};
}

TEST(Emitter, EnvironmentFurnace) {
    for (Integrator integrator : {Integrator::Path, Integrator::PhotonMap}) {
        for (RenderMode mode : {RenderMode::Full, RenderMode::Photons}) {
            if (integrator == Integrator::Path && mode == RenderMode::Photons) continue;
            SceneDescription desc = parseScene(kEnvironmentScene, "env.json", ".", nullptr);
            desc.render.integrator = integrator;
            desc.render.mode = mode;
            Scene scene(std::move(desc));
            RenderResult r = render(scene, Progress::Style::Quiet);
            auto [sphere, background] = sphereAndBackground(scene, r.image);
            SCOPED_TRACE(integrator == Integrator::Path ? "path"
                         : mode == RenderMode::Full     ? "full"
                                                        : "photons");
            EXPECT_NEAR(background, 1.0, 1e-5);
            // Path tracer: 128 samples per sphere pixel of a mean whose relative σ per sample
            // is ~0.5 (MIS of uniform light and cosine sampling): ~0.5% over the ~400 pixels.
            // Photon mapper: ~60k photons land on the sphere's visible half; the k-NN bias
            // 1/(k−1) = 1% in mode photons (half of it in full mode) and 4σ of noise fit 3%.
            EXPECT_NEAR(sphere, 0.5, 0.015) << "sphere";
        }
    }
}

TEST(Emitter, EmissiveQuadRendersAsTheAreaLight) {
    // The same square light as an "area" light and as a quad shape with "emission": the path
    // tracer sees the same room (the shape's own material is black, as the light's geometry).
    const std::string common = R"(
  "camera": {"position": [0, -3, 1], "look_at": [0, 0, 0.5], "up": [0, 0, 1], "width": 24,
             "height": 24},
  "render": {"integrator": "path", "spp": 64},
  "materials": {"white": {"diffuse": [0.7, 0.7, 0.7]}, "black": {"diffuse": [0, 0, 0]}},
)";
    const std::string floor = R"({"type": "quad", "corner": [-2, -2, 0], "edge1": [4, 0, 0],
                                  "edge2": [0, 4, 0], "material": "white"})";
    SceneDescription asLight = parseScene("{" + common + R"("shapes": [)" + floor + R"(],
  "lights": [{"type": "area", "corner": [-0.5, -0.5, 1.5], "edge1": [0, 1, 0],
              "edge2": [1, 0, 0], "radiance": [4, 4, 4]}]})",
                                          "light.json", ".", nullptr);
    SceneDescription asShape = parseScene("{" + common + R"("shapes": [)" + floor + R"(,
    {"type": "quad", "corner": [-0.5, -0.5, 1.5], "edge1": [0, 1, 0], "edge2": [1, 0, 0],
     "material": "black", "emission": [4, 4, 4]}],
  "lights": []})",
                                          "shape.json", ".", nullptr);
    ASSERT_EQ(asShape.lights.size(), 1u);
    EXPECT_NEAR(asShape.lights[0].power().g, asLight.lights[0].power().g, 1e-4f);
    Scene a(std::move(asLight)), b(std::move(asShape));
    Image ia = render(a, Progress::Style::Quiet).image;
    Image ib = render(b, Progress::Style::Quiet).image;
    // Both are unbiased estimates of one image: the means agree within their noise (64 spp
    // × 576 pixels; per-sample relative σ ≲ 1, so ~0.5% each; 2% allows 4σ of the difference).
    EXPECT_NEAR(test::imageMean(ib) / test::imageMean(ia), 1.0, 0.02);
    EXPECT_GT(test::imageMean(ia), 0.1);
}

TEST(Emitter, SceneKeysAndErrors) {
    auto scene = [](const std::string& shapes, const std::string& lights) {
        return R"({"camera": {"position": [0, -3, 1], "look_at": [0, 0, 0]},
  "materials": {"m": {"diffuse": [0.5, 0.5, 0.5]}},
  "shapes": [)" +
               shapes + R"(], "lights": [)" + lights + "]}";
    };
    const std::string sphere = R"({"type": "sphere", "center": [0, 0, 0], "radius": 1,
                                   "material": "m")";
    SceneDescription d =
        parseScene(scene(sphere + R"(, "emission": [1, 2, 3]})", ""), "s.json", ".", nullptr);
    ASSERT_EQ(d.lights.size(), 1u);
    EXPECT_EQ(d.spheres.at(0).emitter, 0);
    EXPECT_EQ(d.lights[0].type(), LightType::Area);
    auto message = [&](const std::string& text) {
        try {
            parseScene(text, "bad.json", ".", nullptr);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message(scene(sphere + R"(, "two_sided": true})", R"({"type": "point",
        "position": [0, 0, 3], "power": [1, 1, 1]})"))
                  .find("'two_sided' needs 'emission'"),
              std::string::npos);
    EXPECT_NE(message(scene(sphere + "}", R"({"type": "environment", "radiance": [1, 1, 1]},
        {"type": "environment", "radiance": [1, 1, 1]})"))
                  .find("only one environment light"),
              std::string::npos);
    EXPECT_NE(message(scene(sphere + R"(, "emission": [-1, 0, 0]})", "")).find("bad.json:"),
              std::string::npos);
}

}  // namespace
}  // namespace pm
