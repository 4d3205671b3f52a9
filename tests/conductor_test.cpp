// The conductor lobe (src/material/conductor.h) and the complex Fresnel equations
// (src/material/fresnel.h): closed forms, white furnace, reciprocity, the sampler's fit to its
// pdf, and the photon roulette's mean power.
#include "material/conductor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "lobe_checks.h"
#include "material/fresnel.h"

namespace pm {
namespace {

Vec3 direction(float thetaDegrees, float phiDegrees) {
    const float t = thetaDegrees * kPi / 180, p = phiDegrees * kPi / 180;
    return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

// Copper as veach-mis gives it (Tungsten's RGB table).
const RGB kCuEta{0.200438f, 0.924033f, 1.102212f};
const RGB kCuK{3.912949f, 2.452848f, 2.142188f};

ConductorLobe copper(float ax, float ay) { return {TrowbridgeReitz(ax, ay), kCuEta, kCuK}; }

TEST(Fresnel, ComplexIndexClosedForms) {
    // Normal incidence: ((η − 1)² + k²) / ((η + 1)² + k²).
    for (float eta : {0.2f, 1.0f, 1.7f})
        for (float k : {0.0f, 0.5f, 3.9f}) {
            const float expected =
                ((eta - 1) * (eta - 1) + k * k) / ((eta + 1) * (eta + 1) + k * k);
            EXPECT_NEAR(fresnelComplex(1, eta, k), expected, 1e-6f);
        }
    // k = 0 is a dielectric; grazing incidence reflects everything.
    for (float c : {0.05f, 0.3f, 0.7f, 1.0f})
        EXPECT_NEAR(fresnelComplex(c, 1.5f, 0), fresnelDielectric(c, 1.5f), 1e-6f);
    EXPECT_NEAR(fresnelComplex(0, 0.2f, 3.9f), 1.0f, 1e-6f);
    // pbrt-v4's `reflectance`: η = 1 and this k reflect r at normal incidence.
    for (float r : {0.0f, 0.04f, 0.5f, 0.95f})
        EXPECT_NEAR(fresnelComplex(1, 1, conductorKFromReflectance(r)), r, 1e-5f);
    EXPECT_NEAR(fresnelComplex(1, 1, conductorKFromReflectance(1)), 0.9999f, 1e-5f);
}

// The real-arithmetic form against the definition in complex numbers (pbrt-v4's FrComplex),
// computed in double: r = ½ (|r_∥|² + |r_⊥|²), cos θ_t = √(1 − sin²θ_i / n²), n = η + i k. Over
// angles, metals, dielectrics (k = 0, both sides of η = 1, beyond the critical angle too) and
// pbrt's `reflectance` conductors. Float rounding: the largest error here is 2e-7 (the
// std::complex<float> form it replaced: 3.2e-7).
TEST(Fresnel, ComplexIndexMatchesItsDefinition) {
    using C = std::complex<double>;
    EXPECT_EQ(fresnelComplex(0, 1, 0), 0.0f);  // no interface: the definition's 0 / 0
    for (double cosI = 0; cosI <= 1.0; cosI += 1.0 / 64)
        for (float eta : {0.2f, 0.67f, 1.0f, 1.5f, 2.4f})
            for (float k : {0.0f, 0.01f, 0.5f, 2.45f, 3.9f, 12.0f}) {
                if (cosI == 0 && eta == 1 && k == 0) continue;
                const C n(eta, k);
                const C cosT = std::sqrt(1.0 - (1.0 - cosI * cosI) / (n * n));
                const double expected = 0.5 * (std::norm((n * cosI - cosT) / (n * cosI + cosT)) +
                                               std::norm((cosI - n * cosT) / (cosI + n * cosT)));
                EXPECT_NEAR(fresnelComplex(static_cast<float>(cosI), eta, k), expected, 5e-7)
                    << "cos " << cosI << " eta " << eta << " k " << k;
            }
}

TEST(Conductor, SmoothIsAMirrorOfFresnelWeight) {
    const ConductorLobe lobe = copper(5e-4f, 5e-4f);
    EXPECT_TRUE(isSpecular(lobe.flags()));
    const Vec3 wo = direction(50, 10);
    const RGB f = fresnelConductor(wo.z, kCuEta, kCuK);
    auto s = lobe.sample(wo, 0.3f, Vec2(0.2f, 0.7f), TransportMode::Radiance);
    ASSERT_TRUE(s);
    EXPECT_NEAR(s->wi.x, -wo.x, 1e-6f);
    EXPECT_NEAR(s->wi.z, wo.z, 1e-6f);
    EXPECT_EQ(s->weight, f);
    EXPECT_EQ(lobe.albedo(wo, TransportMode::Importance), f);
    const SpecularBranches b = lobe.branches(wo, TransportMode::Radiance);
    ASSERT_EQ(b.count, 1);
    EXPECT_EQ(b.branch[0].weight, f);
    EXPECT_EQ(lobe.f(wo, s->wi, TransportMode::Radiance), RGB(0.0f));
}

TEST(Conductor, WhiteFurnaceLosesOnlySingleScatteringsShare) {
    // F = 1 (η = 1, k = 10⁴: F ≥ 1 − 4·10⁻⁸): ∫ f cos θ_i dω_i is the distribution's
    // single-scattering albedo E(ω_o), computed here by quadrature of f over the sphere
    // (quadratureAlbedo, ±10⁻³) and compared with the table of the visible-normal integral of
    // E (±3·10⁻³, microfacet_test.cpp): two routes, one figure. It is at most 1 at every
    // angle, and below it by exactly what the model loses (docs/materials.md).
    for (float alpha : {0.1f, 0.3f, 1.0f})
        for (float theta : {0.0f, 60.0f, 85.0f}) {
            const ConductorLobe lobe{TrowbridgeReitz(alpha, alpha), RGB(1.0f), RGB(1e4f)};
            const Vec3 wo = direction(theta, 0);
            const float a = test::quadratureAlbedo(lobe, wo, TransportMode::Radiance).r;
            EXPECT_LE(a, 1.0f + 1e-3f) << alpha << " " << theta;
            const float e = lobe.distribution.mirrorAlbedo(wo).albedo;  // table, ±0.003
            EXPECT_NEAR(a, e, 5e-3f) << "α " << alpha << " θ " << theta;
        }
}

TEST(Conductor, ReciprocalAndZeroBelow) {
    Rng rng(3, 4);
    const ConductorLobe lobe = copper(0.15f, 0.45f);
    for (int i = 0; i < 1000; ++i) {
        const Vec3 a = sampleCosineHemisphere(rng.uniform(), rng.uniform());
        const Vec3 b = sampleCosineHemisphere(rng.uniform(), rng.uniform());
        const RGB fab = lobe.f(a, b, TransportMode::Radiance);
        const RGB fba = lobe.f(b, a, TransportMode::Importance);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(fab[c], fba[c], 1e-4f * fab[c] + 1e-7f);
        EXPECT_EQ(lobe.f(a, Vec3(b.x, b.y, -b.z), TransportMode::Radiance), RGB(0.0f));
    }
}

TEST(Conductor, SamplerFitsItsPdf) {
    // χ² at several roughnesses (isotropic and not) and angles; ∫ pdf = the fraction of
    // samples that stay above the surface (binomial, 5σ of 200000 draws).
    const float alphas[][2] = {{0.05f, 0.05f}, {0.3f, 0.3f}, {0.9f, 0.9f}, {0.1f, 0.5f}};
    const float thetas[] = {0.0f, 45.0f, 80.0f};
    const int tests = 4 * 3;
    for (const auto& a : alphas)
        for (float theta : thetas) {
            const test::Chi2Result r =
                test::chi2Test(copper(a[0], a[1]), direction(theta, 30), TransportMode::Radiance,
                               static_cast<uint64_t>(theta + 100 * a[0] + 1000 * a[1]));
            EXPECT_GT(r.pValue, test::sidakLevel(tests)) << a[0] << " " << a[1] << " " << theta;
            const double sigma = std::sqrt(r.successes * (1 - r.successes) / 200000);
            EXPECT_NEAR(r.pdfIntegral, r.successes, 5 * sigma + 2e-3);
            EXPECT_LE(r.pdfIntegral, 1 + 2e-3);
        }
}

TEST(Conductor, SampleWeightIsFCosOverPdf) {
    Rng rng(9, 1);
    const ConductorLobe lobe = copper(0.4f, 0.2f);
    const Vec3 wo = direction(35, 70);
    for (int i = 0; i < 2000; ++i) {
        auto s = lobe.sample(wo, rng.uniform(), Vec2(rng.uniform(), rng.uniform()),
                             TransportMode::Radiance);
        if (!s) continue;
        EXPECT_NEAR(s->pdf, lobe.pdf(wo, s->wi, TransportMode::Radiance), 1e-3f * s->pdf);
        const RGB f = lobe.f(wo, s->wi, TransportMode::Radiance);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(s->weight[c], f[c] * s->wi.z / s->pdf, 1e-3f * s->weight[c]);
    }
}

TEST(Conductor, AlbedoEstimateIsCloseToTheTruth) {
    // E(ω_o) F(c̄) against quadrature: the Fresnel factor at the facets' mean cosine stands for
    // its mean over them, within 6% for copper up to α = 1 and 80° (the worst: blue at 80°,
    // 4.5% low), as conductor.h states.
    for (float alpha : {0.1f, 0.4f, 1.0f})
        for (float theta : {0.0f, 45.0f, 80.0f}) {
            const ConductorLobe lobe = copper(alpha, alpha);
            const Vec3 wo = direction(theta, 0);
            const RGB truth = test::quadratureAlbedo(lobe, wo, TransportMode::Radiance);
            const RGB estimate = lobe.albedo(wo, TransportMode::Radiance);
            for (int c = 0; c < 3; ++c) {
                EXPECT_LE(truth[c], 1.0f);
                EXPECT_NEAR(estimate[c] / truth[c], 1.0f, 0.06f)
                    << "α " << alpha << " θ " << theta << " channel " << c;
            }
        }
}

TEST(Conductor, PhotonRouletteKeepsTheTrueAlbedo) {
    // E[power after the bounce] = the lobe's albedo toward ω_o, whatever the estimate the
    // roulette steers by: 5 standard deviations of the mean of 400000 photons.
    for (float alpha : {0.1f, 0.5f})
        for (float theta : {0.0f, 50.0f, 80.0f}) {
            const ConductorLobe lobe = copper(alpha, 0.7f * alpha);
            const Vec3 wo = direction(theta, 25);
            const RGB truth = test::quadratureAlbedo(lobe, wo, TransportMode::Importance);
            const test::RouletteMean m =
                test::rouletteMean(lobe, wo, static_cast<uint64_t>(alpha * 10 + theta));
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(m.mean[c], truth[c], 5 * m.sigma[c] + 2e-3f)
                    << "α " << alpha << " θ " << theta << " channel " << c;
        }
}

}  // namespace
}  // namespace pm
