// The progressive renderer from the command line (--passes, --time, --write-every for the
// photon mapper, the path tracer and the light tracer): the passes run are counted in the
// statistics, a budget ends the render, SIGINT after a pass writes the mean of the passes done
// and exits 0 (as SPPM does). Every wait is bounded; no timing assertions.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_process.h"
#include "io/image_io.h"
#include "temp_dir.h"

namespace {

namespace fs = std::filesystem;
using pm::test::CliProcess;
using pm::test::readFile;

/// The Cornell box at 16×12 with few photons: a pass takes milliseconds.
const std::string kSmall = std::string(PM_SOURCE_DIR) +
                           "/scenes/cornell-box.json --width 16 --height 12 --spp 1 "
                           "--photons 5000 --caustic-photons 2000 --gather-rays 4";

class ProgressiveCli : public ::testing::Test {
  protected:
    void SetUp() override { dir_ = pm::test::freshTestDirectory("pm-progressive-cli"); }
    void TearDown() override { fs::remove_all(dir_); }

    CliProcess start(const std::string& args) const {
        return CliProcess(args, dir_, dir_ / "stderr.txt");
    }
    int run(const std::string& args) const { return start(args).wait(kRenderLimit); }
    std::string err() const { return readFile(dir_ / "stderr.txt"); }
    int passesInStats() const {
        return nlohmann::json::parse(readFile(dir_ / "stats.json")).at("passes").get<int>();
    }

    /// Seconds under TSan on a loaded machine.
    static constexpr std::chrono::seconds kRenderLimit{300};
    fs::path dir_;
};

TEST_F(ProgressiveCli, PassesOfEveryIntegratorAreCounted) {
    for (const char* integrator : {"photonmap", "path", "light"}) {
        ASSERT_EQ(run("render " + kSmall + " --integrator " + integrator +
                      " --passes 3 --stats stats.json -q -o out.pfm"),
                  0)
            << integrator << ": " << err();
        EXPECT_EQ(passesInStats(), 3) << integrator;
        EXPECT_EQ(pm::readImage(dir_ / "out.pfm").width, 16) << integrator;
    }
    // Without --passes, one pass: the image the photon mapper always made.
    ASSERT_EQ(run("render " + kSmall + " --stats stats.json -q -o out.pfm"), 0) << err();
    EXPECT_EQ(passesInStats(), 1);
}

TEST_F(ProgressiveCli, TimeBudgetEndsTheRender) {
    ASSERT_EQ(run("render " + kSmall + " --time 0.2 --stats stats.json -q -o out.pfm"), 0) << err();
    EXPECT_GE(passesInStats(), 1);
    EXPECT_EQ(pm::readImage(dir_ / "out.pfm").width, 16);
}

TEST_F(ProgressiveCli, SigintWritesTheMeanOfThePassesDoneAndExitsZero) {
    // Unbounded passes; SIGINT once the first snapshot shows a pass is complete.
    CliProcess render = start("render " + kSmall +
                              " --passes 1000000 --write-every 0.000001 --stats stats.json "
                              "-o out.pfm");
    ASSERT_TRUE(pm::test::pollFor(kRenderLimit, [&] { return fs::exists(dir_ / "out.pfm"); }));
    render.signal(SIGINT);
    EXPECT_EQ(render.wait(std::chrono::seconds(60)), 0) << err();
    EXPECT_GE(passesInStats(), 1);
    EXPECT_NE(err().find("interrupted after pass " + std::to_string(passesInStats())),
              std::string::npos)
        << err();
    EXPECT_EQ(pm::readImage(dir_ / "out.pfm").height, 12);
}

}  // namespace
