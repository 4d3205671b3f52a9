// `photonmap render scene.pbrt`: the CLI dispatches on the extension, prints the loader's
// warnings and goes on, or stops at the first of them with --strict (exit 1, no image); bad
// pbrt input is one message with file:line and exit 1.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "temp_dir.h"

namespace {

namespace fs = std::filesystem;

struct CliResult {
    int exitCode;
    std::string err;
};

class PbrtCli : public ::testing::Test {
  protected:
    void SetUp() override { dir_ = pm::test::freshTestDirectory("pm-pbrt-cli"); }
    void TearDown() override { fs::remove_all(dir_); }

    void write(const std::string& name, const std::string& text) {
        std::ofstream(dir_ / name) << text;
    }
    CliResult run(const std::string& args) {
        fs::path err = dir_ / "stderr.txt";
        std::string cmd = "cd '" + dir_.string() + "' && '" + PM_CLI_PATH + "' " + args + " 2>'" +
                          err.string() + "' >/dev/null";
        int status = std::system(cmd.c_str());
        return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, pm::test::readFile(err)};
    }
    bool exists(const std::string& name) const { return fs::exists(dir_ / name); }

    fs::path dir_;
};

const std::string kScene =
    "LookAt 0 2 -4  0 0 0  0 1 0\nCamera \"perspective\" \"float fov\" 45\n"
    "Film \"rgb\" \"integer xresolution\" 8 \"integer yresolution\" 8\n"
    "WorldBegin\nLightSource \"point\" \"point3 from\" [0 2 0] \"rgb I\" [5 5 5]\n"
    "Shape \"trianglemesh\" \"point3 P\" [-1 0 -1 1 0 -1 1 0 1 -1 0 1] \"integer indices\" [0 1 2 "
    "0 2 3]\n";
const std::string kTiny = "--spp 1 --photons 500 --caustic-photons 100 --gather-rays 2 --quiet";

TEST_F(PbrtCli, RendersWithWarningsAndStopsUnderStrict) {
    write("s.pbrt", kScene + "Shape \"cylinder\"\n");
    CliResult ok = run("render s.pbrt -o out.pfm " + kTiny);
    EXPECT_EQ(ok.exitCode, 0) << ok.err;
    EXPECT_TRUE(exists("out.pfm"));
    EXPECT_NE(ok.err.find("warning: s.pbrt:7:1: shape \"cylinder\""), std::string::npos) << ok.err;

    CliResult strict = run("render s.pbrt -o strict.pfm --strict " + kTiny);
    EXPECT_EQ(strict.exitCode, 1);
    EXPECT_FALSE(exists("strict.pfm"));
    EXPECT_NE(strict.err.find("error: s.pbrt:7:1: shape \"cylinder\""), std::string::npos)
        << strict.err;
    EXPECT_NE(strict.err.find("under --strict"), std::string::npos) << strict.err;
}

TEST_F(PbrtCli, BadInputIsExitOneWithThePlace) {
    write("bad.pbrt", kScene + "AttributeEnd\n");
    CliResult r = run("render bad.pbrt -o out.pfm " + kTiny);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("bad.pbrt:7:1: AttributeEnd without a matching AttributeBegin"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(exists("out.pfm"));

    write("typo.pbrt", kScene + "Shape \"sphere\" \"float radius\" \"one\"\n");
    r = run("render typo.pbrt -o out.pfm " + kTiny);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("typo.pbrt:7:31: 'radius' is a float: expected a number, got \"one\""),
              std::string::npos)
        << r.err;

    // A missing environment image, a bad filter: the message names the file and the place.
    write("sky.pbrt", kScene + "LightSource \"infinite\" \"string filename\" \"sky.exr\"\n");
    r = run("render sky.pbrt -o out.pfm " + kTiny);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("sky.pbrt:7:24: environment map \"sky.exr\": "), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("sky.exr: cannot read OpenEXR file"), std::string::npos) << r.err;
    EXPECT_FALSE(exists("out.pfm"));
    write("filter.pbrt", "PixelFilter \"gaussian\" \"float xradius\" -2\n" + kScene);
    r = run("render filter.pbrt -o out.pfm " + kTiny);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("filter.pbrt:1:24: PixelFilter \"gaussian\": xradius must be in (0, 16] "
                         "pixels, got -2"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(exists("out.pfm"));
}

TEST_F(PbrtCli, FilterOptionOverridesTheFile) {
    // --filter box renders the file's scene as pbrt's default Gaussian would not: a different
    // image (the same seed).
    write("s.pbrt", kScene);
    EXPECT_EQ(run("render s.pbrt -o gauss.pfm " + kTiny).exitCode, 0);
    EXPECT_EQ(run("render s.pbrt -o box.pfm --filter box " + kTiny).exitCode, 0);
    EXPECT_NE(pm::test::readFile(dir_ / "gauss.pfm"), pm::test::readFile(dir_ / "box.pfm"));
}

}  // namespace
