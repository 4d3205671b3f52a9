// The environment light from an image (Light::environment(map)), in every integrator: a uniform
// image is the uniform environment light; one bright texel is a directional light of the same
// irradiance; the photons' power adds up to Φ; the JSON and pbrt readers' "file"/"filename",
// rotation, scale and illuminance, and their errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

#include "core/error.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "core/sphere_mapping.h"
#include "io/image_io.h"
#include "io/pbrt/pbrt_scene.h"
#include "io/scene_json.h"
#include "render/renderer.h"
#include "scene/environment_map.h"
#include "scene/light.h"
#include "scene/scene.h"
#include "temp_dir.h"
#include "test_scenes.h"

namespace pm {
namespace {

namespace fs = std::filesystem;

class EnvironmentLight : public ::testing::Test {
  protected:
    void SetUp() override { dir_ = test::freshTestDirectory("pm-envlight"); }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

std::shared_ptr<const EnvironmentMap> constantMap(int n, RGB value) {
    Image image(n, n);
    for (RGB& p : image.pixels) p = value;
    return std::make_shared<const EnvironmentMap>(image, EnvironmentMapping::EqualArea, Affine3());
}

TEST_F(EnvironmentLight, UniformImageIsTheUniformLight) {
    const RGB L(0.5f, 1, 2);
    Light uniform = Light::environment(L), image = Light::environment(constantMap(8, L));
    Bounds3 b;
    b.extend({-1, -1, -1});
    b.extend({2, 1, 1});
    uniform.setSceneBounds(b);
    image.setSceneBounds(b);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(image.power()[c], uniform.power()[c], 1e-5f * uniform.power()[c]);
    Rng rng(1, 2);
    for (int i = 0; i < 100; ++i) {
        LightSample a, s;
        const float u1 = rng.uniform(), u2 = rng.uniform();
        ASSERT_TRUE(uniform.sampleLi({0, 0, 0}, u1, u2, a));
        ASSERT_TRUE(image.sampleLi({0, 0, 0}, u1, u2, s));
        EXPECT_NEAR(s.pdf, a.pdf, 1e-5f * a.pdf);
        EXPECT_NEAR(s.radiance.b, a.radiance.b, 1e-4f * a.radiance.b);
        EXPECT_NEAR(image.pdfLi({0, 0, 0}, s.wi, s.wi), a.pdf, 1e-5f * a.pdf);
        EXPECT_EQ(image.emittedRadiance(s.wi, s.wi), L);
        const EmittedPhoton e = image.emit(u1, u2, rng.uniform(), rng.uniform());
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(e.weight[c], 1.0f, 1e-4f);
    }

    // The furnace of emitter_test.cpp with the light as an image file: the same image within
    // the estimators' noise (different streams: the image's sampler warps u differently).
    Image file(8, 8);
    for (RGB& p : file.pixels) p = RGB(1.0f);
    writeImage(dir_ / "white.pfm", file);
    const std::string scene = R"({
  "camera": {"position": [0, -4, 0], "look_at": [0, 0, 0], "up": [0, 0, 1], "fov": 20,
             "width": 32, "height": 32},
  "render": {"photons": 200000, "caustic_photons": 0, "spp": 16, "gather_rays": 32},
  "materials": {"grey": {"diffuse": [0.5, 0.5, 0.5]}},
  "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.5, "material": "grey"}],
  "lights": [LIGHT]
})";
    auto withLight = [&](const std::string& light) {
        std::string s = scene;
        s.replace(s.find("LIGHT"), 5, light);
        return parseScene(s, "env.json", dir_, nullptr);
    };
    for (Integrator integrator : {Integrator::Path, Integrator::PhotonMap}) {
        SceneDescription a = withLight(R"({"type": "environment", "radiance": [1, 1, 1]})");
        SceneDescription b =
            withLight(R"({"type": "environment", "file": "white.pfm", "mapping": "equal-area"})");
        a.render.integrator = b.render.integrator = integrator;
        Scene sa(std::move(a)), sb(std::move(b));
        const double ma = test::imageMean(render(sa, Progress::Style::Quiet).image);
        const double mb = test::imageMean(render(sb, Progress::Style::Quiet).image);
        // The background (~80% of pixels) is exactly 1 in both; the sphere's ~200 pixels differ
        // by noise: path tracer ~0.5% per pixel at 16 spp / √200 → 0.04% of the mean; the
        // photon mapper's two maps of 200k photons ~1% on the sphere, 0.2% of the mean.
        EXPECT_NEAR(mb / ma, 1.0, integrator == Integrator::Path ? 2e-3 : 1e-2);
    }
}

TEST_F(EnvironmentLight, PhotonPowerAddsUpToPhi) {
    // A coloured image: each photon carries L / (p_ω ∫L dω) of Φ / n_e per channel, 1 on
    // average; a grey image: exactly 1 for every photon (equal powers, Jensen eq. 1).
    Image image(16, 16);
    Rng values(3, 4);
    for (RGB& p : image.pixels) {
        const float v = values.uniform() < 0.3f ? 0.0f : values.uniform() * 10;
        p = RGB(v * values.uniform(), v * 0.5f, v * values.uniform());
    }
    Light colour = Light::environment(
        std::make_shared<const EnvironmentMap>(image, EnvironmentMapping::EqualArea, Affine3()));
    for (RGB& p : image.pixels) p = RGB(p.g);
    Light grey = Light::environment(std::make_shared<const EnvironmentMap>(
        image, EnvironmentMapping::Equirectangular, Affine3()));
    Bounds3 b;
    b.extend({0, 0, 0});
    b.extend({1, 1, 1});
    colour.setSceneBounds(b);
    grey.setSceneBounds(b);
    const int n = 100000;
    double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
    Rng rng(5, 6);
    for (int i = 0; i < n; ++i) {
        const EmittedPhoton e =
            colour.emit(rng.uniform(), rng.uniform(), rng.uniform(), rng.uniform());
        for (int c = 0; c < 3; ++c) {
            sum[c] += e.weight[c];
            sum2[c] += double(e.weight[c]) * e.weight[c];
        }
        const EmittedPhoton g = grey.emit(rng.uniform(), rng.uniform(), 0.5f, 0.5f);
        ASSERT_NEAR(g.weight.r, 1.0f, 2e-4f);
        ASSERT_EQ(g.weight.r, g.weight.b);
    }
    for (int c = 0; c < 3; ++c) {
        // Σ (Φ / n) w = Φ · mean w: the mean against 1 within 4 standard errors.
        const double mean = sum[c] / n, sigma = std::sqrt((sum2[c] / n - mean * mean) / n);
        EXPECT_NEAR(mean, 1.0, 4 * sigma + 1e-6) << "channel " << c;
        EXPECT_GT(sigma, 0);
    }
    // Φ = πR² ∫L dω.
    const float R = b.boundingRadius() * 1.001f;
    EXPECT_NEAR(grey.power().g, kPi * R * R * grey.environmentMap()->integral().g,
                1e-4f * grey.power().g);
}

TEST_F(EnvironmentLight, PhotonFluxIntoASphereIsTheClosedForm) {
    // Every direction sees a sphere of radius r as a disc of area πr², so the flux the
    // environment sends into it is Φ_s = πr² ∫L dω, wherever it stands inside the scene's
    // bounds; with nearest-texel lookup on an equal-area image (every texel 4π/N of solid
    // angle) ∫L dω = 4π · the texels' mean. The photons that hit it (each Φ/n · w) must carry
    // that: emission directions, disc origins and weights together, against a figure the
    // sampler does not compute.
    const int side = 24;
    Image image(side, side);
    Rng values(7, 8);
    double mean[3] = {0, 0, 0};
    for (RGB& p : image.pixels) {
        const float v = values.uniform() < 0.2f ? 40.0f : values.uniform();
        p = RGB(v * values.uniform(), v * values.uniform(), v * values.uniform());
        for (int c = 0; c < 3; ++c) mean[c] += double(p[c]) / (side * side);
    }
    Light light = Light::environment(
        std::make_shared<const EnvironmentMap>(image, EnvironmentMapping::EqualArea, Affine3()));
    Bounds3 b;
    b.extend({0, 0, 0});
    b.extend({2, 1, 1});
    light.setSceneBounds(b);
    const Vec3 centre(1.6f, 0.3f, 0.7f);  // off the bounds' centre
    const float r = 0.25f;
    const int n = 400000;
    double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
    Rng rng(9, 10);
    for (int i = 0; i < n; ++i) {
        const EmittedPhoton e =
            light.emit(rng.uniform(), rng.uniform(), rng.uniform(), rng.uniform());
        // The ray o + t d (t > 0) meets the sphere iff its closest approach is within r.
        const Vec3 oc = centre - e.origin;
        const float t = dot(oc, e.direction);
        if (t <= 0 || lengthSquared(oc - e.direction * t) > r * r) continue;
        for (int c = 0; c < 3; ++c) {
            const double flux = double(light.power()[c]) / n * e.weight[c];
            sum[c] += flux;
            sum2[c] += flux * flux;
        }
    }
    for (int c = 0; c < 3; ++c) {
        const double expected = kPi * r * r * 4 * kPi * mean[c];
        // σ of the sum of n draws from its second moment (~2% here; 4σ).
        const double sigma = std::sqrt(std::max(0.0, sum2[c] - sum[c] * sum[c] / n));
        EXPECT_NEAR(sum[c], expected, 4 * sigma) << "channel " << c;
        EXPECT_LT(sigma, 0.03 * expected);
    }
}

/// A floor and a sphere under `light`: a directional light of irradiance 2, or the same light
/// as one bright texel of a 128 × 128 equal-area image.
std::string sunScene(const std::string& light, Integrator integrator, const char* mode) {
    const char* name = integrator == Integrator::Path    ? "path"
                       : integrator == Integrator::Light ? "light"
                                                         : "photonmap";
    return std::string(R"({
  "camera": {"position": [0, -3, 3], "look_at": [0, 0, 0], "up": [0, 0, 1], "fov": 35,
             "width": 32, "height": 32},
  "render": {"integrator": ")") +
           name + R"(", "mode": ")" + mode + R"(", "spp": 8, "photons": 300000,
             "caustic_photons": 0, "k": 100, "max_radius": 0.2, "gather_rays": 16},
  "materials": {"grey": {"diffuse": [0.5, 0.5, 0.5]}},
  "shapes": [{"type": "quad", "corner": [-2, -2, 0], "edge1": [4, 0, 0], "edge2": [0, 4, 0],
              "material": "grey"},
             {"type": "sphere", "center": [0, 0, 0.5], "radius": 0.5, "material": "grey"}],
  "lights": [)" +
           light + "]}";
}

TEST_F(EnvironmentLight, BrightTexelIsADirectionalLight) {
    // The texel (40, 77) of 128²: its centre direction w, solid angle Ω = 4π / 128² (≈ 1° across,
    // so the shadow's penumbra is ~1°: a few pixels' edge, no change of the mean beyond 0.1%).
    const int n = 128, tx = 40, ty = 77;
    const Vec3 w = equalAreaSquareToSphere({(tx + 0.5f) / n, (ty + 0.5f) / n});
    ASSERT_GT(w.z, 0.3f);  // above the floor
    const float E = 2, omega = 4 * kPi / (n * n);
    Image image(n, n);
    image.at(tx, ty) = RGB(E / omega);
    writeImage(dir_ / "sun.pfm", image);
    char dirText[128];
    std::snprintf(dirText, sizeof dirText, "[%.9g, %.9g, %.9g]", -w.x, -w.y, -w.z);
    const std::string directional = std::string(R"({"type": "directional", "direction": )") +
                                    dirText + R"(, "irradiance": [2, 2, 2]})";
    const std::string texel =
        R"({"type": "environment", "file": "sun.pfm", "mapping": "equal-area"})";
    struct Case {
        Integrator integrator;
        const char* mode;
        double tolerance;
    };
    // Path tracer: both lights are sampled exactly (the texel's extent aside); the indirect
    // light between floor and sphere is noisy: ~0.3% of the mean at 8 spp over 1024 pixels.
    // Photon mapper, full: direct light as the path tracer, indirect from the global map. Mode
    // photons: the global map seen directly; the directional light's projection map sends
    // photons only toward the scene, the texel's fill the whole disc: the same expectation, its
    // own noise, ~0.5–1% on 300k photons (measured 0.9%). Light tracer: likewise (0.8%).
    for (const Case& c :
         {Case{Integrator::Path, "full", 0.01}, Case{Integrator::PhotonMap, "full", 0.015},
          Case{Integrator::PhotonMap, "photons", 0.03}, Case{Integrator::Light, "full", 0.03}}) {
        Scene a(parseScene(sunScene(directional, c.integrator, c.mode), "sun.json", dir_, nullptr));
        Scene b(parseScene(sunScene(texel, c.integrator, c.mode), "sun.json", dir_, nullptr));
        const Image ia = render(a, Progress::Style::Quiet).image;
        const Image ib = render(b, Progress::Style::Quiet).image;
        const double ma = test::imageMean(ia), mb = test::imageMean(ib);
        EXPECT_GT(ma, 0.05);
        EXPECT_NEAR(mb / ma, 1.0, c.tolerance) << (c.integrator == Integrator::Path    ? "path"
                                                   : c.integrator == Integrator::Light ? "light"
                                                                                       : c.mode);
        // The shadow falls in the same place: a 16×16 block at the sphere's foot agrees too.
        EXPECT_NEAR(test::blockMean(ib, 1, 1), test::blockMean(ia, 1, 1),
                    3 * c.tolerance * ma + 0.01);
    }
}

TEST_F(EnvironmentLight, JsonFileRotateScaleAndErrors) {
    // Equirectangular: one bright texel a quarter of the way across the middle rows (u = 0.25:
    // the −x side, level); rotated 90° about +y, −x turns to +z.
    Image image(8, 4);
    image.at(2, 1) = RGB(3);
    image.at(2, 2) = RGB(3);
    writeImage(dir_ / "ll.pfm", image);
    const std::string head =
        R"({"camera": {"position": [0, -3, 0], "look_at": [0, 0, 0], "up": [0, 0, 1]},
  "materials": {"m": {"diffuse": [0.5, 0.5, 0.5]}},
  "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}],
  "lights": [)";
    SceneDescription d = parseScene(head + R"({"type": "environment", "file": "ll.pfm", "scale": 2,
                  "rotate": {"axis": [0, 1, 0], "angle": 90}}]})",
                                    "s.json", dir_, nullptr);
    ASSERT_EQ(d.lights.size(), 1u);
    const Light& l = d.lights[0];
    ASSERT_NE(l.environmentMap(), nullptr);
    EXPECT_EQ(l.emittedRadiance({0, 0, 1}, {}), RGB(6));
    EXPECT_EQ(l.emittedRadiance({-1, 0, 0}, {}), RGB(0));
    EXPECT_EQ(d.inputs.back(), dir_ / "ll.pfm");

    auto message = [&](const std::string& light) {
        try {
            parseScene(head + light + "]}", "bad.json", dir_, nullptr);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message(R"({"type": "environment", "file": "missing.pfm"})"),
              "bad.json:4:46: lights[0].file: " + (dir_ / "missing.pfm").string() +
                  ": cannot open: No such file or directory");
    EXPECT_EQ(message(R"({"type": "environment", "file": "ll.pfm", "mapping": "equal-area"})"),
              "bad.json:4:46: lights[0].file: " + (dir_ / "ll.pfm").string() +
                  ": an equal-area environment image must be square, this one is 8x4");
    EXPECT_EQ(message(R"({"type": "environment", "file": "ll.pfm", "mapping": "cube"})"),
              "bad.json:4:67: lights[0].mapping: unknown mapping 'cube' (known: "
              "equirectangular, equal-area)");
    EXPECT_EQ(message(R"({"type": "environment", "radiance": [1, 1, 1], "file": "ll.pfm"})"),
              "bad.json:4:50: lights[0].radiance: give either 'radiance' or 'file', not both");
    EXPECT_EQ(
        message(
            R"({"type": "environment", "radiance": [1, 1, 1], "rotate": {"axis": [0, 0, 1], "angle": 3}})"),
        "bad.json:4:71: lights[0].rotate: 'rotate' needs 'file'");
    test::writeFile(dir_ / "junk.png", "not an image");
    EXPECT_NE(message(R"({"type": "environment", "file": "junk.png"})")
                  .find("junk.png: cannot read the image"),
              std::string::npos);
}

TEST_F(EnvironmentLight, EightBitImagesAreDecodedFromSrgb) {
    // pbrt-v4 reads an 8-bit light image as sRGB, whatever its extension (an image texture's
    // default is sRGB only for .png); JSON does the same. A 4 × 2 uncompressed 24-bit TGA of
    // code 124, which decodes to 0.2016 (a linear reading would give 124 / 255 = 0.486).
    std::string tga = {0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 4, 0, 2, 0, 24, 0};
    tga += std::string(4 * 2 * 3, char(124));
    test::writeFile(dir_ / "sky.tga", tga);
    const SceneDescription d = parseScene(
        R"({"camera": {"position": [0, -3, 0], "look_at": [0, 0, 0], "up": [0, 0, 1]},
  "materials": {"m": {"diffuse": [0.5, 0.5, 0.5]}},
  "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}],
  "lights": [{"type": "environment", "file": "sky.tga"}]})",
        "s.json", dir_, nullptr);
    EXPECT_NEAR(d.lights[0].emittedRadiance({0, 0, 1}, {}).g, 0.2016f, 1e-3f);
}

TEST_F(EnvironmentLight, PbrtFilenameRotationIlluminanceAndErrors) {
    // pbrt-v4's equal-area image, +z up in the light's space; the file's CTM turns it. One bright
    // texel at the square's centre (+z): with "Rotate -90 1 0 0" light +z goes to pbrt's +y, which
    // our handedness mirror (x → −x) leaves +y.
    Image image(5, 5);
    image.at(2, 2) = RGB(1);
    writeImage(dir_ / "sky.pfm", image);
    const std::string head = R"(LookAt 0 0 -5  0 0 0  0 1 0
Camera "perspective"
WorldBegin
Shape "sphere" "float radius" 1
)";
    SceneDescription d = parsePbrtScene(head + R"(AttributeBegin
  Rotate -90 1 0 0
  LightSource "infinite" "string filename" "sky.pfm" "float scale" 3
AttributeEnd
)",
                                        "s.pbrt", dir_, nullptr);
    ASSERT_EQ(d.lights.size(), 1u);
    EXPECT_EQ(d.lights[0].emittedRadiance({0, 1, 0}, {}), RGB(3));
    EXPECT_EQ(d.lights[0].emittedRadiance({0, 0, 1}, {}), RGB(0));

    // "illuminance": pbrt-v4 scales the image so that Σ over texels above the horizon of
    // Y · cos θ · 2π / N is the value given. A uniform image: Σ Y cos θ / N over the upper half
    // is ~1/4 (the mean of cos θ over a hemisphere, 1/2, times half the texels).
    Image white(32, 32);
    for (RGB& p : white.pixels) p = RGB(1);
    writeImage(dir_ / "white.pfm", white);
    SceneDescription u = parsePbrtScene(
        head + R"(LightSource "infinite" "string filename" "white.pfm" "float illuminance" 10)",
        "u.pbrt", dir_, nullptr);
    double sum = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            const Vec3 w = equalAreaSquareToSphere({(x + 0.5f) / 32, (y + 0.5f) / 32});
            if (w.z > 0) sum += w.z;
        }
    const double expected = 10 / (sum * 2 * kPi / (32 * 32));
    EXPECT_NEAR(u.lights[0].emittedRadiance({0, 0, 1}, {}).g, expected, 1e-4 * expected);
    EXPECT_NEAR(expected, 10 / (kPi / 2), 0.02 * expected);

    auto message = [&](const std::string& text) {
        try {
            parsePbrtScene(head + text, "bad.pbrt", dir_, nullptr);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message(R"(LightSource "infinite" "string filename" "nope.pfm")"),
              "bad.pbrt:5:24: environment map \"nope.pfm\": " + (dir_ / "nope.pfm").string() +
                  ": cannot open: No such file or directory");
    EXPECT_EQ(message(R"(LightSource "infinite" "string filename" "sky.pfm" "rgb L" [1 1 1])"),
              "bad.pbrt:5:52: infinite: give either \"L\" or \"filename\", not both (as pbrt-v4)");
    Image wide(4, 2);
    writeImage(dir_ / "wide.pfm", wide);
    EXPECT_EQ(message(R"(LightSource "infinite" "string filename" "wide.pfm")"),
              "bad.pbrt:5:24: environment map \"wide.pfm\": an equal-area environment image must "
              "be square, this one is 4x2");
}

}  // namespace
}  // namespace pm
