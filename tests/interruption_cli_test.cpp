// SIGINT and SIGTERM during a photon-mapper render: the image of the tiles finished so far is
// written (the rest black), with a message and exit code 128 + signal; SIGKILL leaves an
// earlier output file untouched. Every wait is bounded (a child still running past its bound is
// killed and fails the test); no timing assertions.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_process.h"
#include "io/image_io.h"
#include "temp_dir.h"

namespace {

namespace fs = std::filesystem;
using pm::test::CliProcess;
using pm::test::readFile;

class InterruptCli : public ::testing::Test {
  protected:
    void SetUp() override { dir_ = pm::test::freshTestDirectory("pm-interrupt-cli"); }
    void TearDown() override { fs::remove_all(dir_); }

    /// Starts a render long enough to be interrupted in its camera pass (the built-in Cornell
    /// box, 256², 16 spp: tens of seconds), progress lines on stderr (not a terminal).
    CliProcess startRender() const {
        fs::remove(dir_ / "stderr.txt");  // the poll must not read the previous run's lines
        return CliProcess(
            "render -o out.pfm --width 256 --height 256 --spp 16 "
            "--photons 20000 --caustic-photons 10000",
            dir_, dir_ / "stderr.txt");
    }
    std::string err() const { return readFile(dir_ / "stderr.txt"); }
    /// Polls until the camera pass has reported progress (minutes under TSan when loaded).
    bool waitForCameraPass() const {
        return pm::test::pollFor(std::chrono::seconds(300),
                                 [&] { return err().find("camera pass:") != std::string::npos; });
    }

    static constexpr std::chrono::seconds kTilesLimit{60};
    fs::path dir_;
};

TEST_F(InterruptCli, SigintAndSigtermWriteThePartialImage) {
    for (int signal : {SIGINT, SIGTERM}) {
        SCOPED_TRACE(signal);
        CliProcess render = startRender();
        ASSERT_TRUE(waitForCameraPass()) << err();
        render.signal(signal);
        // The tiles in flight: well under a second, seconds under TSan on a loaded machine.
        EXPECT_EQ(render.wait(kTilesLimit), 128 + signal) << err();
        EXPECT_NE(err().find("interrupted: wrote out.pfm with"), std::string::npos) << err();
        pm::Image image = pm::readImage(dir_ / "out.pfm");
        EXPECT_EQ(image.width, 256);
        int rendered = 0, black = 0;
        for (const pm::RGB& p : image.pixels) (p.isBlack() ? black : rendered)++;
        EXPECT_GT(rendered, 0);
        EXPECT_GT(black, 0);
        fs::remove(dir_ / "out.pfm");
    }
}

TEST_F(InterruptCli, SigkillLeavesTheEarlierOutputUntouched) {
    const std::string earlier = "an earlier render's bytes";
    std::ofstream(dir_ / "out.pfm") << earlier;
    CliProcess render = startRender();
    ASSERT_TRUE(waitForCameraPass()) << err();
    render.signal(SIGKILL);
    EXPECT_EQ(render.wait(std::chrono::seconds(30)), -SIGKILL);
    EXPECT_EQ(readFile(dir_ / "out.pfm"), earlier);
    // No temporary file of the atomic write is left beside it either.
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir_)) files += e.path().filename() != "stderr.txt";
    EXPECT_EQ(files, 1);
}

}  // namespace
