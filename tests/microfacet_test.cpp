// The Trowbridge–Reitz distribution (src/material/microfacet.h): D's normalisation, the
// visible normals' density and its sampler, and the single-scattering albedo table.
#include "material/microfacet.h"

#include <gtest/gtest.h>

#include <cmath>

#include "lobe_checks.h"

namespace pm {
namespace {

/// The visible-normal sampler as a "lobe" for chi2Test: wi is the sampled normal.
struct VisibleNormals {
    TrowbridgeReitz d;
    float pdf(Vec3 wo, Vec3 wm, TransportMode) const {
        return wm.z > 0 && dot(wo, wm) > 0 ? d.visibleD(wo, wm) : 0.0f;
    }
    std::optional<LobeSample> sample(Vec3 wo, float, Vec2 u, TransportMode m) const {
        const Vec3 wm = d.sampleVisibleNormal(wo, u);
        return LobeSample{wm, RGB(1.0f), RGB(0.0f), pdf(wo, wm, m), LobeFlags::Glossy};
    }
};

const TrowbridgeReitz kDistributions[] = {{0.05f, 0.05f}, {0.2f, 0.2f}, {0.6f, 0.6f},
                                          {1.0f, 1.0f},   {0.1f, 0.5f}, {0.8f, 0.2f}};

Vec3 direction(float thetaDegrees, float phiDegrees) {
    const float t = thetaDegrees * kPi / 180, p = phiDegrees * kPi / 180;
    return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

TEST(Microfacet, RoughnessToAlphaAndSmoothness) {
    EXPECT_FLOAT_EQ(TrowbridgeReitz::roughnessToAlpha(0.25f), 0.5f);
    EXPECT_FLOAT_EQ(TrowbridgeReitz::roughnessToAlpha(0.0f), 0.0f);
    EXPECT_TRUE(TrowbridgeReitz(9e-4f, 5e-4f).effectivelySmooth());
    EXPECT_FALSE(TrowbridgeReitz(9e-4f, 1.1e-3f).effectivelySmooth());
}

/// ∫ g(ω) dω over the upper hemisphere in s = sin(θ/2)·√2 (z = 1 − s², dω = 2s ds dφ), whose
/// cells crowd the pole where D peaks: the midpoint rule on n × 400 cells.
template <class G>
double integrateHemisphereAtPole(G&& g, int n) {
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        const double s = (i + 0.5) / n, z = 1 - s * s;
        for (int j = 0; j < 400; ++j)
            sum += g(test::sphereDirection(z, 2 * test::kPiD * (j + 0.5) / 400)) * 2 * s;
    }
    return sum * (1.0 / n) * (2 * test::kPiD / 400);
}

TEST(Microfacet, NormalsCoverTheMacroSurfaceOnce) {
    // ∫ D(ω_m) cos θ_m dω_m = 1 over the hemisphere. The narrowest lobe (α = 0.05) peaks within
    // s ≈ α of the pole: 2000 cells put 100 across it, the rule's error below 10⁻⁴.
    for (const TrowbridgeReitz& d : kDistributions) {
        const double integral =
            integrateHemisphereAtPole([&](Vec3 wm) { return d.D(wm) * wm.z; }, 2000);
        EXPECT_NEAR(integral, 1.0, 1e-3) << d.alphaX() << " " << d.alphaY();
    }
}

TEST(Microfacet, VisibleNormalsIntegrateToOne) {
    // ∫ D_ω(ω_m) dω_m = 1: Λ is the masking that makes the visible projected area cos θ
    // (Heitz 2014 eq. 18), at every angle and azimuth.
    for (const TrowbridgeReitz& d : kDistributions)
        for (float theta : {0.0f, 30.0f, 60.0f, 80.0f, 89.0f}) {
            const Vec3 wo = direction(theta, 35);
            const double integral = integrateHemisphereAtPole(
                [&](Vec3 wm) { return dot(wo, wm) > 0 ? d.visibleD(wo, wm) : 0.0; }, 2000);
            EXPECT_NEAR(integral, 1.0, 2e-3) << d.alphaX() << " " << d.alphaY() << " " << theta;
        }
}

TEST(Microfacet, VisibleNormalSamplerFitsItsDensity) {
    const int tests = 6 * 4;
    for (const TrowbridgeReitz& d : kDistributions)
        for (float theta : {0.0f, 40.0f, 70.0f, 87.0f}) {
            const test::Chi2Result r =
                test::chi2Test(VisibleNormals{d}, direction(theta, 20), TransportMode::Radiance,
                               static_cast<uint64_t>(theta * 1000 + d.alphaX() * 100));
            EXPECT_GT(r.pValue, test::sidakLevel(tests))
                << d.alphaX() << " " << d.alphaY() << " θ " << theta;
            EXPECT_EQ(r.successes, 1.0);
        }
}

TEST(Microfacet, LambdaIsTheIsotropicOneAlongTheAzimuth) {
    // Λ of an anisotropic distribution is the isotropic one of α(φ) = √(α_x² cos²φ +
    // α_y² sin²φ) (Heitz 2014 eq. 87), which at tan θ = √3, α = 0.5 is (√(1 + α² tan²θ) − 1)/2.
    const TrowbridgeReitz d(0.1f, 0.7f);
    for (float phi : {0.0f, 30.0f, 90.0f, 200.0f}) {
        const Vec3 w = direction(60, phi);
        const float c = std::cos(phi * kPi / 180), s = std::sin(phi * kPi / 180);
        const float a = std::sqrt(0.01f * c * c + 0.49f * s * s);
        EXPECT_NEAR(d.lambda(w), TrowbridgeReitz(a, a).lambda(w), 1e-5f);
    }
    EXPECT_NEAR(TrowbridgeReitz(0.5f, 0.5f).lambda(direction(60, 0)),
                (std::sqrt(1 + 0.25f * 3) - 1) / 2, 1e-6f);
}

/// E(ω) by the VNDF estimator on a fine grid (256 × 64 cells, u₁ = 1 − (1 − t)³ as the table):
/// the reference for the table, within 5·10⁻⁵ of 4096 × 256 cells.
double referenceAlbedo(const TrowbridgeReitz& d, Vec3 wo) {
    const int n1 = 256, n2 = 64;
    double sum = 0;
    for (int a = 0; a < n1; ++a) {
        const double t = (a + 0.5) / n1, s = 1 - t;
        for (int b = 0; b < n2; ++b) {
            const Vec3 wm =
                d.sampleVisibleNormal(wo, Vec2(static_cast<float>(1 - s * s * s), (b + 0.5f) / n2));
            const Vec3 wi = reflect(wo, wm);
            if (wi.z > 0) sum += 3 * s * s * d.G(wo, wi) / d.G1(wo);
        }
    }
    return sum / (n1 * n2);
}

TEST(Microfacet, AlbedoTableMatchesTheIntegral) {
    // Between the table's nodes (α and cos θ in steps of 1/31) bilinear interpolation errs by
    // h² |f''| / 8: below 2·10⁻³ where E bends most (small α, grazing angles).
    for (float alpha : {0.07f, 0.23f, 0.5f, 0.81f, 0.97f})
        for (float theta : {3.0f, 33.0f, 57.0f, 71.0f, 83.0f}) {
            const TrowbridgeReitz d(alpha, alpha);
            const Vec3 wo = direction(theta, 0);
            EXPECT_NEAR(d.mirrorAlbedo(wo).albedo, referenceAlbedo(d, wo), 3e-3)
                << "α " << alpha << " θ " << theta;
        }
    // Anisotropic: the isotropic table at the root mean square α, as documented in
    // microfacet.h (its estimate degrades toward grazing along the smoother axis).
    for (float phi : {0.0f, 45.0f, 90.0f}) {
        const TrowbridgeReitz d(0.1f, 0.6f);
        for (float theta : {0.0f, 10.0f, 45.0f}) {
            const Vec3 wo = direction(theta, phi);
            EXPECT_NEAR(d.mirrorAlbedo(wo).albedo, referenceAlbedo(d, wo), 0.02)
                << "θ " << theta << " φ " << phi;
        }
        const Vec3 wo = direction(75, phi);
        EXPECT_NEAR(d.mirrorAlbedo(wo).albedo, referenceAlbedo(d, wo), 0.07) << "θ 75 φ " << phi;
    }
}

TEST(Microfacet, SingleScatteringLoss) {
    // The figures docs/materials.md quotes: what mirror facets (F = 1) keep of the light by
    // single scattering, the rest lost to the multiple scattering the model omits. At normal
    // incidence the facets steeper than 45° reflect below the horizon, a fraction
    // P(tan²θ_m > 1) = α² / (1 + α²) of the visible ones (GGX's slope distribution): E is at
    // most 1 minus that, and below it by the masking of the reflected light.
    for (float alpha : {0.1f, 0.3f, 0.6f, 1.0f}) {
        const TrowbridgeReitz d(alpha, alpha);
        const double e = referenceAlbedo(d, direction(0, 0));
        EXPECT_LE(e, 1 - alpha * alpha / (1 + alpha * alpha) + 1e-4) << alpha;
        EXPECT_GE(e, 0.5 * (1 - alpha * alpha / (1 + alpha * alpha))) << alpha;
    }
    struct Row {
        float alpha, theta, e;
    };
    // referenceAlbedo's values (the table in docs/materials.md), to 10⁻³.
    const Row rows[] = {{0.1f, 0, 0.9883f}, {0.3f, 0, 0.8774f},  {0.6f, 0, 0.5915f},
                        {1.0f, 0, 0.3069f}, {0.3f, 60, 0.8217f}, {1.0f, 60, 0.4507f}};
    for (const Row& r : rows)
        EXPECT_NEAR(referenceAlbedo(TrowbridgeReitz(r.alpha, r.alpha), direction(r.theta, 0)), r.e,
                    1e-3)
            << r.alpha << " " << r.theta;
}

}  // namespace
}  // namespace pm
