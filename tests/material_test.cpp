#include "scene/material.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"

namespace pm {
namespace {

LocalCoefficients randomCoefficients(Rng& rng) {
    LocalCoefficients c;
    for (int ch = 0; ch < 3; ++ch) {
        // d + s + t <= 1 per channel: split a random total into three parts.
        float total = rng.uniform();
        float a = rng.uniform(), b = rng.uniform();
        if (a > b) std::swap(a, b);
        c.d[ch] = total * a;
        c.s[ch] = total * (b - a);
        c.t[ch] = total * (1 - b);
    }
    return c;
}

TEST(Material, RouletteProbabilitiesFollowTheSeed) {
    Rng rng(7, 1);
    for (int i = 0; i < 100; ++i) {
        LocalCoefficients c = randomCoefficients(rng);
        RouletteProbabilities p = Material::roulette(c);
        float pr = std::max({c.d.r + c.s.r + c.t.r, c.d.g + c.s.g + c.t.g,
                             c.d.b + c.s.b + c.t.b});
        float sum = c.d.sum() + c.s.sum() + c.t.sum();
        EXPECT_NEAR(p.survival(), pr, 1e-6f);
        EXPECT_NEAR(p.pd, c.d.sum() / sum * pr, 1e-6f);
        EXPECT_NEAR(p.ps, c.s.sum() / sum * pr, 1e-6f);
        EXPECT_NEAR(p.pt, c.t.sum() / sum * pr, 1e-6f);
    }
}

TEST(Material, MeanSurvivingPowerEqualsCoefficients) {
    // For each branch X = 1{branch} * c / P: E[X] = c, Var[X] = c^2 (1/P - 1). With N draws the
    // mean's standard deviation is sqrt(Var / N); we allow 5 of them.
    Rng rng(11, 2);
    const int n = 400000;
    for (int trial = 0; trial < 5; ++trial) {
        LocalCoefficients c = randomCoefficients(rng);
        RouletteProbabilities p = Material::roulette(c);
        RGB sum[3];
        for (int i = 0; i < n; ++i) {
            Scatter e = Material::choose(p, rng.uniform());
            if (e == Scatter::Absorbed) continue;
            sum[static_cast<int>(e)] += Material::survivorScale(c, p, e);
        }
        const RGB* coef[3] = {&c.d, &c.s, &c.t};
        const float prob[3] = {p.pd, p.ps, p.pt};
        for (int branch = 0; branch < 3; ++branch) {
            for (int ch = 0; ch < 3; ++ch) {
                float expected = (*coef[branch])[ch];
                float mean = sum[branch][ch] / n;
                float sigma = prob[branch] > 0
                                  ? expected * std::sqrt((1 / prob[branch] - 1) / n)
                                  : 0.0f;
                EXPECT_NEAR(mean, expected, 5 * sigma + 1e-7f)
                    << "trial " << trial << " branch " << branch << " channel " << ch;
            }
        }
    }
}

TEST(Material, FresnelMovesReflectanceFromTransmission) {
    Material glass;
    glass.transmission = RGB(1.0f);
    glass.ior = 1.5f;
    // Normal incidence: F = ((n - 1) / (n + 1))^2 = 0.04.
    LocalCoefficients c = glass.local(1.0f, true);
    EXPECT_NEAR(c.s.g, 0.04f, 1e-5f);
    EXPECT_NEAR(c.t.g, 0.96f, 1e-5f);
    // Beyond the critical angle from inside, everything reflects.
    LocalCoefficients tir = glass.local(0.2f, false);
    EXPECT_FLOAT_EQ(tir.s.r, 1.0f);
    EXPECT_FLOAT_EQ(tir.t.r, 0.0f);
}

TEST(Material, RefractionObeysSnell) {
    Vec3 n{0, 0, 1};
    Vec3 wi = normalize(Vec3{1, 0, 1});  // 45 degrees
    Vec3 wt;
    ASSERT_TRUE(refract(wi, n, 1.5f, wt));
    float sinT = std::sqrt(wt.x * wt.x + wt.y * wt.y);
    EXPECT_NEAR(sinT, std::sin(0.78539816f) / 1.5f, 1e-5f);
    EXPECT_LT(wt.z, 0.0f);
    EXPECT_LT(wt.x, 0.0f);
}

}  // namespace
}  // namespace pm
