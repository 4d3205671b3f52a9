// End-to-end tests of the `photonmap` executable: bad input (exit 1), command-line misuse
// (exit 2), unwritable outputs, successful renders, --stats, determinism, --help, overrides.
// Every run happens in a fresh temporary directory; a failing run must leave it empty.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/image.h"
#include "io/image_io.h"
#include "temp_dir.h"

namespace {

namespace fs = std::filesystem;
using pm::test::readFile;
using pm::test::writeFile;

const fs::path kData = fs::path(PM_SOURCE_DIR) / "tests" / "data" / "cli";

/// Options that keep every render tiny (a few milliseconds), sized or not.
const std::string kTinyRender =
    "--spp 1 --photons 2000 --caustic-photons 1000 --gather-rays 4 --quiet";
const std::string kTiny = "--width 16 --height 16 " + kTinyRender;

/// For the shell; the test paths hold no single quotes.
std::string quoted(const fs::path& p) {
    std::string s = p.string();
    s.insert(s.begin(), '\'');
    s.push_back('\'');
    return s;
}

size_t count(const std::string& text, const std::string& what) {
    size_t n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

struct CliRun {
    int exitCode;  ///< the process's exit status; -signal if a signal killed it
    std::string out, err;
};

class Cli : public ::testing::Test {
  protected:
    void SetUp() override {
        root_ = pm::test::freshTestDirectory("pm-cli");
        fs::create_directory(work());
    }
    void TearDown() override { fs::remove_all(root_); }

    /// Where the CLI runs and writes; stdout and stderr are captured beside it, not in it.
    fs::path work() const { return root_ / "work"; }

    /// Runs `photonmap ARGS` in work() and returns its exit code, stdout and stderr.
    CliRun run(const std::string& args) const {
        const fs::path out = root_ / "stdout.txt", err = root_ / "stderr.txt";
        const std::string cmd = "cd " + quoted(work()) + " && " + quoted(PM_CLI_PATH) + " " + args +
                                " >" + quoted(out) + " 2>" + quoted(err);
        const int status = std::system(cmd.c_str());
        int code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
        return {code, readFile(out), readFile(err)};
    }

    /// The names in work(), sorted: what a run left behind.
    std::vector<std::string> workFiles() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(work())) names.push_back(e.path().filename());
        std::sort(names.begin(), names.end());
        return names;
    }

    fs::path root_;
};

// ---- 1. Bad scene input: exit 1, one message naming the file and the problem, no output ------

struct BadScene {
    const char* file;     ///< in tests/data/cli/
    const char* message;  ///< regex that stderr must contain: file:line:col and the problem
};

void PrintTo(const BadScene& b, std::ostream* os) { *os << b.file; }

class CliBadScene : public Cli, public ::testing::WithParamInterface<BadScene> {};

TEST_P(CliBadScene, FailsWithOneMessageAndNoOutput) {
    const BadScene& b = GetParam();
    CliRun r = run("render " + quoted(kData / b.file) + " -o out.png " + kTiny);
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_TRUE(std::regex_search(r.err, std::regex(b.message))) << r.err;
    EXPECT_EQ(count(r.err, "error:"), 1u) << r.err;
    EXPECT_TRUE(workFiles().empty()) << "left behind: " << workFiles().front();
}

// Each file is tests/data/cli/good.json with one defect; the place is the offending value.
INSTANTIATE_TEST_SUITE_P(
    Files, CliBadScene,
    ::testing::Values(
        // The column is that of the token where the parser noticed the missing comma.
        BadScene{"syntax_error.json",
                 R"(syntax_error\.json:2:[0-9]+: invalid JSON: .*unexpected string literal)"},
        BadScene{"missing_field.json",
                 R"(missing_field\.json:6:5: shapes\[1\] \(sphere\): missing 'radius')"},
        BadScene{"unknown_shape.json",
                 R"(unknown_shape\.json:5:14: shapes\[0\]\.type: unknown shape type 'cube')"},
        BadScene{"unknown_light.json",
                 R"(unknown_light\.json:8:23: lights\[0\]\.type: unknown light type 'laser')"},
        BadScene{"undefined_material.json",
                 R"(undefined_material\.json:6:74: .*undefined material 'chalk')"},
        BadScene{"too_bright_material.json",
                 R"(too_bright_material\.json:3:26: material 'white': diffuse \+ specular \+ )"
                 R"(transmission \+ glossy = 1\.1 > 1 in the green channel)"},
        BadScene{"negative_radius.json",
                 R"(negative_radius\.json:6:57: shapes\[1\]\.radius: must be > 0, got -0\.5)"},
        BadScene{"nan_radius.json", R"(nan_radius\.json:6:57: invalid JSON)"},
        BadScene{"huge_number.json",
                 R"(huge_number\.json:8:71: invalid JSON: number overflow parsing '1e999')"},
        BadScene{"missing_obj.json",
                 R"(missing_obj\.json:6:29: shapes\[1\]\.file: .*meshes/no_such_mesh\.obj: )"
                 R"(cannot open OBJ file)"},
        BadScene{"broken_obj.json",
                 R"(broken_obj\.json:6:29: shapes\[1\]\.file: .*broken\.obj: face 1 refers )"
                 R"(to vertex 4, but the file has 3 vertices)"},
        BadScene{"missing_ply.json",
                 R"(missing_ply\.json:6:29: shapes\[1\]\.file: .*meshes/no_such_mesh\.ply: )"
                 R"(cannot open PLY file)"},
        BadScene{"truncated_ply.json",
                 R"(truncated_ply\.json:6:29: shapes\[1\]\.file: .*truncated\.ply: element 'face' )"
                 R"(0, property 'vertex_indices' \(byte offset 281\): list count 4 is more than )"
                 R"(the remaining 8 bytes can hold \(truncated data or a corrupt count\))"},
        BadScene{"degenerate_quad.json",
                 R"(degenerate_quad\.json:5:5: shapes\[0\] \(quad\): degenerate quad)"},
        BadScene{"zero_area_light.json",
                 R"(zero_area_light\.json:8:14: lights\[0\] \(area\): zero-area light)"},
        BadScene{"empty.json", R"(empty\.json:1:1: invalid JSON: .*unexpected end of input)"},
        BadScene{"missing_environment.json",
                 R"(missing_environment\.json:7:46: lights\[0\]\.file: .*no_such_sky\.exr: )"
                 R"(cannot read OpenEXR file)"},
        BadScene{"unreadable_environment.json",
                 R"(unreadable_environment\.json:7:46: lights\[0\]\.file: .*not_an_image\.jpg: )"
                 R"(cannot read the image)"},
        BadScene{
            "bad_filter.json",
            R"(bad_filter\.json:3:54: render\.filter\.sigma: sigma must be a finite number > 0, )"
            R"(got -0\.5)"},
        BadScene{"texture_undefined.json",
                 R"(texture_undefined\.json:4:38: materials\.white\.diffuse: undefined texture )"
                 R"('oak' \(defined: wood\))"},
        BadScene{"texture_float_as_colour.json",
                 R"(texture_float_as_colour\.json:4:38: materials\.white\.diffuse: texture )"
                 R"('half' is a float texture \(its values are numbers\): a colour is needed)"},
        BadScene{"texture_missing_image.json",
                 R"(texture_missing_image\.json:3:50: textures\.wood\.file: )"
                 R"(.*no_such_wood\.png: no such file)"}));

TEST_F(Cli, MisspelledFieldIsNamedBesideTheMissingOne) {
    // "raduis" for "radius": the error is that the sphere lacks its radius, and the misspelled
    // key must show up too (as a warning at its place, or in the error), or the user is left
    // staring at a radius that seems to be there.
    CliRun r = run("render " + quoted(kData / "misspelled_field.json") + " -o out.png " + kTiny);
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_NE(r.err.find("misspelled_field.json:6:5: shapes[1] (sphere): missing 'radius'"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("'raduis'"), std::string::npos) << r.err;
    EXPECT_TRUE(workFiles().empty());
}

TEST_F(Cli, SceneFileThatDoesNotExist) {
    CliRun r = run("render no_such_scene.json -o out.png " + kTiny);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("no_such_scene.json: cannot open scene file: No such file"),
              std::string::npos)
        << r.err;
    EXPECT_TRUE(workFiles().empty());
}

TEST_F(Cli, SceneFileThatIsADirectory) {
    fs::create_directory(root_ / "scene.json");
    CliRun r = run("render " + quoted(root_ / "scene.json") + " -o out.png " + kTiny);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("scene.json: is a directory"), std::string::npos) << r.err;
    EXPECT_TRUE(workFiles().empty());
}

TEST_F(Cli, SceneFileOfBinaryGarbage) {
    std::string garbage;
    for (int i = 0; i < 512; ++i) garbage += static_cast<char>((i * 167 + 200) % 256);
    writeFile(root_ / "garbage.json", garbage);
    CliRun r = run("render " + quoted(root_ / "garbage.json") + " -o out.png " + kTiny);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("garbage.json:1:1: invalid JSON"), std::string::npos) << r.err;
    EXPECT_EQ(count(r.err, "error:"), 1u) << r.err;
    EXPECT_TRUE(workFiles().empty());
}

// ---- 2. Command-line misuse: exit 2, a message naming the option, no output -----------------

struct Misuse {
    const char* args;
    const char* message;
};

void PrintTo(const Misuse& m, std::ostream* os) { *os << m.args; }

class CliMisuse : public Cli, public ::testing::WithParamInterface<Misuse> {};

TEST_P(CliMisuse, ExitsTwoWithoutOutput) {
    CliRun r = run(std::string(GetParam().args) + " " + kTinyRender);
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
    EXPECT_TRUE(workFiles().empty()) << "left behind: " << workFiles().front();
}

INSTANTIATE_TEST_SUITE_P(
    Options, CliMisuse,
    ::testing::Values(Misuse{"render -o out.png --bogus", "--bogus"},
                      Misuse{"render -o out.png --spp 0", "--spp: Value 0 not in range"},
                      Misuse{"render -o out.png --spp abc", "--spp: Value abc"},
                      Misuse{"render -o out.png --mode wrong",
                             "--mode: wrong not in {full,photons}"},
                      Misuse{"render --width 16", "--output is required"},
                      Misuse{"render -o out.bmp", "'out.bmp' has extension '.bmp'"},
                      Misuse{"render -o out", "'out' has no extension"},
                      Misuse{"render -o out.png --max-radius -0.1", "--max-radius: '-0.1'"},
                      Misuse{"render -o out.png --max-radius nan", "--max-radius: 'nan'"},
                      Misuse{"render -o out.png --exposure inf", "--exposure: 'inf'"},
                      Misuse{"render -o out.png --seed -1", "--seed: '-1' is not an integer >= 0"},
                      Misuse{"render -o out.png --threads 0", "--threads"},
                      Misuse{"render -o out.png --stats ./out.png", "is also the output image"},
                      Misuse{"render -o out.png --filter catmull-rom",
                             "--filter: catmull-rom not in {box,triangle,gaussian,mitchell,sinc,"
                             "lanczos}"},
                      Misuse{"--width 16", "A subcommand is required"}));

TEST_F(Cli, NoArgumentsAtAllIsMisuse) {
    CliRun r = run("");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("A subcommand is required"), std::string::npos) << r.err;
}

// ---- 3. Unwritable outputs: exit 1 before any work; an existing output stays as it was -------

TEST_F(Cli, OutputDirectoryDoesNotExist) {
    CliRun r = run("render -o missing/out.png " + kTiny);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("missing/out.png: output directory 'missing' does not exist"),
              std::string::npos)
        << r.err;
    EXPECT_TRUE(workFiles().empty());
}

TEST_F(Cli, StatsDirectoryDoesNotExist) {
    CliRun r = run("render -o out.png --stats missing/stats.json " + kTiny);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("missing/stats.json: output directory 'missing' does not exist"),
              std::string::npos)
        << r.err;
    EXPECT_TRUE(workFiles().empty()) << "the image must not be written either";
}

TEST_F(Cli, ExistingOutputIsUntouchedWhenTheRenderFails) {
    const std::string before = "not an image, and it must stay so\n";
    writeFile(work() / "out.png", before);
    writeFile(work() / "stats.json", before);
    CliRun r = run("render " + quoted(kData / "unknown_shape.json") +
                   " -o out.png --stats stats.json " + kTiny);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_EQ(readFile(work() / "out.png"), before);
    EXPECT_EQ(readFile(work() / "stats.json"), before);
    EXPECT_EQ(workFiles(), (std::vector<std::string>{"out.png", "stats.json"}));
}

// ---- 4. Success: the default scene in every format; --stats ---------------------------------

TEST_F(Cli, DefaultSceneRendersToPngExrAndPfm) {
    for (const char* out : {"out.png", "out.exr", "out.pfm"}) {
        CliRun r = run(std::string("render -o ") + out + " " + kTiny);
        ASSERT_EQ(r.exitCode, 0) << out << ": " << r.err;
        EXPECT_EQ(r.err, "") << "--quiet";
    }
    EXPECT_EQ(workFiles(), (std::vector<std::string>{"out.exr", "out.pfm", "out.png"}));
    EXPECT_EQ(readFile(work() / "out.png").substr(0, 8), "\x89PNG\r\n\x1a\n");

    pm::Image exr = pm::readImage(work() / "out.exr"), pfm = pm::readImage(work() / "out.pfm");
    ASSERT_EQ(exr.width, 16);
    ASSERT_EQ(exr.height, 16);
    ASSERT_EQ(pfm.width, 16);
    ASSERT_EQ(pfm.height, 16);
    double sum = 0;
    for (size_t i = 0; i < exr.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            // Both are 32-bit float files of the same deterministic render: equal bit for bit.
            ASSERT_EQ(exr.pixels[i][c], pfm.pixels[i][c]) << "pixel " << i << " channel " << c;
            sum += pfm.pixels[i][c];
        }
    EXPECT_GT(sum, 0) << "the Cornell box is lit";
}

TEST_F(Cli, SceneFileRendersWithTheFileName) {
    CliRun r = run("render " + quoted(kData / "good.json") + " -o out.pfm " + kTinyRender);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    pm::Image image = pm::readImage(work() / "out.pfm");
    EXPECT_EQ(image.width, 16) << "the scene file's camera size";
    EXPECT_EQ(image.height, 16);
}

TEST_F(Cli, ShippedPlySceneRenders) {
    CliRun r = run("render " + quoted(fs::path(PM_SOURCE_DIR) / "scenes" / "ply-mesh.json") +
                   " -o out.pfm --width 32 --height 32 " + kTinyRender);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    pm::Image image = pm::readImage(work() / "out.pfm");
    ASSERT_EQ(image.width, 32);
    double sum = 0;
    for (const pm::RGB& p : image.pixels)
        for (int c = 0; c < 3; ++c) {
            ASSERT_TRUE(std::isfinite(p[c]));
            sum += p[c];
        }
    EXPECT_GT(sum, 0);
}

TEST_F(Cli, StatsJsonHasEveryKeyWithSensibleValues) {
    CliRun r = run("render -o out.pfm --stats stats.json " + kTiny);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const nlohmann::json s = nlohmann::json::parse(readFile(work() / "stats.json"));

    ASSERT_TRUE(s.contains("lights"));
    ASSERT_EQ(s["lights"].size(), 1u) << "the default scene has one area light of 30 W";
    // Jensen eqs. 1 and 2: P_photon = P_light / n_e * cells_occupied / cells_total, for the
    // global and the caustic emission alike; returns n_e.
    auto checkEmission = [](const nlohmann::json& e, double lightPower) {
        const int64_t emitted = e.at("photons_emitted"), total = e.at("projection_cells_total"),
                      occupied = e.at("projection_cells_occupied");
        EXPECT_GT(emitted, 0);
        EXPECT_GT(total, 0);
        EXPECT_GT(occupied, 0);
        EXPECT_LE(occupied, total);
        const double expected = lightPower / static_cast<double>(emitted) *
                                static_cast<double>(occupied) / static_cast<double>(total);
        EXPECT_EQ(e.at("photon_power").size(), 3u);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(e.at("photon_power").at(c).get<double>(), expected, 1e-6 * expected);
        return emitted;
    };
    int64_t emitted = 0, causticEmitted = 0;
    for (const auto& light : s["lights"]) {
        emitted += checkEmission(light, 30);
        causticEmitted += checkEmission(light.at("caustic"), 30);
    }
    EXPECT_EQ(emitted, 2000) << "photons_emitted sums to --photons";
    EXPECT_EQ(causticEmitted, 1000) << "caustic photons_emitted sums to --caustic-photons";

    // The box is open only toward the camera, so most of the 2000 photons land on a diffuse wall
    // at least once; none is stored more often than the depth limit (64).
    const int64_t global = s.at("global_map").at("photons");
    EXPECT_GE(global, 2000 / 2);
    EXPECT_LE(global, 2000 * 64);
    const int64_t caustic = s.at("caustic_map").at("photons");
    EXPECT_GT(caustic, 0) << "the glass and mirror spheres focus light";
    EXPECT_LE(caustic, 1000 * 64);
    EXPECT_GE(s.at("photons_depth_limited").get<int64_t>(), 0);

    const auto& t = s.at("times_s");
    for (const char* key : {"photon_tracing", "map_build", "camera", "total"}) {
        ASSERT_TRUE(t.contains(key)) << key;
        EXPECT_GE(t[key].get<double>(), 0) << key;
        EXPECT_LE(t[key].get<double>(), t["total"].get<double>()) << key << " is part of total";
    }
    EXPECT_GT(s.at("peak_memory_bytes").get<int64_t>(), 1 << 20);
}

// ---- 5. Determinism ------------------------------------------------------------------------

TEST_F(Cli, SameSeedSameBitsAndThreadCountDoesNotMatter) {
    ASSERT_EQ(run("render -o a.pfm --seed 5 " + kTiny).exitCode, 0);
    ASSERT_EQ(run("render -o b.pfm --seed 5 " + kTiny).exitCode, 0);
    ASSERT_EQ(run("render -o one.pfm --seed 5 --threads 1 " + kTiny).exitCode, 0);
    ASSERT_EQ(run("render -o two.pfm --seed 5 --threads 2 " + kTiny).exitCode, 0);
    ASSERT_EQ(run("render -o other.pfm --seed 6 " + kTiny).exitCode, 0);
    const std::string a = readFile(work() / "a.pfm");
    ASSERT_GT(a.size(), 16u * 16 * 12);
    EXPECT_EQ(readFile(work() / "b.pfm"), a);
    EXPECT_EQ(readFile(work() / "one.pfm"), a);
    EXPECT_EQ(readFile(work() / "two.pfm"), a);
    EXPECT_NE(readFile(work() / "other.pfm"), a) << "a different seed, different noise";
}

// ---- 6. --help ---------------------------------------------------------------------------

TEST_F(Cli, HelpMentionsEveryOption) {
    const std::vector<std::string> options = {
        "-o,--output",          "--width",   "--height",     "--spp",         "--photons",
        "--caustic-photons",    "--k",       "--max-radius", "--gather-rays", "--mode",
        "--no-projection-maps", "--threads", "--seed",       "--exposure",    "--stats",
        "--max-memory",         "--quiet",   "--filter"};
    for (const char* args : {"--help", "render --help"}) {
        CliRun r = run(args);
        EXPECT_EQ(r.exitCode, 0) << args;
        EXPECT_NE(r.out.find("render"), std::string::npos) << args;
        EXPECT_NE(r.out.find("full"), std::string::npos) << args << ": the modes";
        EXPECT_NE(r.out.find("photons"), std::string::npos) << args;
        for (const std::string& o : options)
            EXPECT_NE(r.out.find(o + " "), std::string::npos) << args << " lacks " << o;
    }
    EXPECT_TRUE(workFiles().empty());
}

// ---- 7. Overrides ------------------------------------------------------------------------

// SPPM renders by default; an option only the photon mapper reads selects the photon mapper;
// an option the chosen integrator does not read is a warning (an error under --strict).
TEST_F(Cli, DefaultIntegratorIsSppmAndPhotonMapperOptionsSelectThePhotonMapper) {
    const std::string sized = "render -o out.pfm --width 16 --height 16 --stats stats.json ";
    auto stats = [&] { return nlohmann::json::parse(readFile(work() / "stats.json")); };
    CliRun r = run(sized + "--photons-per-pass 2000 --passes 2 -q");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_EQ(stats()["passes"], 2);
    EXPECT_EQ(stats()["sppm_photons"]["emitted"], 4000);
    EXPECT_EQ(stats()["global_map"]["photons"], 0);

    r = run(sized + "--mode photons --photons 2000 --caustic-photons 0 -q");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_FALSE(stats().contains("sppm_photons"));
    EXPECT_GT(stats()["global_map"]["photons"], 0);

    r = run(sized + "--integrator sppm --photons-per-pass 2000 --passes 1 --k 50 --spp 2 -q");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err,
              "warning: --spp is not read by --integrator sppm: ignored\n"
              "warning: --k is not read by --integrator sppm: ignored\n");
    EXPECT_TRUE(stats().contains("sppm_photons"));

    fs::remove(work() / "out.pfm");
    r = run(sized + "--integrator path --spp 1 --photons 2000 --strict -q");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_EQ(r.err, "photonmap: --photons is not read by --integrator path\n");
    EXPECT_FALSE(fs::exists(work() / "out.pfm"));
}

TEST_F(Cli, WidthAndHeightOverrideTheScene) {
    CliRun r = run("render -o out.pfm --width 24 --height 8 " + kTinyRender);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    pm::Image image = pm::readImage(work() / "out.pfm");
    EXPECT_EQ(image.width, 24);
    EXPECT_EQ(image.height, 8);
}

TEST_F(Cli, PhotonsModeRendersADifferentImage) {
    ASSERT_EQ(run("render -o full.pfm --mode full " + kTiny).exitCode, 0);
    CliRun r = run("render -o photons.pfm --mode photons " + kTiny);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    pm::Image full = pm::readImage(work() / "full.pfm");
    pm::Image photons = pm::readImage(work() / "photons.pfm");
    ASSERT_EQ(photons.pixels.size(), full.pixels.size());
    double sum = 0;
    for (const pm::RGB& p : photons.pixels)
        for (int c = 0; c < 3; ++c) {
            ASSERT_TRUE(std::isfinite(p[c]));
            sum += p[c];
        }
    EXPECT_GT(sum, 0);
    EXPECT_NE(readFile(work() / "photons.pfm"), readFile(work() / "full.pfm"));
}

// ---- Resource guards (issue 6) ---------------------------------------------------------------

TEST_F(Cli, PhotonCountBeyondTheMachineIsRefusedBeforeAllocating) {
    // 2^31 global photons at ~1/(1 − 0.8) stores each, 33 B apiece: ~350 GB, far beyond any
    // test machine. The refusal comes before tracing: no file, and the process stays small.
    CliRun r = run("render -o out.png --photons 2147483648 --width 16 --height 16 --spp 1 --quiet");
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_TRUE(std::regex_search(
        r.err, std::regex("needs an estimated [0-9.]+ (GB|TB) of memory \\(global photons")))
        << r.err;
    EXPECT_NE(r.err.find("--photons"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--max-memory"), std::string::npos) << r.err;
    EXPECT_TRUE(workFiles().empty());
}

TEST_F(Cli, MaxMemoryLimitsAndIsValidated) {
    CliRun small = run("render -o out.png --max-memory 1kB " + kTiny);
    EXPECT_EQ(small.exitCode, 1) << small.err;
    EXPECT_NE(small.err.find("more than the 1 kB allowed by --max-memory"), std::string::npos)
        << small.err;
    EXPECT_TRUE(workFiles().empty());
    CliRun bad = run("render -o out.png --max-memory lots " + kTiny);
    EXPECT_EQ(bad.exitCode, 2) << bad.err;
    EXPECT_NE(bad.err.find("--max-memory"), std::string::npos) << bad.err;
    CliRun enough = run("render -o out.png --max-memory 2GB " + kTiny);
    EXPECT_EQ(enough.exitCode, 0) << enough.err;
}

}  // namespace
