// The SPPM command line end to end: resume equals an uninterrupted run, a render killed with
// SIGKILL resumes to the same image, SIGINT ends with image and checkpoint, bad checkpoints are
// refused (exit 1) and bad options are misuse (exit 2). Every wait is bounded (a child still
// running past its bound is killed and fails the test); no timing assertions.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_process.h"
#include "io/checkpoint.h"
#include "io/image_io.h"
#include "temp_dir.h"

namespace {

namespace fs = std::filesystem;
using pm::test::CliProcess;
using pm::test::readFile;

const std::string kScene = std::string(PM_SOURCE_DIR) + "/scenes/caustic.json";

std::vector<std::string> split(const std::string& args) {
    std::istringstream in(args);
    std::vector<std::string> out;
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

class SppmCli : public ::testing::Test {
  protected:
    void SetUp() override { dir_ = pm::test::freshTestDirectory("pm-sppm-cli"); }
    void TearDown() override { fs::remove_all(dir_); }

    CliProcess start(const std::string& args) const {
        return CliProcess(args, dir_, dir_ / "stderr.txt");
    }
    /// A whole render: small, but seconds under TSan on a loaded machine.
    int run(const std::string& args) const { return start(args).wait(kRenderLimit); }
    std::string err() const { return readFile(dir_ / "stderr.txt"); }
    /// Polls until `file` exists: the first pass of 1M photons can take a minute and more under
    /// TSan on a loaded machine.
    bool waitFor(const fs::path& file) const {
        return pm::test::pollFor(kRenderLimit, [&] { return fs::exists(dir_ / file); });
    }

    static constexpr std::chrono::seconds kRenderLimit{300};
    fs::path dir_;
};

/// A small SPPM render of the caustic scene: passes of ~10 ms.
constexpr int64_t kSmallPhotonsPerPass = 5000;
const std::string kSmall = kScene +
                           " --integrator sppm --width 32 --height 24 --photons-per-pass " +
                           std::to_string(kSmallPhotonsPerPass) + " -q";

TEST_F(SppmCli, ResumeEqualsUninterrupted) {
    ASSERT_EQ(run("render " + kSmall + " --passes 6 -o full.pfm"), 0) << err();
    ASSERT_EQ(run("render " + kSmall + " --passes 3 --checkpoint run.ck -o half.pfm"), 0) << err();
    ASSERT_EQ(run("resume run.ck --passes 6 -q -o resumed.pfm"), 0) << err();
    EXPECT_EQ(readFile(dir_ / "resumed.pfm"), readFile(dir_ / "full.pfm"));
    EXPECT_NE(readFile(dir_ / "half.pfm"), readFile(dir_ / "full.pfm"));
    EXPECT_EQ(pm::readCheckpoint(dir_ / "run.ck").state.pass, 6);
    // A resume to a target already reached runs no pass and rewrites the same image.
    ASSERT_EQ(run("resume run.ck -q -o again.pfm --passes 6"), 0) << err();
    EXPECT_EQ(readFile(dir_ / "again.pfm"), readFile(dir_ / "full.pfm"));
}

TEST_F(SppmCli, KilledRenderResumesToTheUninterruptedImage) {
    const std::string run30 = "render " + kSmall + " --passes 30 ";
    ASSERT_EQ(run(run30 + "-o full.pfm"), 0) << err();
    // Checkpoints after every pass; kill once the first one exists.
    CliProcess render = start(run30 + "--write-every 0.000001 --checkpoint run.ck -o out.pfm");
    ASSERT_TRUE(waitFor("run.ck"));
    render.signal(SIGKILL);
    const int killed = render.wait(std::chrono::seconds(30));
    const int passDone = pm::readCheckpoint(dir_ / "run.ck").state.pass;
    EXPECT_GE(passDone, 1);
    // The default target is the first run's 30 passes; -o defaults to its output.
    ASSERT_EQ(run("resume run.ck -q"), 0) << err();
    EXPECT_EQ(readFile(dir_ / "out.pfm"), readFile(dir_ / "full.pfm"))
        << "killed: " << killed << " after pass " << passDone;
    EXPECT_EQ(pm::readCheckpoint(dir_ / "run.ck").state.pass, 30);
}

TEST_F(SppmCli, SigintWritesImageAndCheckpointAndExitsZero) {
    // Unbounded passes; SIGINT once the first checkpoint shows the render is interruptible.
    CliProcess render = start("render " + kSmall +
                              " --passes 1000000 --write-every 0.000001 "
                              "--checkpoint run.ck -o out.exr");
    ASSERT_TRUE(waitFor("run.ck"));
    render.signal(SIGINT);
    // The pass in flight (~10 ms, seconds under TSan on a loaded machine), then the files.
    EXPECT_EQ(render.wait(std::chrono::seconds(60)), 0) << err();
    const pm::SppmCheckpoint ck = pm::readCheckpoint(dir_ / "run.ck");
    EXPECT_GE(ck.state.pass, 1);
    EXPECT_EQ(pm::readImage(dir_ / "out.exr").width, 32);
    // It resumes from there (one more pass).
    ASSERT_EQ(run("resume run.ck -q -o more.exr --passes " + std::to_string(ck.state.pass + 1)), 0)
        << err();
}

TEST_F(SppmCli, SecondSignalExitsAtOnce) {
    CliProcess render =
        start("render " + kScene +
              " --integrator sppm --width 32 --height 24 --photons-per-pass 1000000 "
              "--passes 1000 --write-every 0.000001 --checkpoint run.ck -q -o out.pfm");
    ASSERT_TRUE(waitFor("run.ck"));
    // Both signals wait, pending, while the process is stopped: sent to a running process, the
    // second could arrive only after it had finished the pass in flight (a pass takes 0.2 s, a
    // loaded machine can delay the test longer) and exited 0. Two SIGINTs would merge into
    // one, so the second is a SIGTERM; the process ends at the second, whichever it is. One
    // thread takes both in turn, so the first's message is always written.
    render.signal(SIGSTOP);
    render.signal(SIGINT);
    render.signal(SIGTERM);
    render.signal(SIGCONT);
    // At once: not after the pass in flight (seconds under TSan, tens of them when loaded).
    const int status = render.wait(std::chrono::seconds(30));
    EXPECT_TRUE(status == 128 + SIGINT || status == 128 + SIGTERM) << status << " " << err();
    EXPECT_NE(err().find("interrupted: finishing the work in flight"), std::string::npos) << err();
}

// The signals reach the thread that waits for them and no other (src/app/interrupt.h): every
// thread of a render blocks SIGINT and SIGTERM but that one, which sigwait shows unblocked
// while it waits. (Before, every thread took them; under TSan one could keep both for ever.)
TEST_F(SppmCli, OneThreadAloneTakesTheSignals) {
    CliProcess render = start("render " + kSmall +
                              " --threads 2 --passes 1000000 --write-every 0.000001 "
                              "--checkpoint run.ck -o out.pfm");
    ASSERT_TRUE(waitFor("run.ck"));
    const fs::path tasks = fs::path("/proc") / std::to_string(render.pid()) / "task";
    const unsigned long long mask = (1ull << (SIGINT - 1)) | (1ull << (SIGTERM - 1));
    int threads = 0;
    std::string takers;
    for (const auto& task : fs::directory_iterator(tasks)) {
        std::istringstream status(readFile(task.path() / "status"));
        for (std::string line; std::getline(status, line);) {
            if (line.rfind("SigBlk:", 0) != 0) continue;
            ++threads;
            if ((std::stoull(line.substr(7), nullptr, 16) & mask) != mask)
                takers += task.path().filename().string() + " ";
        }
    }
    EXPECT_GE(threads, 2);  // at least the main thread and the watcher
    EXPECT_LE(split(takers).size(), 1u) << "threads not blocking SIGINT and SIGTERM: " << takers;
    render.signal(SIGINT);
    EXPECT_EQ(render.wait(std::chrono::seconds(60)), 0) << err();
}

TEST_F(SppmCli, BadCheckpointsAreRefused) {
    ASSERT_EQ(run("render " + kSmall + " --passes 1 --checkpoint run.ck -o out.pfm"), 0) << err();
    const std::string bytes = readFile(dir_ / "run.ck");
    std::ofstream(dir_ / "cut.ck", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    std::string flipped = bytes;
    flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 1);
    std::ofstream(dir_ / "flip.ck", std::ios::binary) << flipped;
    for (auto [file, message] : {std::pair{"cut.ck", "cut.ck: truncated SPPM checkpoint"},
                                 {"flip.ck", "flip.ck: corrupted SPPM checkpoint"},
                                 {"missing.ck", "missing.ck: cannot open the checkpoint"}}) {
        EXPECT_EQ(run(std::string("resume ") + file + " -q -o new.pfm"), 1) << file;
        EXPECT_NE(err().find(message), std::string::npos) << err();
        EXPECT_FALSE(fs::exists(dir_ / "new.pfm")) << file;
    }
    // Another scene: the checkpoint's scene file changed since.
    fs::copy_file(kScene, dir_ / "scene.json");
    ASSERT_EQ(run("render scene.json --integrator sppm --width 16 --height 12 --photons-per-pass "
                  "1000 --passes 1 --checkpoint mine.ck -q -o out.pfm"),
              0)
        << err();
    std::ofstream(dir_ / "scene.json", std::ios::app) << "\n";
    EXPECT_EQ(run("resume mine.ck -q -o new.pfm"), 1);
    EXPECT_NE(err().find("mine.ck: was written for another scene"), std::string::npos) << err();
    EXPECT_FALSE(fs::exists(dir_ / "new.pfm"));
}

// Resume loads the scene again and refuses when any file it reads has changed since the
// checkpoint: not only the scene file but the meshes and MTL libraries it names, and pbrt
// Includes. Unchanged, a scene of several files resumes (the paths recorded match).
TEST_F(SppmCli, ResumeRefusesAnEditedMeshMaterialOrInclude) {
    const fs::path data = fs::path(PM_SOURCE_DIR) / "tests/data";
    fs::copy_file(data / "obj/two_materials.obj", dir_ / "m.obj");
    fs::copy_file(data / "obj/two_materials.mtl", dir_ / "two_materials.mtl");
    std::ofstream(dir_ / "scene.json") << R"({
      "camera": {"position": [0.5, -3, 1], "look_at": [0.5, 0.5, 0.3], "up": [0, 0, 1], "fov": 40},
      "materials": {"floor": {"diffuse": [0.7, 0.7, 0.7]}},
      "shapes": [
        {"type": "quad", "corner": [-2, -2, 0], "edge1": [5, 0, 0], "edge2": [0, 5, 0],
         "material": "floor"},
        {"type": "obj", "file": "m.obj"}],
      "lights": [{"type": "point", "position": [0.5, -1, 2], "power": [30, 30, 30]}]})";
    const std::string render =
        " --integrator sppm --width 16 --height 12 --photons-per-pass 1000 --passes 1 -q ";
    ASSERT_EQ(run("render scene.json" + render + "--checkpoint obj.ck -o out.pfm"), 0) << err();
    ASSERT_EQ(run("resume obj.ck --passes 2 -q -o resumed.pfm"), 0) << err();
    auto refused = [&](const std::string& checkpoint, const std::string& edited) {
        EXPECT_EQ(run("resume " + checkpoint + " --passes 3 -q -o new.pfm"), 1) << edited;
        EXPECT_NE(err().find(checkpoint + ": was written for another scene: "), std::string::npos)
            << err();
        EXPECT_NE(err().find(edited + " has changed since"), std::string::npos) << err();
        EXPECT_FALSE(fs::exists(dir_ / "new.pfm"));
    };
    std::ofstream(dir_ / "two_materials.mtl", std::ios::app) << "\n";
    refused("obj.ck", "two_materials.mtl");
    fs::copy_file(data / "obj/two_materials.mtl", dir_ / "two_materials.mtl",
                  fs::copy_options::overwrite_existing);
    std::ofstream(dir_ / "m.obj", std::ios::app) << "\n";
    refused("obj.ck", "m.obj");

    fs::copy_file(data / "pbrt/cornell-box.pbrt", dir_ / "box.pbrt");
    std::ofstream(dir_ / "box.pbrt", std::ios::app) << "\nInclude \"ball.pbrt\"\n";
    std::ofstream(dir_ / "ball.pbrt")
        << "Translate 0 0.5 0\nShape \"sphere\" \"float radius\" 0.3\n";
    ASSERT_EQ(run("render box.pbrt" + render + "--checkpoint pbrt.ck -o out.pfm"), 0) << err();
    ASSERT_EQ(run("resume pbrt.ck --passes 2 -q -o resumed.pfm"), 0) << err();
    std::ofstream(dir_ / "ball.pbrt", std::ios::app) << "\n";
    refused("pbrt.ck", "ball.pbrt");
}

TEST_F(SppmCli, BadOptionsAreMisuse) {
    for (const char* args : {"--alpha 1", "--alpha 0", "--passes 0", "--time -1", "--time nan",
                             "--photons-per-pass 0", "--initial-radius 0", "--write-every inf"}) {
        EXPECT_EQ(run("render " + kSmall + " -o out.pfm " + args), 2) << args;
        EXPECT_NE(err().find(split(args)[0]), std::string::npos) << err();
    }
    EXPECT_EQ(run("render " + kScene + " --checkpoint run.ck -q -o out.pfm"), 2);
    EXPECT_NE(err().find("--checkpoint applies to --integrator sppm only"), std::string::npos)
        << err();
    EXPECT_EQ(run("render " + kSmall + " -o out.pfm --guide-emission --no-guide-emission"), 2);
    EXPECT_NE(err().find("contradict each other"), std::string::npos) << err();
    EXPECT_EQ(run("resume run.ck --passes 3 --time 1"), 2);
    EXPECT_NE(err().find("excludes"), std::string::npos) << err();
    EXPECT_FALSE(fs::exists(dir_ / "out.pfm"));
}

TEST_F(SppmCli, TimeBudgetEndsTheRender) {
    ASSERT_EQ(run("render " + kSmall + " --time 0.2 --checkpoint run.ck -o out.pfm"), 0) << err();
    EXPECT_GE(pm::readCheckpoint(dir_ / "run.ck").state.pass, 1);
    EXPECT_EQ(pm::readImage(dir_ / "out.pfm").width, 32);
}

TEST_F(SppmCli, StatsCountThePasses) {
    ASSERT_EQ(run("render " + kSmall + " --passes 3 --stats stats.json -o out.pfm"), 0) << err();
    const nlohmann::json stats = nlohmann::json::parse(readFile(dir_ / "stats.json"));
    EXPECT_EQ(stats.at("passes").get<int>(), 3);
    // Every pass's photons, and those that reached a visible point (a lit floor: some do).
    const nlohmann::json& photons = stats.at("sppm_photons");
    EXPECT_EQ(photons.at("emitted").get<int64_t>(), 3 * kSmallPhotonsPerPass);
    EXPECT_GT(photons.at("reached_visible_points").get<int64_t>(), 0);
    EXPECT_LT(photons.at("reached_visible_points").get<int64_t>(), 3 * kSmallPhotonsPerPass);
    // The passes' time split into their camera paths and their photons, within the total.
    const nlohmann::json& t = stats.at("times_s");
    const double camera = t.at("camera"), photonTime = t.at("photon_tracing");
    EXPECT_GT(camera, 0);
    EXPECT_GT(photonTime, 0);
    EXPECT_LE(camera + photonTime, t.at("total").get<double>());
}

}  // namespace
