// Lights (src/scene/light.h): the spot light's smooth falloff (pbrt-v4's smoothstep in cos θ)
// against its power by a numeric integral, and its photons' directions against the falloff by
// χ²; the hard cone as before.
#include "scene/light.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "chi_square.h"
#include "core/frame.h"
#include "core/rng.h"
#include "core/sampling.h"

namespace pm {
namespace {

constexpr float kDeg = kPi / 180;

/// Intensity toward the direction at angle θ from the axis: radiance × d² at distance 1.
double intensity(const Light& spot, float theta) {
    const Vec3 x =
        spot.position() + Frame(spot.direction()).toWorld({std::sin(theta), 0, std::cos(theta)});
    LightSample ls;
    if (!spot.sampleLi(x, 0.5f, 0.5f, ls)) return 0;
    return ls.radiance.g * ls.dist * ls.dist;
}

TEST(SpotLight, SmoothFalloffIntegratesToItsPower) {
    // pbrt-v4's defaults: coneangle 30, conedeltaangle 5; and a wide band.
    for (float delta : {5.0f, 25.0f}) {
        const float power = 3;
        const Light spot = Light::spot({1, 2, 3}, {0, -1, 1}, 30, RGB(power), delta);
        // ∫ I dω = 2π ∫ I(θ) sin θ dθ over [0, 30°], composite Simpson on 3000 intervals (the
        // smoothstep is C¹: the error is far below 1e-6 of Φ).
        const int n = 3000;
        const double h = 30 * kDeg / n;
        double sum = 0;
        for (int i = 0; i <= n; ++i) {
            const double th = i * h;
            const double w = i == 0 || i == n ? 1 : (i % 2 ? 4 : 2);
            sum += w * intensity(spot, float(th)) * std::sin(th);
        }
        EXPECT_NEAR(2 * kPi * sum * h / 3, power, 2e-4 * power) << "conedelta " << delta;
        // Flat inside the inner cone, smoothstep across the band, 0 beyond.
        const double i0 = intensity(spot, 0);
        EXPECT_NEAR(intensity(spot, (30 - delta) * kDeg * 0.99f), i0, 1e-5 * i0);
        const float c = std::cos((30 - delta / 2) * kDeg), c0 = std::cos(30 * kDeg),
                    c1 = std::cos((30 - delta) * kDeg);
        const float t = (c - c0) / (c1 - c0);
        EXPECT_NEAR(intensity(spot, (30 - delta / 2) * kDeg), i0 * t * t * (3 - 2 * t), 1e-4 * i0);
        EXPECT_EQ(intensity(spot, 30.5f * kDeg), 0.0);
    }
}

TEST(SpotLight, PhotonsLeaveInProportionToTheFalloff) {
    const float delta = 12;
    const Light spot = Light::spot({0, 0, 0}, {0, 0, 1}, 30, RGB(1), delta);
    // Bins of cos θ over [cos 30°, 1]; each expects n ∫ I dω / Φ over it.
    const int bins = 40, n = 200000;
    const double lo = std::cos(30 * kDeg);
    std::vector<double> observed(bins, 0), expected(bins, 0);
    Rng rng(13, 14);
    float previous = 2;
    for (int i = 0; i < n; ++i) {
        const EmittedPhoton e = spot.emit(rng.uniform(), rng.uniform(), 0.5f, 0.5f);
        EXPECT_EQ(e.weight, RGB(1.0f));  // equal power
        const double z = e.direction.z;
        ASSERT_GE(z, lo - 1e-6);
        observed[size_t(std::min(bins - 1, int((z - lo) / (1 - lo) * bins)))] += 1;
    }
    for (int b = 0; b < bins; ++b) {
        // 2π ∫ I(c) dc over the bin, midpoint rule on 50 points.
        for (int k = 0; k < 50; ++k) {
            const double c = lo + (1 - lo) * (b + (k + 0.5) / 50) / bins;
            expected[size_t(b)] +=
                n * 2 * kPi * intensity(spot, float(std::acos(c))) * (1 - lo) / bins / 50;
        }
    }
    const test::ChiSquare c = test::chiSquare(observed, expected);
    EXPECT_GT(c.pValue, 1e-3) << "χ² " << c.statistic << " on " << c.dof << " degrees of freedom";
    // The warp is continuous and monotone in u1 (projection maps grid it): cos θ falls as u1
    // grows, from the axis at u1 = 0 to the cone's edge at u1 → 1.
    for (int i = 0; i <= 100; ++i) {
        const float z = spot.emit(std::min(i / 100.0f, 0.99999f), 0.25f, 0.5f, 0.5f).direction.z;
        EXPECT_LE(z, previous + 1e-6f);
        previous = z;
    }
    EXPECT_NEAR(spot.emit(0, 0, 0.5f, 0.5f).direction.z, 1.0f, 1e-6f);
    // (Near the edge the density vanishes as t², so u1 = 1 − 1e-5 stops ~(1e-5)^⅓ of the band
    // short of it.)
    EXPECT_NEAR(previous, std::cos(30 * kDeg), 5e-3f);
}

TEST(SpotLight, HardConeIsUniform) {
    const Light spot = Light::spot({0, 0, 0}, {0, 0, 1}, 20, RGB(2));
    const double expected = 2 / (2 * kPi * (1 - std::cos(20 * kDeg)));
    EXPECT_NEAR(intensity(spot, 0), expected, 1e-5 * expected);
    EXPECT_NEAR(intensity(spot, 19.9f * kDeg), expected, 1e-5 * expected);
    EXPECT_EQ(intensity(spot, 20.1f * kDeg), 0.0);
    // u1 is 1 − cos θ over 1 − cos 20°, as sampleUniformCone.
    const Vec3 d = spot.emit(0.5f, 0.0f, 0.5f, 0.5f).direction;
    EXPECT_NEAR(d.z, 1 - 0.5f * (1 - std::cos(20 * kDeg)), 1e-6f);
}

}  // namespace
}  // namespace pm
