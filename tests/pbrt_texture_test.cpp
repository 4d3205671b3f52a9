// pbrt-v4 image textures read as their average colour: PNG, TGA and HDR files written here
// with known pixels, decoded by the texture's encoding (sRGB, linear, gamma), scale and
// invert as pbrt-v4 applies them per texel, and unreadable images as errors at their place.
#include <gtest/gtest.h>
#include <stb/stb_image_write.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "expect_error.h"
#include "io/pbrt/pbrt_scene.h"
#include "temp_dir.h"

namespace pm {
namespace {

namespace fs = std::filesystem;

/// 8-bit codes of a 2 × 2 RGB image: the primaries, a mid grey and a mixed colour.
const std::vector<unsigned char> kCodes = {255, 0, 0, 0, 255, 0, 128, 128, 128, 10, 200, 60};

double srgbToLinear(double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

/// Per channel: the mean over the four pixels of f(code / 255).
template <typename F>
RGB meanOf(F f) {
    double sum[3] = {0, 0, 0};
    for (size_t i = 0; i < kCodes.size(); ++i) sum[i % 3] += f(kCodes[i] / 255.0);
    return RGB(float(sum[0] / 4), float(sum[1] / 4), float(sum[2] / 4));
}

class PbrtImageTexture : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = pm::test::freshTestDirectory("pm-pbrt-tex");
        ASSERT_TRUE(stbi_write_png((dir_ / "tex.png").c_str(), 2, 2, 3, kCodes.data(), 6));
        ASSERT_TRUE(stbi_write_tga((dir_ / "tex.tga").c_str(), 2, 2, 3, kCodes.data()));
    }
    void TearDown() override { fs::remove_all(dir_); }

    /// The scene's sphere material under a texture of `params` (line 3 of t.pbrt).
    SceneDescription parse(const std::string& params, const std::string& materialParam,
                           std::vector<std::string>* warnings = nullptr) {
        std::string text =
            "WorldBegin\nLightSource \"point\"\n"
            "Texture \"t\" " +
            params + "\nMaterial \"conductor\" " + materialParam + "\nShape \"sphere\"\n";
        return parsePbrtScene(text, "t.pbrt", dir_, warnings, false);
    }
    RGB reflectance(const std::string& params, std::vector<std::string>* warnings = nullptr) {
        SceneDescription d =
            parse("\"spectrum\" \"imagemap\" " + params, "\"texture reflectance\" \"t\"", warnings);
        return std::get<ConductorModel>(d.materials.at(size_t(d.spheres.at(0).material)).model)
            .reflectance->value;
    }
    std::string errorOf(const std::string& params) {
        return test::errorMessage([&] { reflectance(params); });
    }

    fs::path dir_;
};

void expectNear(RGB a, RGB b, float tol) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], tol) << "channel " << c;
}

TEST_F(PbrtImageTexture, PngIsTheMeanOfItsPixelsDecodedFromSrgb) {
    std::vector<std::string> w;
    RGB r = reflectance("\"string filename\" \"tex.png\"", &w);
    // pbrt-v4's default for .png is sRGB, decoded per texel before the mean (the decoded mean
    // code would be another number: the curve is not linear).
    expectNear(r, meanOf(srgbToLinear), 1e-6f);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_EQ(w[0], "t.pbrt:3:1: image texture \"tex.png\" approximated by its average colour");
}

TEST_F(PbrtImageTexture, LinearAndGammaEncodings) {
    expectNear(reflectance("\"string filename\" \"tex.png\" \"string encoding\" \"linear\""),
               meanOf([](double c) { return c; }), 1e-6f);
    expectNear(reflectance("\"string filename\" \"tex.png\" \"string encoding\" \"gamma 2.2\""),
               meanOf([](double c) { return std::pow(c, 2.2); }), 1e-6f);
    // pbrt-v4 decodes sRGB by default for .png files only: a TGA is linear unless told.
    expectNear(reflectance("\"string filename\" \"tex.tga\""), meanOf([](double c) { return c; }),
               1e-6f);
    expectNear(reflectance("\"string filename\" \"tex.tga\" \"string encoding\" \"sRGB\""),
               meanOf(srgbToLinear), 1e-6f);
}

TEST_F(PbrtImageTexture, ScaleAndInvertPerTexel) {
    // pbrt-v4: v = scale · texel, inverted as max(0, 1 − v) per texel; with scale 2 the
    // saturated texels clamp, so the result is not 1 − 2 · mean.
    expectNear(reflectance("\"string filename\" \"tex.png\" \"float scale\" 0.5"),
               meanOf([](double c) { return 0.5 * srgbToLinear(c); }), 1e-6f);
    expectNear(
        reflectance("\"string filename\" \"tex.png\" \"float scale\" 2 \"bool invert\" true"),
        meanOf([](double c) { return std::max(0.0, 1 - 2 * srgbToLinear(c)); }), 1e-6f);
}

TEST_F(PbrtImageTexture, FloatTexturesReadTheFirstChannel) {
    // A float image texture as roughness: pbrt-v4 reads channel 0 (red) of an RGB image.
    SceneDescription d = parse(
        "\"float\" \"imagemap\" \"string filename\" \"tex.png\" \"string encoding\" \"linear\"",
        "\"rgb reflectance\" [1 1 1] \"texture roughness\" \"t\" \"bool remaproughness\" false");
    const Material& m = d.materials.at(size_t(d.spheres.at(0).material));
    float red = (255 + 0 + 128 + 10) / 255.0f / 4;
    const Roughness& r = std::get<ConductorModel>(m.model).roughness;
    EXPECT_NEAR(r.u.value, red, 1e-6f);  // α = red, not remapped
    EXPECT_NEAR(r.v.value, red, 1e-6f);
    EXPECT_FALSE(r.remap);
}

TEST_F(PbrtImageTexture, HdrIsLinear) {
    // Powers of two, exact in RGBE; below 1, so that the reflectance is not scaled down. The
    // encoding applies to 8- and 16-bit codes only, as in pbrt-v4.
    const float px[6] = {0.25f, 0.5f, 0.125f, 0.5f, 0.25f, 0.0625f};
    ASSERT_TRUE(stbi_write_hdr((dir_ / "sky.hdr").c_str(), 2, 1, 3, px));
    expectNear(reflectance("\"string filename\" \"sky.hdr\" \"string encoding\" \"sRGB\""),
               RGB(0.375f, 0.375f, 0.09375f), 1e-6f);
}

TEST_F(PbrtImageTexture, EnvironmentMapPngIsAnImage) {
    // Looked up by texel (tests/environment_light_test.cpp): +z is the square's centre, the
    // pixel (1, 1) of 2 × 2, decoded from sRGB.
    std::string text =
        "WorldBegin\nLightSource \"infinite\" \"string filename\" \"tex.png\"\n"
        "Shape \"sphere\"\n";
    std::vector<std::string> w;
    SceneDescription d = parsePbrtScene(text, "t.pbrt", dir_, &w, false);
    ASSERT_EQ(d.lights.size(), 1u);
    expectNear(d.lights[0].emittedRadiance({0, 0, 1}, {0, 0, 1}),
               RGB(float(srgbToLinear(10 / 255.0)), float(srgbToLinear(200 / 255.0)),
                   float(srgbToLinear(60 / 255.0))),
               1e-6f);
    EXPECT_TRUE(w.empty());
}

TEST_F(PbrtImageTexture, UnreadableImagesAreErrorsAtTheTexture) {
    // Truncated: the header and half of the data.
    auto size = fs::file_size(dir_ / "tex.png");
    fs::copy_file(dir_ / "tex.png", dir_ / "cut.png");
    fs::resize_file(dir_ / "cut.png", size / 2);
    std::string cut = errorOf("\"string filename\" \"cut.png\"");
    EXPECT_EQ(cut.rfind("t.pbrt:3:1: image texture \"cut.png\": " + (dir_ / "cut.png").string() +
                            ": cannot read the image: ",
                        0),
              0u)
        << cut;
    EXPECT_EQ(errorOf("\"string filename\" \"none.png\""),
              "t.pbrt:3:1: image texture \"none.png\": " + (dir_ / "none.png").string() +
                  ": no such file");
    // Not an image at all, and a missing .exr: the same place and the image's name.
    std::ofstream(dir_ / "text.jpg") << "not a JPEG";
    EXPECT_NE(errorOf("\"string filename\" \"text.jpg\"").find("cannot read the image"),
              std::string::npos);
    std::string exr = errorOf("\"string filename\" \"none.exr\"");
    EXPECT_EQ(
        exr.rfind("t.pbrt:3:1: image texture \"none.exr\": " + (dir_ / "none.exr").string(), 0), 0u)
        << exr;
    EXPECT_EQ(errorOf("\"string filename\" \"tex.png\" \"string encoding\" \"gamma x\""),
              "t.pbrt:3:63: encoding \"gamma x\": the gamma must be a number > 0");
    EXPECT_EQ(errorOf("\"string filename\" \"tex.png\" \"string encoding\" \"bt709\""),
              "t.pbrt:3:63: unknown encoding \"bt709\" (expected \"linear\", \"sRGB\" or \"gamma "
              "<value>\")");
    EXPECT_EQ(errorOf(""), "t.pbrt:3:1: imagemap texture \"t\" needs \"string filename\"");
}

}  // namespace
}  // namespace pm
