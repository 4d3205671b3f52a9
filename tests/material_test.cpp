#include "scene/material.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/rng.h"
#include "core/sampling.h"

namespace pm {
namespace {

LocalCoefficients randomCoefficients(Rng& rng) {
    LocalCoefficients c;
    for (int ch = 0; ch < 3; ++ch) {
        // d + s + t + g <= 1 per channel: split a random total at three sorted cuts.
        float total = rng.uniform();
        float cut[3] = {rng.uniform(), rng.uniform(), rng.uniform()};
        std::sort(cut, cut + 3);
        c.d[ch] = total * cut[0];
        c.s[ch] = total * (cut[1] - cut[0]);
        c.t[ch] = total * (cut[2] - cut[1]);
        c.g[ch] = total * (1 - cut[2]);
    }
    return c;
}

TEST(Material, RouletteProbabilitiesFollowTheSeed) {
    Rng rng(7, 1);
    for (int i = 0; i < 100; ++i) {
        LocalCoefficients c = randomCoefficients(rng);
        RouletteProbabilities p = Material::roulette(c);
        RGB all = c.d + c.s + c.t + c.g;
        float pr = all.maxComponent();
        float sum = all.sum();
        EXPECT_NEAR(p.survival(), pr, 1e-6f);
        EXPECT_NEAR(p.pd, c.d.sum() / sum * pr, 1e-6f);
        EXPECT_NEAR(p.ps, c.s.sum() / sum * pr, 1e-6f);
        EXPECT_NEAR(p.pt, c.t.sum() / sum * pr, 1e-6f);
        EXPECT_NEAR(p.pg, c.g.sum() / sum * pr, 1e-6f);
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
        RGB sum[4];
        for (int i = 0; i < n; ++i) {
            Scatter e = Material::choose(p, rng.uniform());
            if (e == Scatter::Absorbed) continue;
            sum[static_cast<int>(e)] += Material::survivorScale(c, p, e);
        }
        const RGB* coef[4] = {&c.d, &c.s, &c.t, &c.g};
        const float prob[4] = {p.pd, p.ps, p.pt, p.pg};
        for (int branch = 0; branch < 4; ++branch) {
            for (int ch = 0; ch < 3; ++ch) {
                float expected = (*coef[branch])[ch];
                float mean = sum[branch][ch] / n;
                float sigma =
                    prob[branch] > 0 ? expected * std::sqrt((1 / prob[branch] - 1) / n) : 0.0f;
                EXPECT_NEAR(mean, expected, 5 * sigma + 1e-7f)
                    << "trial " << trial << " branch " << branch << " channel " << ch;
            }
        }
    }
}

Material glossyMaterial(float exponent) {
    Material m;
    m.glossy = RGB(0.5f);
    m.exponent = exponent;
    return m;
}

/// ∫ phongLobe cos θ dω over the hemisphere by the midpoint rule in (cos θ, φ): the lobe albedo
/// per unit g for viewing direction wo (deterministic reference for the sampled estimates).
double lobeAlbedo(const Material& m, Vec3 wo, Vec3 n) {
    const int nu = 2000, nphi = 800;
    double sum = 0;
    for (int i = 0; i < nu; ++i) {
        float c = (static_cast<float>(i) + 0.5f) / nu;  // cos θ; dω = d(cos θ) dφ
        float s = std::sqrt(1 - c * c);
        for (int j = 0; j < nphi; ++j) {
            float phi = 2 * kPi * (static_cast<float>(j) + 0.5f) / nphi;
            Vec3 wi{s * std::cos(phi), s * std::sin(phi), c};
            sum += m.phongLobe(wi, wo, n) * c;
        }
    }
    return sum * (1.0 / nu) * (2 * kPi / nphi);
}

TEST(Material, PhongPdfIntegratesToOneAndSamplesItsMoments) {
    const Vec3 n{0, 0, 1};
    const Vec3 wo = normalize(Vec3{0.6f, 0.1f, 0.8f});
    for (float exponent : {1.0f, 20.0f, 200.0f}) {
        Material m = glossyMaterial(exponent);
        Rng rng(3, static_cast<uint64_t>(exponent));
        const int count = 200000;
        // ∫ pdf dω = E[4π pdf(w)] for uniform w; tolerance 5 sample standard deviations.
        double sum = 0, sum2 = 0;
        for (int i = 0; i < count; ++i) {
            double x =
                4 * kPi * m.phongPdf(sampleUniformSphere(rng.uniform(), rng.uniform()), wo, n);
            sum += x;
            sum2 += x * x;
        }
        double mean = sum / count, sigma = std::sqrt((sum2 / count - mean * mean) / count);
        EXPECT_NEAR(mean, 1.0, 5 * sigma) << "n = " << exponent;

        // Samples: E[cos α] = (n + 1) / (n + 2); Var ≤ E[cos² α] − E² = (n+1)/(n+3) − E²; and
        // f cos θ / pdf is exactly phongWeight.
        Vec3 mirror = reflect(wo, n);
        double cosSum = 0;
        for (int i = 0; i < count; ++i) {
            Vec3 wi = m.samplePhong(wo, n, rng.uniform(), rng.uniform());
            ASSERT_NEAR(length(wi), 1.0f, 1e-4f);
            cosSum += dot(wi, mirror);
            if (dot(wi, n) > 0 && m.phongPdf(wi, wo, n) > 1e-3f) {
                float ratio = m.phongLobe(wi, wo, n) * dot(wi, n) / m.phongPdf(wi, wo, n);
                ASSERT_NEAR(ratio, m.phongWeight(wi, n), 1e-4f * ratio + 1e-6f);
            }
        }
        double e1 = (exponent + 1.0) / (exponent + 2.0), e2 = (exponent + 1.0) / (exponent + 3.0);
        EXPECT_NEAR(cosSum / count, e1, 5 * std::sqrt((e2 - e1 * e1) / count))
            << "n = " << exponent;
    }
}

TEST(Material, GlossyRouletteKeepsMeanPowerAtCoefficientTimesAlbedo) {
    // A photon surviving as glossy carries g / P_g · phongWeight; its mean over roulette and lobe
    // is g · albedo(wo). At normal incidence the lobe albedo is exactly 1; at 60° part of the
    // lobe is below the surface. X ≤ (g / P_g)(n+2)/(n+1): Var ≤ E[X²] ≤ max X · E[X]; 5 σ.
    const Vec3 n{0, 0, 1};
    Material m = glossyMaterial(20.0f);
    m.diffuse = RGB(0.3f, 0.2f, 0.1f);
    m.glossy = RGB(0.2f, 0.4f, 0.3f);
    Rng rng(5, 9);
    const int count = 400000;
    for (Vec3 wo : {Vec3{0, 0, 1}, normalize(Vec3{std::sqrt(3.0f), 0, 1})}) {
        LocalCoefficients c = m.local(wo.z, true);
        RouletteProbabilities p = Material::roulette(c);
        EXPECT_NEAR(p.survival(), 0.6f, 1e-6f);  // max_c(d + g) = 0.2 + 0.4 (green)
        RGB sum;
        for (int i = 0; i < count; ++i) {
            float xi = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
            if (Material::choose(p, xi) != Scatter::Glossy) continue;
            Vec3 wi = m.samplePhong(wo, n, u1, u2);
            sum += Material::survivorScale(c, p, Scatter::Glossy) * m.phongWeight(wi, n);
        }
        const double albedo = lobeAlbedo(m, wo, n);
        if (wo.z == 1) {
            EXPECT_NEAR(albedo, 1.0, 1e-3);  // the quadrature itself
        }
        for (int ch = 0; ch < 3; ++ch) {
            double expected = m.glossy[ch] * albedo;
            double maxX = m.glossy[ch] / p.pg * (22.0 / 21.0);
            double sigma = std::sqrt(maxX * expected / count);
            EXPECT_NEAR(sum[ch] / count, expected, 5 * sigma) << "wo.z " << wo.z << " ch " << ch;
        }
        if (wo.z < 1) {
            EXPECT_LT(albedo, 0.95);  // the grazing-angle loss is real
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
