// SPPM (render/sppm.h): analytic scenes, convergence, the caustic against the light tracer,
// determinism, the visible-point grid, checkpoints and resume.
#include "render/sppm.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include "caustic_window.h"
#include "core/error.h"
#include "io/checkpoint.h"
#include "io/scene_json.h"
#include "render/light_tracer.h"
#include "render/renderer.h"
#include "render/visible_point_grid.h"
#include "scene/scene.h"
#include "temp_dir.h"
#include "test_scenes.h"

namespace pm {
namespace {

namespace fs = std::filesystem;

/// `passes` passes (in total) on `state`.
void runTo(const SppmRenderer& sppm, SppmState& state, int passes) {
    SppmControl control;
    control.passes = passes;
    Stats stats;
    sppm.run(state, control, Progress::Style::Quiet, stats);
}

Image sppmImage(const Scene& scene, int passes) {
    SppmRenderer sppm(scene);
    SppmState st = sppm.initialState();
    runTo(sppm, st, passes);
    return sppm.image(st);
}

double rmseAgainst(const Image& image, double expected) {
    double sum = 0;
    for (const RGB& p : image.pixels) sum += (p.average() - expected) * (p.average() - expected);
    return std::sqrt(sum / static_cast<double>(image.pixels.size()));
}

/// The furnace (L = 1 everywhere: tests/analytic_test.cpp) with fewer photons per pass.
Scene furnace(uint64_t seed) {
    SceneDescription desc = test::shippedScene("furnace.json");
    desc.render.seed = seed;
    desc.render.photonsPerPass = 20000;
    return Scene(std::move(desc));
}

// Direct light is a light sample (exact for the point light up to the pixel's jitter), so the
// photons bring the indirect half, L − ρΦ/(4π²R²) = 0.5; a spherical cap within chord r has
// area πr² exactly, so the disc estimate has no boundary bias here. Seeds 0..3 at 64 passes
// give means 0.9983, 1.0005, 0.9988, 0.9993 (σ ≈ 0.1%) and 16×16 blocks within 3% (pixel
// RMSE 4.9%; a block averages ~256 pixels sharing photons over discs of ~2 pixels: σ ≈ 0.6%).
TEST(Sppm, FurnaceWithinOnePercent) {
    Scene scene = furnace(0);
    Image image = sppmImage(scene, 64);
    EXPECT_NEAR(test::imageMean(image), 1.0, 0.01);
    for (int by = 0; by < image.height / 16; ++by)
        for (int bx = 0; bx < image.width / 16; ++bx)
            EXPECT_NEAR(test::blockMean(image, bx, by), 1.0, 0.03)
                << "block (" << bx << ", " << by << ")";
}

// Pixel RMSE against L = 1: seeds 0..3 give RMSE(16) / RMSE(4) = 0.622, 0.643, 0.633, 0.632
// (the photons kept grow as n^α, so the variance falls as n^(−α) and the RMSE as
// 4^(−α/2) = 0.63 for α = 2/3).
TEST(Sppm, FurnaceErrorShrinksWithPasses) {
    for (uint64_t seed : {0u, 1u}) {
        Scene scene = furnace(seed);
        const double n = rmseAgainst(sppmImage(scene, 4), 1.0);
        const double n4 = rmseAgainst(sppmImage(scene, 16), 1.0);
        EXPECT_LT(n4, 0.75 * n) << "seed " << seed;
    }
}

// L = ρΦh / (4π²d³) (Φ = 100, h = 1, ρ = 0.6): only direct light, by one light sample per pass
// (exact for a point light); photons that leave the plane never return. The jitter over a
// pixel averages L over its footprint: off the pixel-centre value by (pixel / d)² ~ 1e-4.
TEST(Sppm, PointLightPlaneWithinOnePercent) {
    Scene scene(test::shippedScene("point-light-plane.json"));
    Image image = sppmImage(scene, 4);
    const Camera& camera = scene.camera();
    const float phi = 100, h = 1, rho = 0.6f;
    for (int by = 0; by < image.height / 16; ++by)
        for (int bx = 0; bx < image.width / 16; ++bx) {
            double expected = 0, got = 0;
            for (int y = by * 16; y < by * 16 + 16; ++y)
                for (int x = bx * 16; x < bx * 16 + 16; ++x) {
                    Ray r = camera.generateRay(x + 0.5f, y + 0.5f);
                    Vec3 p = r.o + r.d * (-r.o.z / r.d.z);
                    float d = length(p - Vec3(0, 0, 1));
                    expected += rho * phi * h / (4 * kPi * kPi * d * d * d);
                    got += image.at(x, y).average();
                }
            EXPECT_NEAR(got / expected, 1.0, 0.01) << "block (" << bx << ", " << by << ")";
        }
}

// The caustic region (tests/caustic_window.h: floor seen directly, reference above twice the
// direct level) against the light tracer with 4M photons (noise < 0.5%). SPPM's bias is the
// blur of the sharp caustic by the radius, shrinking with the passes (default radius 0.0135
// here): seeds 0..2 give 0.971, 0.979, 0.982 at 16 passes and 0.989, 0.990, 0.992 at 64.
TEST(Sppm, CausticRegionMatchesTheLightTracer) {
    SceneDescription lightDesc = test::causticScene();
    lightDesc.render.photons = 4000000;
    Scene lightScene(std::move(lightDesc));
    Stats stats;
    Image reference = traceLightImage(lightScene, Progress::Style::Quiet, stats);
    Scene scene(test::causticScene());
    Image image = sppmImage(scene, 64);

    std::vector<bool> floor = test::directFloorPixels(lightScene);
    const double threshold = 2 * test::directLevel(lightScene);
    double sumRef = 0, sumSppm = 0;
    int pixels = 0;
    for (size_t i = 0; i < reference.pixels.size(); ++i) {
        if (!floor[i] || !(reference.pixels[i].average() > threshold)) continue;
        ++pixels;
        sumRef += reference.pixels[i].average();
        sumSppm += image.pixels[i].average();
    }
    EXPECT_GT(pixels, 200);
    EXPECT_NEAR(sumSppm / sumRef, 1.0, 0.05);
}

/// A small, quick caustic render for the exactness tests.
SceneDescription smallCaustic() {
    SceneDescription desc = test::causticScene();
    desc.camera.width = 48;
    desc.camera.height = 36;
    desc.render.photonsPerPass = 10000;
    desc.render.integrator = Integrator::Sppm;
    return desc;
}

class SppmDeterminism : public ::testing::TestWithParam<bool> {};

// Guided or not (the guide of each pass comes from the passes before it).
TEST_P(SppmDeterminism, AcrossThreadCounts) {
    SceneDescription desc = smallCaustic();
    desc.render.guideEmission = GetParam();
    Scene scene(desc);
    Image many = sppmImage(scene, 3);
    Image one;
    {
        tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
        one = sppmImage(scene, 3);
    }
    EXPECT_EQ(many.pixels, one.pixels);
    EXPECT_EQ(sppmImage(scene, 3).pixels, many.pixels);
    // render() dispatches to it with the scene's passes.
    desc.render.passes = 3;
    Scene viaRender(desc);
    EXPECT_EQ(render(viaRender, Progress::Style::Quiet).image.pixels, many.pixels);
    desc.render.seed = 9;
    Scene reseeded(std::move(desc));
    EXPECT_NE(sppmImage(reseeded, 3).pixels, many.pixels);
}

INSTANTIATE_TEST_SUITE_P(Sppm, SppmDeterminism, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "Guided" : "Uniform"; });

// ---- Guided emission (render/sppm.h) ---------------------------------------------------------

/// `passes` SPPM passes of `desc`, guided or not; the final state into `state` if given.
Image sppmOf(SceneDescription desc, bool guided, int passes, SppmState* state = nullptr) {
    desc.render.integrator = Integrator::Sppm;
    desc.render.guideEmission = guided;
    Scene scene(std::move(desc));
    SppmRenderer sppm(scene);
    SppmState st = sppm.initialState();
    runTo(sppm, st, passes);
    if (state) *state = st;
    return sppm.image(st);
}

// Guided photons carry the ratio of the uniform density to the guided one, so the furnace stays
// at L = 1: the same tolerances as unguided (FurnaceWithinOnePercent). The camera sees part of
// the sphere, so the cells of the photons that land there first gain credit: the guide is not
// uniform.
TEST(Sppm, GuidedFurnaceWithinOnePercent) {
    SceneDescription desc = test::shippedScene("furnace.json");
    desc.render.photonsPerPass = 20000;
    SppmState st;
    const Image image = sppmOf(desc, true, 64, &st);
    EXPECT_NEAR(test::imageMean(image), 1.0, 0.01);
    for (int by = 0; by < image.height / 16; ++by)
        for (int bx = 0; bx < image.width / 16; ++bx)
            EXPECT_NEAR(test::blockMean(image, bx, by), 1.0, 0.03)
                << "block (" << bx << ", " << by << ")";
    ASSERT_FALSE(st.emissionVisible.empty());
    const auto [lo, hi] = std::minmax_element(st.emissionVisible.begin(), st.emissionVisible.end());
    EXPECT_GT(*hi, 1.5 * *lo);
}

// A room lit by the sky through a window (tests/test_scenes.h): unguided, most photons land on
// the ground outside. Against the path tracer at 4096 spp (its mean's noise ~0.1%), 16 passes of
// 5000 photons. Seeds 0..3 measured: the guided means +2.9%, +0.5%, +0.2%, +0.2% (the uniform
// ones +7.7%, +0.7%, −0.2%, +2.3%; SPPM's radius adds about +2% at 64 passes to both), so 5% is
// about three of their σ plus that; guided over uniform RMSE 0.86, 0.96, 1.04, 0.93; the
// photons reaching a visible point 4.7 and 6.2 times as many (seeds 0, 2) after the first
// (uniform) pass. Both without disc coverage, which this compares apart from: with it the
// uniform emission's dark edges go and its RMSE falls 8% on average over seeds 0..7, the
// guided one's (more photons in view, smaller radii sooner) rises 3%, and the ratio is 1.04 on
// average (0.87 to 1.17) against 0.93 (0.80 to 0.98) without.
TEST(Sppm, GuidedEmissionKeepsTheWindowRoomsMeanWithMorePhotonsInView) {
    const SceneDescription room = parseScene(test::kWindowRoom, "room.json", ".", nullptr);
    SceneDescription pathDesc = room;
    pathDesc.render.integrator = Integrator::Path;
    pathDesc.render.spp = 4096;
    Scene pathScene(std::move(pathDesc));
    const Image reference = render(pathScene, Progress::Style::Quiet).image;
    const double mean = test::imageMean(reference);
    auto rmse = [&](const Image& image) {
        double sum = 0;
        for (size_t i = 0; i < image.pixels.size(); ++i) {
            const double d = image.pixels[i].average() - reference.pixels[i].average();
            sum += d * d;
        }
        return std::sqrt(sum / static_cast<double>(image.pixels.size()));
    };
    for (uint64_t seed : {0u, 2u}) {
        SceneDescription desc = room;
        desc.render.photonsPerPass = 5000;
        desc.render.seed = seed;
        desc.render.discCoverage = false;
        SppmState first, last;
        sppmOf(desc, true, 1, &first);
        const Image guided = sppmOf(desc, true, 16, &last), uniform = sppmOf(desc, false, 16);
        EXPECT_NEAR(test::imageMean(guided) / mean, 1.0, 0.05) << "seed " << seed;
        EXPECT_LT(rmse(guided), 1.1 * rmse(uniform)) << "seed " << seed;
        // The first pass is uniform; the next 15 are guided.
        auto sum = [](const std::vector<double>& v) {
            double t = 0;
            for (double x : v) t += x;
            return t;
        };
        const double before = sum(first.emissionVisible) / 5000;
        const double after = (sum(last.emissionVisible) - sum(first.emissionVisible)) / (15 * 5000);
        EXPECT_GT(after, 2.5 * before) << "seed " << seed << ": " << before << " → " << after;
    }
}

// A near-mirror metal floor (roughness 0.002, not smooth enough to be a delta lobe) reflecting
// a white wall under a uniform sky. A density estimate on the floor would need photons within
// its narrow lobe: the camera path follows the glossy lobe to the wall instead. Against the path
// tracer at 1024 spp (two seeds' means agree to 0.003%): SPPM's mean measured −0.26% and −0.15%
// (seeds 1, 2), RMSE 0.044 and 0.044; ending the path on the floor gave +27% and +22%, RMSE 12
// and 9 (fireflies). So 1% on the mean and 0.1 on the RMSE.
TEST(Sppm, FollowsANearMirrorMetalInsteadOfEstimatingIt) {
    const char* kScene = R"({
  "camera": {"position": [0, 0, 1], "look_at": [0, 2, 0], "up": [0, 0, 1], "fov": 60,
             "width": 48, "height": 32},
  "render": {"max_depth": 8},
  "materials": {"white": {"diffuse": [0.8, 0.8, 0.8]},
                "metal": {"type": "conductor", "reflectance": [0.9, 0.9, 0.9], "roughness": 0.002,
                          "remaproughness": false}},
  "shapes": [
    {"type": "quad", "corner": [-4, -2, 0], "edge1": [8, 0, 0], "edge2": [0, 5, 0], "material": "metal"},
    {"type": "quad", "corner": [-4, 3, 0], "edge1": [8, 0, 0], "edge2": [0, 0, 4], "material": "white"}
  ],
  "lights": [{"type": "environment", "radiance": [1, 1, 1]}]
})";
    const SceneDescription desc = parseScene(kScene, "floor.json", ".", nullptr);
    SceneDescription pathDesc = desc;
    pathDesc.render.integrator = Integrator::Path;
    pathDesc.render.spp = 1024;
    Scene pathScene(std::move(pathDesc));
    const Image reference = render(pathScene, Progress::Style::Quiet).image;
    SceneDescription sppmDesc = desc;
    sppmDesc.render.photonsPerPass = 20000;
    sppmDesc.render.seed = 1;
    const Image image = sppmOf(sppmDesc, true, 64);
    EXPECT_NEAR(test::imageMean(image) / test::imageMean(reference), 1.0, 0.01);
    double sum = 0;
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        const double d = image.pixels[i].average() - reference.pixels[i].average();
        sum += d * d;
    }
    EXPECT_LT(std::sqrt(sum / static_cast<double>(image.pixels.size())), 0.1);
}

TEST(Sppm, GridFindsExactlyThePointsWithinTheirRadii) {
    // Brute force: a query visits every point whose own radius reaches it, once, and no other.
    // Radii from 0.001 to 0.1, so cells are far wider than most.
    Rng rng(3, 3);
    std::vector<Vec3> points(2000);
    std::vector<float> radii(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
        points[i] = Vec3(rng.uniform(), rng.uniform(), rng.uniform()) * 2.0f - Vec3(1, 1, 1);
        radii[i] = 0.001f + 0.099f * rng.uniform() * rng.uniform();
    }
    VisiblePointGrid grid(points, radii);
    int found = 0;
    for (int q = 0; q < 2000; ++q) {
        // Half the queries within 0.00087 of a point, inside its radius however small.
        Vec3 x = Vec3(rng.uniform(), rng.uniform(), rng.uniform()) * 2.0f - Vec3(1, 1, 1);
        if (q % 2 == 0) x = points[q] + (x * 0.0005f);
        std::vector<uint32_t> seen;
        grid.forEachWithin(x, [&](uint32_t i) { seen.push_back(i); });
        std::sort(seen.begin(), seen.end());
        std::vector<uint32_t> expected;
        for (size_t i = 0; i < points.size(); ++i) {
            const Vec3 d = points[i] - x;
            if (dot(d, d) <= radii[i] * radii[i]) expected.push_back(static_cast<uint32_t>(i));
        }
        ASSERT_EQ(seen, expected) << "query " << q;
        found += static_cast<int>(seen.size());
    }
    EXPECT_GE(found, 1000);  // at least the 1000 points queried near
}

TEST(Sppm, GridCellsOfATinyRadiusFarFromTheOriginStayDefined) {
    // A radius of 1e-30 (1/cell is near float's limit) and points at ±1e10 and 0: every cell
    // index would be a float beyond int64 or a NaN; clamped, the points are still found.
    const std::vector<Vec3> points{{1e10f, 0, 0}, {1e10f, 0, 0}, {-1e10f, 5, 0}, {0, 0, 0}};
    const std::vector<float> radii(points.size(), 1e-30f);
    VisiblePointGrid grid(points, radii);
    for (const Vec3& x : points) {
        std::vector<int> seen(points.size(), 0);
        grid.forEachWithin(x, [&](uint32_t i) { ++seen[i]; });
        for (size_t i = 0; i < points.size(); ++i) EXPECT_EQ(seen[i], points[i] == x ? 1 : 0);
    }
}

TEST(Sppm, GridRefusesPointsWithoutARadius) {
    const std::vector<Vec3> points{{0, 0, 0}, {1, 0, 0}};
    EXPECT_THROW(VisiblePointGrid(points, std::vector<float>{0, 0}), Error);
    EXPECT_THROW(VisiblePointGrid(points, std::vector<float>{0.1f}), Error);
}

TEST(Sppm, SceneKeysSetItsSettings) {
    auto scene = [](const std::string& render) {
        return R"({"camera": {"position": [0, -3, 3], "look_at": [0, 0, 0], "up": [0, 0, 1]},
  "render": )" +
               render + R"(,
  "materials": {"grey": {"diffuse": [0.6, 0.6, 0.6]}},
  "shapes": [{"type": "quad", "corner": [-1, -1, 0], "edge1": [2, 0, 0], "edge2": [0, 2, 0],
              "material": "grey"}],
  "lights": [{"type": "point", "position": [0, 0, 1], "power": [10, 10, 10]}]})";
    };
    SceneDescription desc = parseScene(scene(R"({"integrator": "sppm", "passes": 7,
        "photons_per_pass": 1234, "initial_radius": 0.25, "alpha": 0.5})"),
                                       "sppm.json", ".", nullptr);
    EXPECT_EQ(desc.render.integrator, Integrator::Sppm);
    EXPECT_EQ(desc.render.passes, 7);
    EXPECT_EQ(desc.render.photonsPerPass, 1234);
    EXPECT_EQ(desc.render.initialRadius, 0.25f);
    EXPECT_EQ(desc.render.alpha, 0.5f);
    try {
        parseScene(scene(R"({"alpha": 1})"), "sppm.json", ".", nullptr);
        ADD_FAILURE() << "alpha 1 accepted";
    } catch (const Error& e) {
        EXPECT_TRUE(std::regex_search(
            e.what(), std::regex(R"(sppm\.json:2:\d+: .*alpha.*must be in \(0, 1\), got 1)")))
            << e.what();
    }
}

// ---- Checkpoints and resume ------------------------------------------------------------------

class SppmCheckpointTest : public ::testing::Test {
  protected:
    void SetUp() override { dir_ = test::freshTestDirectory("pm-sppm"); }
    void TearDown() override { fs::remove_all(dir_); }
    void expectSplitRunEqualsUninterrupted(bool guided);
    fs::path dir_;
};

SppmCheckpoint checkpointOf(const SceneDescription& desc, const SppmRenderer& sppm,
                            const SppmState& st) {
    SppmCheckpoint ck;
    ck.scenePath = "/scenes/caustic.json";
    ck.inputs = {{"/scenes/caustic.json", fnv1a64("scene text")}, {"/scenes/m.ply", 7}};
    ck.output = "out.exr";
    ck.settings =
        SppmCheckpointSettings::of(desc.camera, desc.render, sppm.initialRadius(), 4, 0.0);
    ck.state = st;
    return ck;
}

TEST_F(SppmCheckpointTest, SplitRunWithCheckpointEqualsUninterrupted) {
    for (bool guided : {false, true}) {
        SCOPED_TRACE(guided ? "guided" : "uniform");
        expectSplitRunEqualsUninterrupted(guided);
    }
}

void SppmCheckpointTest::expectSplitRunEqualsUninterrupted(bool guided) {
    // 2N passes == N passes, checkpoint written and read back in a new renderer, N more.
    SceneDescription desc = smallCaustic();
    desc.render.guideEmission = guided;
    Scene scene(desc);
    SppmRenderer sppm(scene);
    SppmState whole = sppm.initialState();
    runTo(sppm, whole, 4);

    SppmState half = sppm.initialState();
    runTo(sppm, half, 2);
    const fs::path file = dir_ / "run.ck";
    writeCheckpoint(file, checkpointOf(desc, sppm, half));
    SppmCheckpoint read = readCheckpoint(file);
    EXPECT_EQ(read.state, half);
    EXPECT_EQ(read.settings, checkpointOf(desc, sppm, half).settings);
    EXPECT_EQ(read.scenePath, "/scenes/caustic.json");
    EXPECT_EQ(read.inputs, checkpointOf(desc, sppm, half).inputs);

    SceneDescription again = test::causticScene();  // the scene file, then the stored settings
    read.settings.applyTo(again);
    Scene resumedScene(std::move(again));
    SppmRenderer resumed(resumedScene);
    runTo(resumed, read.state, 4);
    EXPECT_EQ(read.state, whole);
    EXPECT_EQ(resumed.image(read.state).pixels, sppm.image(whole).pixels);
    EXPECT_EQ(whole.emissionVisible.empty(), !guided);
}

void expectRefused(const fs::path& file, const std::string& pattern) {
    try {
        readCheckpoint(file);
        ADD_FAILURE() << file << " was accepted";
    } catch (const Error& e) {
        EXPECT_TRUE(std::regex_search(e.what(), std::regex(pattern))) << e.what();
    }
}

TEST_F(SppmCheckpointTest, TruncatedCorruptedAndForeignFilesAreRefused) {
    const SceneDescription desc = smallCaustic();
    Scene scene(desc);
    SppmRenderer sppm(scene);
    SppmState st = sppm.initialState();
    runTo(sppm, st, 1);
    const fs::path good = dir_ / "good.ck";
    writeCheckpoint(good, checkpointOf(desc, sppm, st));
    const std::string bytes = test::readFile(good);

    auto variant = [&](const std::string& name, const std::string& content) {
        fs::path p = dir_ / name;
        std::ofstream(p, std::ios::binary) << content;
        return p;
    };
    for (size_t keep : {size_t{0}, size_t{5}, size_t{20}, bytes.size() / 2, bytes.size() - 1})
        expectRefused(variant("cut.ck", bytes.substr(0, keep)),
                      keep < 8 ? "not an SPPM checkpoint" : "truncated SPPM checkpoint");
    for (size_t at : {size_t{30}, bytes.size() / 2, bytes.size() - 2}) {
        std::string flipped = bytes;
        flipped[at] = static_cast<char>(flipped[at] ^ 0x10);
        expectRefused(variant("flip.ck", flipped), "corrupted SPPM checkpoint \\(checksum");
    }
    expectRefused(variant("long.ck", bytes + "x"), "corrupted SPPM checkpoint");
    std::string version = bytes;
    version[8] = 9;
    expectRefused(variant("version.ck", version), "version 9");
    expectRefused(variant("json.ck", "{\"camera\": {}}"), "not an SPPM checkpoint");
}

TEST_F(SppmCheckpointTest, StateOfAnotherResolutionIsRefused) {
    SceneDescription desc = smallCaustic();
    Scene scene(desc);
    SppmRenderer sppm(scene);
    SppmState st = sppm.initialState();
    desc.camera.width = 40;
    Scene other(std::move(desc));
    SppmRenderer otherSppm(other);
    try {
        runTo(otherSppm, st, 1);
        ADD_FAILURE() << "a 48x36 state ran on a 40x36 scene";
    } catch (const Error& e) {
        EXPECT_TRUE(std::string(e.what()).find("48x36 image, the scene renders 40x36") !=
                    std::string::npos)
            << e.what();
    }
    EXPECT_EQ(st.pass, 0);
}

TEST(Sppm, StopsAtTheBudgetOrTheCancelFlag) {
    Scene scene(smallCaustic());
    SppmRenderer sppm(scene);
    Stats stats;
    SppmState st = sppm.initialState();
    // A cancel already set: no pass starts. A spent budget: one pass all the same, no other.
    std::atomic<bool> cancel{true};
    SppmControl control;
    control.passes = 100;
    control.cancel = &cancel;
    sppm.run(st, control, Progress::Style::Quiet, stats);
    EXPECT_EQ(st.pass, 0);
    control.cancel = nullptr;
    control.seconds = 1e-9;
    sppm.run(st, control, Progress::Style::Quiet, stats);
    EXPECT_EQ(st.pass, 1);
    // Snapshots: after every pass when the interval is tiny.
    int snapshots = 0;
    control.seconds.reset();
    control.passes = 3;
    control.snapshotSeconds = 1e-9;
    control.onSnapshot = [&](const SppmState& s) { EXPECT_EQ(s.pass, 2 + snapshots++); };
    sppm.run(st, control, Progress::Style::Quiet, stats);
    EXPECT_EQ(snapshots, 2);
}

}  // namespace
}  // namespace pm
