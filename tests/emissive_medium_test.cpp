// Emissive media as photon emitters (src/scene/emissive_region.h): their photons' power
// (Jensen's eq. 1 with Φ = 4π σa Le V), and Kirchhoff's closed cavity, where every integrator
// must see L = Le.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <utility>

#include "core/sampling.h"
#include "expect_error.h"
#include "io/scene_file.h"
#include "io/scene_json.h"
#include "io/stats_json.h"
#include "photon/photon_tracer.h"
#include "photon/photon_walk.h"
#include "render/path_integrator.h"
#include "render/photon_integrator.h"
#include "render/renderer.h"
#include "render/sppm.h"
#include "scene/emissive_region.h"
#include "scene/scene.h"
#include "temp_dir.h"

namespace pm {
namespace {

SceneDescription parse(const std::string& text) {
    std::vector<std::string> warnings;
    return parseScene(text, "t.json", ".", &warnings);
}

/// Kirchhoff's cavity: the box [−1, 1]³ with white walls (albedo 1, normals out) that hold
/// `glow` inside, the camera in it. In equilibrium the radiance is Le everywhere and in every
/// direction, whatever σa, σs and g: nothing else emits, and white walls and scattering only
/// redirect light that is the same in every direction.
std::string cavity(const std::string& glow) {
    std::string shapes;
    const char* faces[6][3] = {
        {"[-1, -1, -1]", "[2, 0, 0]", "[0, 2, 0]"}, {"[-1, -1, 1]", "[0, 2, 0]", "[2, 0, 0]"},
        {"[-1, -1, -1]", "[0, 0, 2]", "[2, 0, 0]"}, {"[-1, 1, -1]", "[2, 0, 0]", "[0, 0, 2]"},
        {"[-1, -1, -1]", "[0, 2, 0]", "[0, 0, 2]"}, {"[1, -1, -1]", "[0, 0, 2]", "[0, 2, 0]"}};
    for (const auto& f : faces)
        shapes += std::string(shapes.empty() ? "" : ",\n") + R"({"type": "quad", "corner": )" +
                  f[0] + R"(, "edge1": )" + f[2] + R"(, "edge2": )" + f[1] +
                  R"(, "material": "white", "interior": "glow", "exterior": "vacuum"})";
    // The walls' outside must be another medium for them to bound the glow: a vacuum.
    return R"({"media": {"glow": )" + glow + R"(, "vacuum": {"sigma_a": [0, 0, 0]}},
      "camera": {"position": [0, 0, 0], "look_at": [0, 0, 1], "width": 8, "height": 8,
                 "medium": "glow"},
      "render": {"max_depth": 10000},
      "materials": {"white": {"diffuse": [1, 1, 1]}},
      "shapes": [)" +
           shapes +
           R"(],
      "lights": []})";
}

constexpr const char* kScattering =
    R"({"sigma_a": [0.5, 0.5, 0.5], "sigma_s": [1, 1, 1], "g": 0.3, "emission": [1, 1, 1]})";
constexpr const char* kAbsorbing = R"({"sigma_a": [0.8, 0.8, 0.8], "emission": [1, 1, 1]})";

TEST(EmissiveMedium, RegionIsTheBoxOfTheShapesItFills) {
    const SceneDescription d = parse(cavity(kScattering));
    const std::vector<EmissiveRegion> regions = emissiveRegions(d);
    ASSERT_EQ(regions.size(), 1u);
    EXPECT_EQ(regions[0].medium, 0);
    EXPECT_NEAR(regions[0].box.lo.x, -1.0f, 1e-6f);
    EXPECT_NEAR(regions[0].box.hi.z, 1.0f, 1e-6f);
    // 4π σa Le V = 4π · 0.5 · 1 · 8.
    EXPECT_NEAR(regions[0].power.g, 16 * kPi, 1e-3f);
}

TEST(EmissiveMedium, PhotonsCarryThePowerOfTheVolumeTheMediumFills) {
    // A sphere of radius 0.5 filled with an absorbing, emitting medium in a black room: the
    // photons leave from its box, those outside the sphere carry nothing, and their sum is
    // 4π σa Le (4/3 π r³) per channel. Binomial noise: each of the n photons carries Φ_box / n
    // with probability π/6 (the sphere's share of its box), a relative σ of
    // √((1 − π/6) / (π/6 n)) = 0.30% for n = 10⁵; 1.5% is 5σ.
    const std::string text = R"({"media": {"ember": {"sigma_a": [2, 1, 0.5],
        "emission": [1, 3, 4]}},
      "camera": {"position": [0, -3, 0], "look_at": [0, 0, 0], "up": [0, 0, 1], "width": 8,
                 "height": 8},
      "materials": {"black": {"diffuse": [0, 0, 0]}},
      "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.5, "material": "none",
                  "interior": "ember"},
                 {"type": "quad", "corner": [-5, -5, -2], "edge1": [10, 0, 0],
                  "edge2": [0, 10, 0], "material": "black"}],
      "lights": []})";
    Scene scene(parse(text));
    PhotonTracingOptions opt;
    opt.globalPhotons = 100000;
    opt.causticPhotons = 0;
    std::vector<ProjectionMap> maps;
    std::vector<LightStats> stats;
    const std::vector<PhotonEmitter> emitters =
        planPhotonPass(scene, opt, PhotonPass::Global, maps, stats);
    ASSERT_EQ(emitters.size(), 1u);
    ASSERT_NE(emitters[0].region, nullptr);
    EXPECT_FALSE(emitters[0].directByLightSampling());
    EXPECT_EQ(emitters[0].count, opt.globalPhotons);
    RGB sum;
    for (int64_t i = 0; i < emitters[0].count; ++i) {
        Rng rng(1, streamId(emitters[0].stream, static_cast<uint64_t>(i)));
        const PhotonStart s = emitPhoton(scene, emitters[0], rng);
        if (!s.power.isBlack()) {
            EXPECT_EQ(s.medium, 0);
        }
        sum += s.power;
    }
    const double volume = 4.0 / 3.0 * kPi * 0.125;
    const RGB expected(static_cast<float>(4 * kPi * 2 * 1 * volume),
                       static_cast<float>(4 * kPi * 1 * 3 * volume),
                       static_cast<float>(4 * kPi * 0.5 * 4 * volume));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[c] / expected[c], 1.0, 0.015) << c;
}

/// The mean over `n` camera rays from random points inside the cavity in random directions.
template <typename Li>
double cavityMean(Li&& li, int n) {
    Rng rng(1, 1);
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        const Vec3 o(1.8f * rng.uniform() - 0.9f, 1.8f * rng.uniform() - 0.9f,
                     1.8f * rng.uniform() - 0.9f);
        const Vec3 d = sampleUniformSphere(rng.uniform(), rng.uniform());
        sum += li(Ray{o, d, 0.0f}, rng).average();
    }
    return sum / n;
}

TEST(EmissiveMedium, PathTracerSeesLeInKirchhoffsCavity) {
    for (const char* glow : {kScattering, kAbsorbing}) {
        Scene scene(parse(cavity(glow)));
        PathIntegrator path(scene, scene.settings());
        // Per-ray σ about 0.5 (where the ray's collision or wall falls), 10⁴ rays: 0.5%; the
        // 2.5% is 5σ.
        const double mean =
            cavityMean([&](const Ray& r, Rng& rng) { return path.Li(r, rng); }, 10000);
        // Measured 0.990 (scattering), 1.001 (absorbing).
        EXPECT_NEAR(mean, 1.0, 0.025) << glow;
    }
}

TEST(EmissiveMedium, PhotonMapperSeesLeInKirchhoffsCavity) {
    // Without the medium's photons the walls' estimates would be black and the fog's
    // in-scattering would lack the volume map: only the camera rays' (and gather rays') own
    // collisions would take the medium's light. Measured: 0.991 and 0.993 (scattering, photons
    // and full mode), 0.993 and 1.001 (absorbing).
    for (const char* glow : {kScattering, kAbsorbing}) {
        for (RenderMode mode : {RenderMode::Photons, RenderMode::Full}) {
            SCOPED_TRACE(std::string(glow) + (mode == RenderMode::Full ? ", full" : ", photons"));
            SceneDescription d = parse(cavity(glow));
            d.render.photons = 50000;
            d.render.k = 50;
            d.render.maxRadius = 0.5f;
            d.render.mode = mode;
            d.render.gatherRays = 4;
            d.render.precomputeIrradiance = false;
            Scene scene(std::move(d));
            Stats stats;
            const PhotonMaps maps = buildPhotonMaps(scene, stats);
            EXPECT_GT(maps.global.size(), 0u);
            PhotonIntegrator photon(scene, maps.global, maps.caustic, maps.irradiance,
                                    scene.settings(), &maps.volume);
            EstimateScratch scratch;
            const double mean = cavityMean(
                [&](const Ray& r, Rng& rng) { return photon.Li(r, rng, scratch); }, 4000);
            // Within 4%, as the scattering furnace of medium_walk_test.cpp: eq. 7's k/(k − 1)
            // of +2% at k = 50 (in 2-D and 3-D alike), discs and spheres cut by the walls, and
            // about 1% of noise from 4000 rays.
            EXPECT_NEAR(mean, 1.0, 0.04);
        }
    }
}

TEST(EmissiveMedium, SppmSeesLeInKirchhoffsCavity) {
    SceneDescription d = parse(cavity(kScattering));
    d.render.photonsPerPass = 20000;
    d.render.passes = 32;
    Scene scene(std::move(d));
    Stats stats;
    const Image image = renderSppm(scene, Progress::Style::Quiet, stats);
    double sum = 0;
    for (const RGB& p : image.pixels) sum += p.average();
    // 64 pixels × 32 passes of one camera ray each (σ ≈ 0.5 per ray before the photons'
    // noise): about 1.1% for the image mean; the radii shrink from their start, and 4% holds
    // their bias as in the photon mapper's test.
    EXPECT_NEAR(sum / static_cast<double>(image.pixels.size()), 1.0, 0.04);
    // The statistics name the medium and its photons: all of each pass's, of the box's power
    // 4π σa Le V = 4π · 0.5 · 8 over them (eq. 1).
    EXPECT_TRUE(stats.lights.empty());
    ASSERT_EQ(stats.emissiveMedia.size(), 1u);
    const MediumEmissionStats& glow = stats.emissiveMedia[0];
    EXPECT_EQ(glow.medium, "glow");
    EXPECT_EQ(glow.emission.global.photonsEmitted, 20000);
    EXPECT_NEAR(glow.emission.global.photonPower.g * 20000, 4 * kPi * 0.5 * 8, 1e-3);
    const nlohmann::json j = statsToJson(stats);
    EXPECT_EQ(j.at("emissive_media").at(0).at("medium"), "glow");
    EXPECT_EQ(j.at("emissive_media").at(0).at("photons_emitted"), 20000);
}

TEST(EmissiveMedium, PowerBeyondAFloatIsAnErrorNamingTheMedium) {
    // A sphere of radius 10¹⁶ (within the coordinate limit): 4π σa Le V ≈ 5·10⁴⁸, no float.
    const std::string text = R"({"media": {"sun": {"sigma_a": [1, 1, 1], "emission": [1, 1, 1]},
        "vacuum": {}},
      "camera": {"position": [0, 0, -3e16], "look_at": [0, 0, 0], "width": 8, "height": 8},
      "materials": {"grey": {"diffuse": [0.5, 0.5, 0.5]}},
      "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1e16, "material": "grey",
                  "interior": "sun", "exterior": "vacuum"}],
      "lights": []})";
    test::expectError([&] { Scene scene(parse(text)); },
                      {"t.json", "medium \"sun\": the power it emits", "too large for a float"});
}

TEST(EmissiveMedium, MediumThatFillsNoShapeIsAWarning) {
    const std::filesystem::path dir = test::freshTestDirectory("pm-emissive-medium");
    const std::filesystem::path file = dir / "air.json";
    test::writeFile(file, R"({"media": {"air": {"sigma_a": [0.1, 0.1, 0.1], "emission": [1, 1, 1]}},
          "camera": {"position": [0, 0, 0], "look_at": [0, 0, 1], "medium": "air"},
          "materials": {"grey": {"diffuse": [0.5, 0.5, 0.5]}},
          "shapes": [{"type": "quad", "corner": [-1, -1, 2], "edge1": [2, 0, 0],
                      "edge2": [0, 2, 0], "material": "grey"}], "lights": []})");
    std::vector<std::string> warnings;
    const SceneDescription d = loadSceneFile(file.string(), &warnings, false);
    std::filesystem::remove_all(dir);
    EXPECT_TRUE(emissiveRegions(d).empty());
    bool found = false;
    for (const std::string& w : warnings)
        found = found || (w.find("medium \"air\" emits but is the inside of no shape") !=
                              std::string::npos &&
                          w.find("air.json") != std::string::npos);
    EXPECT_TRUE(found);
}

}  // namespace
}  // namespace pm
