// The disc coverage of radius-limited estimates (photon/disc_coverage.h): the fraction of an
// estimate's disc a surface covers, and the estimate it corrects at a thin object.
#include "photon/disc_coverage.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "io/scene_json.h"
#include "scene/scene.h"

namespace pm {
namespace {

constexpr double kPi = std::numbers::pi;

/// A strip of width `width` along x (centred on y = 0) in the plane z = 0, and a floor far
/// below it that no probe reaches.
Scene stripScene(float width) {
    const std::string w = std::to_string(width), h = std::to_string(width / 2);
    return Scene(parseScene(R"({"camera": {"position": [0, 0, 1], "look_at": [0, 0, 0]},
      "materials": {"grey": {"diffuse": [0.5, 0.5, 0.5]}},
      "shapes": [{"type": "quad", "corner": [-5, -)" +
                                h + R"(, 0], "edge1": [10, 0, 0],
                  "edge2": [0, )" +
                                w + R"(, 0], "material": "grey"},
                 {"type": "quad", "corner": [-5, -5, -3], "edge1": [10, 0, 0],
                  "edge2": [0, 10, 0], "material": "grey"}],
      "lights": [{"type": "point", "position": [0, 0, 2], "power": [1, 1, 1]}]})",
                            "strip", ".", nullptr));
}

/// The share of a unit disc within |y| < d of its diameter.
double stripFraction(double d) { return 2 / kPi * (std::asin(d) + d * std::sqrt(1 - d * d)); }

TEST(DiscCoverage, APlaneCoversTheDiscAndAnEdgeAboutHalfOfIt) {
    const Scene wide = stripScene(8.0f);
    Rng rng(1, 2);
    for (int i = 0; i < 100; ++i)
        EXPECT_EQ(discCoverage(wide, {0, 0, 0}, {0, 0, 1}, 0.1f, 0.02f, rng), 1.0f);
    // An edge through the centre: each probe of a stratum it cuts falls on either side, so the
    // mean over many draws is 1/2 (σ of one draw below sqrt(36 / 4) / 36 = 0.083, of the mean
    // of 1000 below 0.0027: the tolerance is 4σ).
    double sum = 0;
    for (int i = 0; i < 1000; ++i)
        sum += discCoverage(wide, {0, 4, 0}, {0, 0, 1}, 0.1f, 0.02f, rng);
    EXPECT_NEAR(sum / 1000, 0.5, 0.011);
    // A surface facing another way is not counted, nor one beyond the probes' reach (as
    // photons there lie beyond the estimate's plane distance): at least the one probe's share.
    EXPECT_EQ(discCoverage(wide, {0, 0, -2.99f}, {0, 1, 0}, 0.1f, 0.02f, rng), 1.0f / 36);
    EXPECT_EQ(discCoverage(wide, {0, 0, 1}, {0, 0, 1}, 0.1f, 0.02f, rng), 1.0f / 36);
}

TEST(DiscCoverage, AThinStripCoversItsShareOfTheDisc) {
    // One probe uniform in each equal-area stratum: the mean fraction is the strip's share of
    // the disc. Each probe is a Bernoulli trial, so one estimate's σ is at most
    // sqrt(36 · 1/4) / 36 = 0.083 and the mean of 1000 at most 0.0027: the tolerance is 4σ.
    Rng rng(2, 2);
    for (float width : {0.02f, 0.05f, 0.1f}) {
        const Scene strip = stripScene(width);
        double sum = 0;
        const int draws = 1000;
        for (int i = 0; i < draws; ++i)
            sum += discCoverage(strip, {0, 0, 0}, {0, 0, 1}, 0.1f, 0.02f, rng);
        EXPECT_NEAR(sum / draws, stripFraction(width / 2 / 0.1), 0.011) << "width " << width;
    }
}

TEST(DiscCoverage, TheCoveredEstimateOfAThinStripIsItsIrradiance) {
    // Photons of total flux Φ spread uniformly over the strip [−5, 5] × [−w/2, w/2] (E = Φ /
    // (10 w)): about 80 within R = 0.1 of a point on it, so every estimate of k = 200 is
    // radius-limited. Eq. 7 divides by the whole disc: E times the strip's share of it (0.32
    // for w = 0.05); divided by the coverage it is E. The 400 points along the strip count
    // nearly all of its 4000 photons about equally often (a fixed number, not Poisson), so the
    // means' noise is well below 1%. 1/c of the coverage estimate is biased up (Jensen's
    // inequality) by about Var/c², measured +0.8% here (16 probes gave +11%); the tolerance is
    // 3%.
    const float w = 0.05f;
    const Scene strip = stripScene(w);
    Rng rng(3, 1);
    PhotonMap map;
    const int n = 4000;
    const float flux = 10.0f;
    for (int i = 0; i < n; ++i)
        map.push_back(Photon({-5 + 10 * rng.uniform(), w * (rng.uniform() - 0.5f), 0}, {0, 0, 1},
                             RGB(flux / n), {0, 0, 1}));
    map.build();
    EstimateOptions options;
    options.photonCount = 200;
    options.maxRadius = 0.1f;
    options.maxPlaneDistance = 0.02f;
    EstimateScratch scratch;
    auto one = [](Vec3) { return RGB(1.0f); };
    double plain = 0, covered = 0;
    const int points = 400;
    for (int i = 0; i < points; ++i) {
        const Vec3 x{-4.9f + 9.8f * (i + 0.5f) / points, 0, 0};
        plain += estimateRadiance(map, x, {0, 0, 1}, options, scratch, one).g;
        options.discCoverage = true;
        covered += coveredEstimate(strip, map, x, {0, 0, 1}, options, scratch, one, false, rng).g;
        options.discCoverage = false;
    }
    const double E = flux / (10 * w);
    EXPECT_NEAR(plain / points / E, stripFraction(w / 2 / 0.1), 0.05);
    EXPECT_NEAR(covered / points / E, 1.0, 0.03);
}

}  // namespace
}  // namespace pm
