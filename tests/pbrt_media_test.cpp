// pbrt-v4 media (src/io/pbrt/media.cpp and the pbrt reader's MakeNamedMedium,
// MediumInterface, camera medium and "interface" shapes): what each maps to, and what is
// refused with its place.
#include <gtest/gtest.h>

#include "core/error.h"
#include "io/pbrt/media.h"
#include "io/pbrt/pbrt_scene.h"

namespace pm {
namespace {

SceneDescription parse(const std::string& text, std::vector<std::string>* warnings = nullptr) {
    return parsePbrtScene(text, "t.pbrt", ".", warnings, false);
}

std::string errorOf(const std::string& text) {
    try {
        std::vector<std::string> w;
        parse(text, &w);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

/// A world with a floor and a point light after `head` (before WorldBegin) and `body`.
std::string scene(const std::string& head, const std::string& body) {
    return head + "Camera \"perspective\"\nWorldBegin\n" +
           "LightSource \"point\" \"point3 from\" [0 1 0]\n"
           "Shape \"trianglemesh\" \"point3 P\" [-1 0 -1 1 0 -1 0 0 1]\n" +
           body;
}

constexpr const char* kFog =
    "MakeNamedMedium \"fog\" \"string type\" \"homogeneous\" \"rgb sigma_a\" [0.1 0.2 0.3] "
    "\"rgb sigma_s\" [1 2 3] \"float scale\" 0.5 \"float g\" -0.4\n";

TEST(PbrtMedia, HomogeneousWithScaleInterfaceShapesAndTheCameraMedium) {
    std::vector<std::string> w;
    SceneDescription d = parse(scene(std::string(kFog) + "MediumInterface \"\" \"fog\"\n",
                                     "AttributeBegin\nMediumInterface \"fog\" \"\"\n"
                                     "Material \"interface\"\nShape \"sphere\" \"float radius\" 2\n"
                                     "AttributeEnd\n"
                                     "AttributeBegin\nMediumInterface \"\" \"fog\"\n"
                                     "Material \"dielectric\"\nShape \"sphere\"\nAttributeEnd\n"
                                     "AttributeBegin\nMediumInterface \"\" \"\"\n"
                                     "Material \"interface\"\nShape \"sphere\"\nAttributeEnd\n"),
                               &w);
    ASSERT_EQ(d.media.size(), 1u);
    const MediumPoint mp = d.media[0].at({0, 0, 0});
    EXPECT_FLOAT_EQ(mp.sigmaA.b, 0.15f);
    EXPECT_FLOAT_EQ(mp.sigmaS.g, 1.0f);
    EXPECT_FLOAT_EQ(d.media[0].phase().g(), -0.4f);
    EXPECT_EQ(d.cameraMedium, 0);  // the outside medium at Camera
    // The interface sphere is a boundary (no material); the glass sphere is a surface with
    // fog outside; the last interface shape, with no medium on either side, is dropped.
    ASSERT_EQ(d.spheres.size(), 2u);
    EXPECT_EQ(d.spheres[0].material, -1);
    EXPECT_EQ(d.spheres[0].media.inside, 0);
    EXPECT_EQ(d.spheres[0].media.outside, -1);
    EXPECT_GE(d.spheres[1].material, 0);
    EXPECT_EQ(d.spheres[1].media.outside, 0);
    EXPECT_EQ(d.lightMedia, std::vector<int>{0});  // the point light: in the fog, as the camera
    EXPECT_TRUE(w.empty()) << w[0];
}

TEST(PbrtMedia, PresetsAndGrids) {
    SceneDescription d = parse(scene(
        "",
        "MakeNamedMedium \"milk\" \"string type\" \"homogeneous\" \"string preset\" \"Wholemilk\"\n"
        "MakeNamedMedium \"smoke\" \"string type\" \"uniformgrid\" \"integer nx\" 2 \"integer ny\" "
        "1 \"integer nz\" 1 \"float density\" [1 3] \"rgb sigma_s\" [1 1 1] \"rgb sigma_a\" [0 0 "
        "0] \"point3 p0\" [0 0 0] \"point3 p1\" [2 1 1]\n"
        "MakeNamedMedium \"tint\" \"string type\" \"rgbgrid\" \"rgb sigma_a\" [1 2 3] "
        "\"float scale\" 2\n"));
    ASSERT_EQ(d.media.size(), 3u);
    EXPECT_FLOAT_EQ(d.media[0].at({}).sigmaS.r, 2.55f);  // per mm, as pbrt-v4 gives them
    EXPECT_FLOAT_EQ(d.media[0].at({}).sigmaA.b, 0.014f);
    // pbrt's x is our −x (the handedness mirror): pbrt's (1, 0.5, 0.5), halfway between the
    // voxel centres 0.5 and 1.5, is our (−1, 0.5, 0.5).
    EXPECT_FLOAT_EQ(d.media[1].at({-1, 0.5f, 0.5f}).sigmaS.g, 2.0f);
    EXPECT_FLOAT_EQ(d.media[2].at({-0.5f, 0.5f, 0.5f}).sigmaA.b, 6.0f);  // a 1³ grid, scaled
}

TEST(PbrtMedia, BadMediaAreErrorsAtTheirPlace) {
    auto medium = [](const std::string& params) {
        return errorOf(scene("", "MakeNamedMedium \"m\" " + params + "\n"));
    };
    EXPECT_EQ(medium("\"string type\" \"homogeneous\" \"rgb sigma_s\" [1 -1 1]"),
              "t.pbrt:5:49: 'sigma_s' must not be negative");
    EXPECT_EQ(medium("\"string type\" \"homogeneous\" \"float g\" 1"),
              "t.pbrt:5:49: g must be in (-1, 1) (the Henyey-Greenstein asymmetry), got "
              "1.000000");
    EXPECT_EQ(medium("\"string type\" \"homogeneous\" \"spectrum sigma_s\" \"glass-BK7\""),
              "t.pbrt:5:49: named spectrum \"glass-BK7\" for 'sigma_s' is not known: give \"rgb "
              "sigma_s\"");
    EXPECT_NE(medium("\"string type\" \"homogeneous\" \"string preset\" \"Espresso\"")
                  .find("t.pbrt:5:49: medium preset \"Espresso\" is not known (known: Apple,"),
              std::string::npos);
    EXPECT_EQ(medium("\"string type\" \"uniformgrid\" \"integer nx\" 2 \"float density\" [1]"),
              "t.pbrt:5:64: density has 1 values; nx · ny · nz = 2");
    EXPECT_EQ(medium("\"string type\" \"nanovdb\""),
              "t.pbrt:5:1: nanovdb medium \"m\" needs \"string filename\"");
    EXPECT_EQ(medium("\"string type\" \"cloud\""),
              "t.pbrt:5:21: medium type \"cloud\" is not supported (known: homogeneous, "
              "uniformgrid, rgbgrid, nanovdb)");
    EXPECT_EQ(errorOf(scene("", "MediumInterface \"smoke\" \"\"\nShape \"sphere\"\n")),
              "t.pbrt:6:1: undefined medium \"smoke\" (no MakeNamedMedium)");
}

TEST(PbrtMedia, AnOpenShapeWithAMediumInsideIsAWarning) {
    std::vector<std::string> w;
    parse(scene(kFog,
                "MediumInterface \"fog\" \"\"\nMaterial \"interface\"\n"
                "Shape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0]\n"),
          &w);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_EQ(w[0].rfind("t.pbrt:8:1: a shape with medium \"fog\" inside is not closed", 0), 0u)
        << w[0];
}

}  // namespace
}  // namespace pm
