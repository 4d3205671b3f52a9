// compareImages and its report on small synthetic images whose metrics are computed by hand,
// the false-colour error image, and `photonmap compare` end to end.
#include "core/image_compare.h"

#include <gtest/gtest.h>
#include <stb/stb_image.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "io/comparison_report.h"
#include "io/image_io.h"
#include "temp_dir.h"

namespace pm {
namespace {

namespace fs = std::filesystem;
using test::readFile;

Image constant(int w, int h, RGB value) {
    Image image(w, h);
    for (RGB& p : image.pixels) p = value;
    return image;
}

/// 32x16: B = (1, 2, 4) everywhere; A = B but red + 0.5 in the right block (x 16..31).
/// By hand: RMSE_R = sqrt(256 * 0.25 / 512) = sqrt(1/8), RMSE = sqrt(256 * 0.25 / 1536) =
/// sqrt(1/24); mean A_R = 1.25, so the red mean is 25% high; eps = 0.01 * 7/3; the right block's
/// channel averages are 7.5/3 against 7/3, relative 0.5 / 7.
struct RedShift {
    Image a = constant(32, 16, RGB(1, 2, 4));
    Image b = constant(32, 16, RGB(1, 2, 4));
    RedShift() {
        for (int y = 0; y < 16; ++y)
            for (int x = 16; x < 32; ++x) a.at(x, y).r += 0.5f;
    }
};

TEST(ImageCompare, IdenticalImagesReportZero) {
    Image a(40, 33);
    for (size_t i = 0; i < a.pixels.size(); ++i)
        a.pixels[i] = RGB(0.1f * (i % 7), 0.01f * (i % 13), 2.0f + (i % 5));
    const ImageComparison c = compareImages(a, a);
    EXPECT_EQ(c.width, 40);
    EXPECT_EQ(c.height, 33);
    EXPECT_EQ(c.rmse, 0);
    EXPECT_EQ(c.maxPixelRelativeError, 0);
    for (int ch = 0; ch < 3; ++ch) {
        EXPECT_EQ(c.rmsePerChannel[ch], 0);
        EXPECT_EQ(c.meanRelativeError[ch], 0);
        EXPECT_EQ(c.meanAbsRelativeError[ch], 0);
        EXPECT_EQ(c.meanA[ch], c.meanB[ch]);
    }
    EXPECT_EQ(c.blocks, 4);  // 2 x 2 full blocks; the 8-wide and 1-high rests are left out
    ASSERT_TRUE(c.worstBlock);
    EXPECT_EQ(c.worstBlock->relative, 0);
    EXPECT_EQ(c.worstBlock->x, 0);  // ties go to the first block
    EXPECT_EQ(c.worstBlock->y, 0);
}

TEST(ImageCompare, KnownRmseAndRelativeMeans) {
    RedShift s;
    const ImageComparison c = compareImages(s.a, s.b);
    EXPECT_NEAR(c.rmse, std::sqrt(1.0 / 24), 1e-12);
    EXPECT_NEAR(c.rmsePerChannel[0], std::sqrt(1.0 / 8), 1e-12);
    EXPECT_EQ(c.rmsePerChannel[1], 0);
    EXPECT_EQ(c.rmsePerChannel[2], 0);
    EXPECT_NEAR(c.meanA[0], 1.25, 1e-12);
    EXPECT_NEAR(c.meanB[2], 4, 1e-12);
    EXPECT_NEAR(c.meanRelativeError[0], 0.25, 1e-12);
    EXPECT_EQ(c.meanRelativeError[1], 0);
    const double eps = 0.01 * 7.0 / 3.0;
    EXPECT_NEAR(c.epsilon, eps, 1e-12);
    // Half the pixels have |A - B| / (|B| + eps) = 0.5 / (1 + eps) in red, the rest 0.
    EXPECT_NEAR(c.meanAbsRelativeError[0], 0.25 / (1 + eps), 1e-12);
    EXPECT_EQ(c.meanAbsRelativeError[2], 0);
    EXPECT_NEAR(c.maxPixelRelativeError, 0.5 / (1 + eps) / 3, 1e-12);
    EXPECT_EQ(c.blocks, 2);
    ASSERT_TRUE(c.worstBlock);
    EXPECT_EQ(c.worstBlock->x, 16);
    EXPECT_EQ(c.worstBlock->y, 0);
    EXPECT_NEAR(c.worstBlock->meanA, 7.5 / 3, 1e-12);
    EXPECT_NEAR(c.worstBlock->meanB, 7.0 / 3, 1e-12);
    EXPECT_NEAR(c.worstBlock->relative, 0.5 / 7, 1e-12);
}

TEST(ImageCompare, WorstBlockIsFoundAmongFullBlocksOnly) {
    // 48x40: 3 x 2 full blocks; rows 32..39 form no full block.
    const Image b = constant(48, 40, RGB(1));
    Image a = b;
    for (int y = 16; y < 32; ++y)
        for (int x = 32; x < 48; ++x) a.at(x, y) = RGB(1.2f);  // block (32, 16): 20% high
    a.at(3, 4) = RGB(3);                                       // block (0, 0): mean 1 + 2/256
    a.at(5, 35) = RGB(100);                                    // in no block, but in the RMSE
    const std::vector<BlockError> blocks = blockErrors(a, b);
    ASSERT_EQ(blocks.size(), 6u);
    EXPECT_EQ(blocks[0].x, 0);
    EXPECT_EQ(blocks[0].y, 0);
    EXPECT_NEAR(blocks[0].relative, 2.0 / 256, 1e-12);
    EXPECT_EQ(blocks[1].x, 16);  // row by row
    EXPECT_EQ(blocks[1].y, 0);
    EXPECT_EQ(blocks[1].relative, 0);
    EXPECT_EQ(blocks[5].x, 32);
    EXPECT_EQ(blocks[5].y, 16);
    EXPECT_NEAR(blocks[5].relative, 0.2, 1e-6);  // 1.2f is 1.2 to float precision

    const ImageComparison c = compareImages(a, b);
    ASSERT_TRUE(c.worstBlock);
    EXPECT_EQ(c.worstBlock->x, 32);
    EXPECT_EQ(c.worstBlock->y, 16);
    EXPECT_NEAR(c.worstBlock->relative, 0.2, 1e-6);
    // Squared error per channel: 256 * 0.04 + 4 + 99^2, over 48 * 40 pixels.
    EXPECT_NEAR(c.rmse, std::sqrt((256 * 0.04 + 4 + 99 * 99) / (48 * 40)), 1e-5);
    // Clamped to [0, 1], only the 20% block differs: 1.2 and 3 and 100 are all 1 against 1.
    EXPECT_EQ(c.clampMax, 1);
    EXPECT_EQ(c.clampedRmse, 0);
    // Clamped to [0, 2]: the block's 0.2 and the pixel's 1 (3 → 2) and 1 (100 → 2).
    const ImageComparison c2 = compareImages(a, b, 2.0);
    EXPECT_NEAR(c2.clampedRmse, std::sqrt((256 * 0.04 + 1 + 1) / (48 * 40)), 1e-5);
}

TEST(ImageCompare, SignsAndBlackReference) {
    // Red 10% low, green black in both, blue black only in the reference.
    const Image a = constant(16, 16, RGB(0.9f, 0, 3));
    const Image b = constant(16, 16, RGB(1, 0, 0));
    const ImageComparison c = compareImages(a, b);
    EXPECT_NEAR(c.meanRelativeError[0], -0.1, 1e-6);
    EXPECT_EQ(c.meanRelativeError[1], 0);
    EXPECT_EQ(c.meanRelativeError[2], std::numeric_limits<double>::infinity());
    const double eps = 0.01 / 3;
    EXPECT_NEAR(c.meanAbsRelativeError[0], 0.1 / (1 + eps), 1e-6);
    EXPECT_EQ(c.meanAbsRelativeError[1], 0);
    EXPECT_NEAR(c.meanAbsRelativeError[2], 3 / eps, 1e-6);
    ASSERT_TRUE(c.worstBlock);
    // Channel averages 3.9/3 against 1/3.
    EXPECT_NEAR(c.worstBlock->relative, 2.9, 1e-6);

    // The JSON has no infinity: it becomes null.
    const nlohmann::json j = nlohmann::json::parse(comparisonToJson(c, "a", "b").dump());
    EXPECT_TRUE(j["mean_relative_error"][2].is_null());
    EXPECT_NEAR(j["mean_relative_error"][0].get<double>(), -0.1, 1e-6);
}

TEST(ImageCompare, NoFullBlockInASmallImage) {
    const ImageComparison c = compareImages(constant(15, 40, RGB(1)), constant(15, 40, RGB(2)));
    EXPECT_EQ(c.blocks, 0);
    EXPECT_FALSE(c.worstBlock);
    EXPECT_NEAR(c.meanRelativeError[1], -0.5, 1e-12);
    EXPECT_NE(comparisonText(c, "a", "b").find("block error: none"), std::string::npos);
    EXPECT_TRUE(comparisonToJson(c, "a", "b")["worst_block"].is_null());
}

TEST(ImageCompare, DifferentSizesAreAnError) {
    const Image a(4, 3), b(3, 4);
    try {
        compareImages(a, b);
        FAIL() << "no error for different sizes";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("4x3 against 3x4"), std::string::npos) << e.what();
    }
    EXPECT_THROW(blockErrors(a, b), Error);
    EXPECT_THROW(relativeErrorImage(a, b), Error);
}

TEST(ImageCompare, TextAndJsonCarryTheNumbers) {
    RedShift s;
    const ImageComparison c = compareImages(s.a, s.b);
    const std::string text = comparisonText(c, "a.pfm", "b.pfm");
    EXPECT_NE(text.find("RMSE: 0.204124 (R 0.353553, G 0, B 0)"), std::string::npos) << text;
    EXPECT_NE(text.find("R +25%, G +0%, B +0%"), std::string::npos) << text;
    EXPECT_NE(text.find("7.143% at x 16..31, y 0..15"), std::string::npos) << text;
    const nlohmann::json j = comparisonToJson(c, "a.pfm", "b.pfm");
    EXPECT_EQ(j["b"], "b.pfm");
    EXPECT_NEAR(j["rmse"].get<double>(), std::sqrt(1.0 / 24), 1e-12);
    EXPECT_NEAR(j["mean_relative_error"][0].get<double>(), 0.25, 1e-12);
    EXPECT_EQ(j["worst_block"]["x"], 16);
    EXPECT_EQ(j["blocks"], 2);
}

TEST(ImageCompare, RelativeErrorImageAndFalseColour) {
    RedShift s;
    const Image error = relativeErrorImage(s.a, s.b);
    const ImageComparison c = compareImages(s.a, s.b);
    EXPECT_EQ(error.at(0, 0).r, 0);
    EXPECT_FLOAT_EQ(error.at(20, 3).g, static_cast<float>(c.maxPixelRelativeError));

    // Ends and middle of the ramp, as the 8-bit sRGB codes a .png gets; out of range and NaN
    // saturate.
    Image values(6, 1);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float v[] = {0, 2, 1, 5, -1, nan};
    for (int x = 0; x < 6; ++x) values.at(x, 0) = RGB(v[x]);
    const Image colour = falseColour(values, 2);
    auto codes = [&](int x) {
        const RGB p = colour.at(x, 0);
        return std::array<int, 3>{linearToSrgb8(p.r), linearToSrgb8(p.g), linearToSrgb8(p.b)};
    };
    using Codes = std::array<int, 3>;
    EXPECT_EQ(codes(0), (Codes{68, 1, 84}));     // viridis at 0
    EXPECT_EQ(codes(1), (Codes{253, 231, 37}));  // viridis at 1
    EXPECT_EQ(codes(2), (Codes{33, 145, 140}));  // viridis at 1/2
    EXPECT_EQ(codes(3), codes(1));
    EXPECT_EQ(codes(4), codes(0));
    EXPECT_EQ(codes(5), codes(1));
}

// ---- `photonmap compare` end to end ----------------------------------------------------------

class CompareCli : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = pm::test::freshTestDirectory("pm-compare");
        RedShift s;
        writeImage(dir_ / "a.pfm", s.a);
        writeImage(dir_ / "b.pfm", s.b);
    }
    void TearDown() override { fs::remove_all(dir_); }

    struct Run {
        int exitCode;
        std::string out, err;
    };
    /// Runs `photonmap compare ARGS` in dir_; the paths involved hold no quotes.
    Run run(const std::string& args) const {
        const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
        const std::string cmd = "cd '" + dir_.string() + "' && '" + PM_CLI_PATH + "' compare " +
                                args + " >'" + out.string() + "' 2>'" + err.string() + "'";
        const int status = std::system(cmd.c_str());
        return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, readFile(out), readFile(err)};
    }
    fs::path dir_;
};

TEST_F(CompareCli, PrintsWritesJsonAndErrorImage) {
    const Run r = run("a.pfm b.pfm --json c.json --error-image err.png");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("RMSE: 0.204124 (R 0.353553, G 0, B 0)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("(mean A - mean B) / mean B: R +25%, G +0%, B +0%"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("7.143% at x 16..31, y 0..15"), std::string::npos) << r.out;

    const nlohmann::json j = nlohmann::json::parse(readFile(dir_ / "c.json"));
    EXPECT_NEAR(j["rmse"].get<double>(), std::sqrt(1.0 / 24), 1e-12);
    EXPECT_NEAR(j["worst_block"]["relative_error"].get<double>(), 0.5 / 7, 1e-12);
    EXPECT_EQ(j["error_image"]["path"], "err.png");
    const double eps = 0.01 * 7.0 / 3.0;
    EXPECT_NEAR(j["error_image"]["max"].get<double>(), 0.5 / (1 + eps) / 3, 1e-12);

    // Left half without error: the bottom of the ramp; right half: its top (the maximum).
    int w = 0, h = 0, comp = 0;
    unsigned char* png = stbi_load((dir_ / "err.png").c_str(), &w, &h, &comp, 3);
    ASSERT_NE(png, nullptr);
    EXPECT_EQ(w, 32);
    EXPECT_EQ(h, 16);
    EXPECT_EQ(png[0], 68);
    EXPECT_EQ(png[2], 84);
    EXPECT_EQ(png[3 * 20], 253);
    EXPECT_EQ(png[3 * 20 + 1], 231);
    stbi_image_free(png);
}

TEST_F(CompareCli, ClampSetsTheClampedRmse) {
    // Red 1.5 against 1 in the right half: clamped to [0, 1] both are 1; to [0, 2] the RMSE.
    Run r = run("a.pfm b.pfm --json c.json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("clamped RMSE (values clamped to [0, 1]): 0\n"), std::string::npos)
        << r.out;
    r = run("a.pfm b.pfm --json c.json --clamp 2");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    // G (2) and B (4 → 2) agree; R differs by 0.5 in half the pixels.
    EXPECT_NE(r.out.find("clamped RMSE (values clamped to [0, 2]): 0.204124"), std::string::npos)
        << r.out;
    const nlohmann::json j = nlohmann::json::parse(readFile(dir_ / "c.json"));
    EXPECT_NEAR(j["clamped_rmse"].get<double>(), std::sqrt(1.0 / 24), 1e-12);
    EXPECT_EQ(j["clamp_max"].get<double>(), 2);
    r = run("a.pfm b.pfm --clamp 0");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("--clamp"), std::string::npos) << r.err;
}

TEST_F(CompareCli, ErrorMaxFixesTheRamp) {
    const Run r = run("a.pfm b.pfm --error-image err.png --error-max 1");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("error image: err.png"), std::string::npos) << r.out;
    int w = 0, h = 0, comp = 0;
    unsigned char* png = stbi_load((dir_ / "err.png").c_str(), &w, &h, &comp, 3);
    ASSERT_NE(png, nullptr);
    EXPECT_LT(png[3 * 20], 253);  // 0.16 of the way up the ramp: not yellow
    stbi_image_free(png);
}

TEST_F(CompareCli, DifferentSizesNameBothFiles) {
    writeImage(dir_ / "small.pfm", constant(8, 4, RGB(1)));
    const Run r = run("a.pfm small.pfm");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("a.pfm is 32x16 but small.pfm is 8x4"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(CompareCli, UnreadableFileIsAnError) {
    const Run r = run("a.pfm missing.exr --json c.json");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("missing.exr"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "c.json"));
}

TEST_F(CompareCli, UnwritableOutputFailsBeforeWritingAnything) {
    const Run r = run("a.pfm b.pfm --error-image err.png --json no/such/dir/c.json");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("c.json"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "err.png"));
}

TEST_F(CompareCli, MisuseExitsWithTwo) {
    EXPECT_EQ(run("a.pfm").exitCode, 2);
    EXPECT_EQ(run("a.pfm b.pfm --no-such-option").exitCode, 2);
    EXPECT_EQ(run("a.pfm b.pfm --error-image err.txt").exitCode, 2);
    EXPECT_EQ(run("a.pfm b.pfm --error-image err.png --error-max 0").exitCode, 2);
    EXPECT_FALSE(fs::exists(dir_ / "err.png"));
}

}  // namespace
}  // namespace pm
