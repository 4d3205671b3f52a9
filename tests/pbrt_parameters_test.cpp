// pbrt parameter lists: every type, aliases, counts, type errors with their place, spectra
// (constant, pairs, named, blackbody) and unused-parameter warnings.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "core/error.h"
#include "expect_error.h"
#include "io/pbrt/parameters.h"
#include "io/pbrt/spectrum.h"

namespace pm::pbrt {
namespace {

class Source : public TokenSource {
  public:
    explicit Source(const std::string& text) : t_(text, "p.pbrt") {}
    std::optional<Token> next() override {
        if (peeked_) return std::exchange(peeked_, std::nullopt);
        return t_.next();
    }
    const Token* peek() override {
        if (!peeked_) peeked_ = t_.next();
        return peeked_ ? &*peeked_ : nullptr;
    }

  private:
    Tokenizer t_;
    std::optional<Token> peeked_;
};

std::vector<Parameter> parse(const std::string& text) {
    Source s(text);
    return parseParameters(s);
}

std::string errorOf(const std::string& text) {
    return test::errorMessage([&] { parse(text); });
}

TEST(PbrtParameters, EveryType) {
    std::vector<std::string> warnings;
    Diagnostics diag(&warnings, false);
    ParameterDictionary d(
        parse(R"("integer n" [1 2 3] "float f" 2.5 "point2 uv" [0 1 1 0] "point3 P" [1 2 3 4 5 6]
                 "vector3 v" [0 0 1] "normal N" [0 1 0] "rgb c" [0.1 0.2 0.3] "bool b" true
                 "bool q" "false" "string s" "x" "texture t" "tex" "spectrum k" 0.25
                 "point p" [1 1 1] "color old" [1 0 0] "normal3 n3" [1 0 0] Shape)"),
        diag);
    EXPECT_EQ(d.getInts("n"), (std::vector<int>{1, 2, 3}));
    EXPECT_EQ(d.getFloat("f", 0), 2.5f);
    EXPECT_EQ(d.getPoint2s("uv").size(), 2u);
    ASSERT_EQ(d.getPoint3s("P").size(), 2u);
    EXPECT_EQ(d.getPoint3s("P")[1], Vec3(4, 5, 6));
    EXPECT_EQ(*d.getPoint3("v"), Vec3(0, 0, 1));
    EXPECT_EQ(d.getNormals("N")[0], Vec3(0, 1, 0));
    EXPECT_EQ(*d.getSpectrum("c", SpectrumUse::Reflectance), RGB(0.1f, 0.2f, 0.3f));
    EXPECT_TRUE(d.getBool("b", false));
    EXPECT_FALSE(d.getBool("q", true));
    EXPECT_EQ(d.getString("s", ""), "x");
    EXPECT_EQ(*d.getTexture("t"), "tex");
    EXPECT_EQ(*d.getSpectrum("k", SpectrumUse::Reflectance), RGB(0.25f));
    EXPECT_EQ(*d.getPoint3("p"), Vec3(1, 1, 1));
    EXPECT_EQ(*d.getSpectrum("old", SpectrumUse::Illuminant), RGB(1, 0, 0));
    EXPECT_EQ(d.getNormals("n3").size(), 1u);
    EXPECT_EQ(d.getFloat("absent", 7), 7.0f);
    d.reportUnused("Shape");
    EXPECT_TRUE(warnings.empty()) << warnings[0];
}

TEST(PbrtParameters, StopsAtTheNextDirective) {
    Source s("\"float a\" 1 WorldBegin");
    EXPECT_EQ(parseParameters(s).size(), 1u);
    EXPECT_EQ(s.next()->text, "WorldBegin");
}

TEST(PbrtParameters, MalformedListsAndTypeErrors) {
    EXPECT_EQ(errorOf(R"("float" 1)"),
              "p.pbrt:1:1: expected a parameter declaration \"type name\", got \"float\"");
    EXPECT_EQ(errorOf(R"("quaternion q" 1)"), "p.pbrt:1:1: unknown parameter type 'quaternion'");
    EXPECT_EQ(errorOf(R"("float f" "abc")"),
              "p.pbrt:1:11: 'f' is a float: expected a number, got \"abc\"");
    EXPECT_EQ(errorOf(R"("float f" [1 x])"),
              "p.pbrt:1:14: 'f' is a float: expected a number, got 'x'");
    EXPECT_EQ(errorOf(R"("integer i" 1.5)"), "p.pbrt:1:13: 'i' is an integer, got '1.5'");
    EXPECT_EQ(errorOf(R"("point3 P" [1 2 3 4])"),
              "p.pbrt:1:1: 'P' is a point3: expected a multiple of 3 numbers, got 4");
    EXPECT_EQ(errorOf(R"("bool b" 1)"),
              "p.pbrt:1:10: 'b' is a bool: expected true or false, got '1'");
    EXPECT_EQ(errorOf(R"("string s" 1)"),
              "p.pbrt:1:12: 's' is a string: expected a quoted string, got '1'");
    EXPECT_EQ(errorOf(R"("float f" [1 2)"), "p.pbrt:1:11: unterminated '[' (no matching ']')");
    EXPECT_EQ(errorOf(R"("float f" 1 "float f" 2)"), "p.pbrt:1:13: parameter 'f' given twice");

    Diagnostics diag(nullptr, false);
    ParameterDictionary d(parse(R"("string radius" "big" "float two" [1 2])"), diag);
    try {
        d.getFloat("radius", 1);
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "p.pbrt:1:1: parameter 'radius' must be float, not string");
    }
    EXPECT_THROW(d.getFloat("two", 0), Error);
}

TEST(PbrtParameters, ReflectanceOutOfRangeIsAnError) {
    Diagnostics diag(nullptr, false);
    ParameterDictionary d(parse(R"("rgb reflectance" [1.5 0 0])"), diag);
    EXPECT_THROW(d.getSpectrum("reflectance", SpectrumUse::Reflectance), Error);
}

TEST(PbrtParameters, SpectraAsPairsNamesAndBlackbody) {
    std::vector<std::string> warnings;
    Diagnostics diag(&warnings, false);
    ParameterDictionary d(parse(R"("spectrum flat" [400 0.3 500 0.3 600 0.3]
                                   "spectrum ramp" [400 0.2 500 0.4 600 0.6]
                                   "spectrum named" "glass-BK7" "blackbody L" 6500)"),
                          diag);
    EXPECT_EQ(*d.getSpectrum("flat", SpectrumUse::Reflectance), RGB(0.3f));
    EXPECT_TRUE(warnings.empty());
    EXPECT_NEAR(d.getSpectrum("ramp", SpectrumUse::Reflectance)->g, 0.4f, 1e-6);
    EXPECT_EQ(warnings.size(), 1u);  // approximated by its mean
    EXPECT_EQ(*d.getSpectrum("named", SpectrumUse::Reflectance), RGB(0.5f));
    EXPECT_EQ(warnings.size(), 2u);
    EXPECT_NE(warnings[1].find("p.pbrt:3:36"), std::string::npos) << warnings[1];
    // A 6500 K blackbody is close to D65 white: the channels within 10% of each other, and
    // luminance 1 (0.2126 R + 0.7152 G + 0.0722 B, the sRGB Y row).
    RGB bb = *d.getSpectrum("L", SpectrumUse::Illuminant);
    EXPECT_NEAR(0.2126f * bb.r + 0.7152f * bb.g + 0.0722f * bb.b, 1.0f, 1e-3);
    EXPECT_NEAR(bb.r / bb.b, 1.0f, 0.1f);
}

TEST(PbrtParameters, BlackbodyColourFollowsTemperature) {
    // Warm light is red-heavy, hot light blue-heavy.
    RGB warm = blackbodyRgb(2700), hot = blackbodyRgb(12000);
    EXPECT_GT(warm.r, warm.g);
    EXPECT_GT(warm.g, warm.b);
    EXPECT_GT(hot.b, hot.r);
}

TEST(PbrtParameters, UnusedParametersAreReportedOrErrorsUnderStrict) {
    std::vector<std::string> warnings;
    Diagnostics diag(&warnings, false);
    ParameterDictionary d(parse(R"("float radius" 1 "float zmax" 2)"), diag);
    d.getFloat("radius", 1);
    d.reportUnused("Shape \"sphere\"");
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0], "p.pbrt:1:18: Shape \"sphere\": parameter \"float zmax\" is ignored");

    Diagnostics strict(&warnings, true);
    ParameterDictionary s(parse(R"("float zmax" 2)"), strict);
    EXPECT_THROW(s.reportUnused("Shape \"sphere\""), Error);
}

}  // namespace
}  // namespace pm::pbrt
