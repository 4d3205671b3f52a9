// The rough dielectric lobe (src/material/dielectric.h): white furnace against single-scattering
// theory, reciprocity of reflection and (with η²) of transmission, the sampler's fit to its pdf,
// and the photon roulette's mean power.
#include "material/dielectric.h"

#include <gtest/gtest.h>

#include <cmath>

#include "lobe_checks.h"
#include "material/fresnel.h"

namespace pm {
namespace {

Vec3 direction(float thetaDegrees, float phiDegrees) {
    const float t = thetaDegrees * kPi / 180, p = phiDegrees * kPi / 180;
    return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

Vec3 flip(Vec3 w) { return {w.x, w.y, -w.z}; }

DielectricLobe glass(float ax, float ay, float eta) { return {TrowbridgeReitz(ax, ay), eta}; }

/// What single scattering keeps, by the visible-normal route: with ω_m of density D_ωo, the
/// reflected direction carries F G / G1(ω_o) when above the surface, the refracted one
/// (1 − F) G / G1(ω_o) when below (f |cos θ_i| / p of each event, the Jacobians cancelling);
/// the midpoint rule on 512² cells.
double singleScatteringAlbedo(const DielectricLobe& l, Vec3 wo) {
    const TrowbridgeReitz& d = l.distribution;
    const int n = 512;
    double sum = 0;
    for (int b = 0; b < n; ++b)
        for (int a = 0; a < n; ++a) {
            const Vec3 wm = d.sampleVisibleNormal(wo, Vec2((a + 0.5f) / n, (b + 0.5f) / n));
            const float fr = fresnelDielectric(dot(wo, wm), l.eta);
            const Vec3 wr = reflect(wo, wm);
            if (wr.z > 0) sum += fr * d.G(wo, wr) / d.G1(wo);
            Vec3 wt;
            if (fr < 1 && refract(wo, wm, l.eta, wt) && wt.z < 0)
                sum += (1 - fr) * d.G(wo, normalize(wt)) / d.G1(wo);
        }
    return sum / (n * n);
}

TEST(Dielectric, WhiteFurnaceLosesOnlySingleScatteringsShare) {
    // Importance mode (no η² on refraction): ∫ f |cos θ_i| over the sphere by quadrature
    // (quadratureAlbedo, ±10⁻³) equals the single-scattering albedo by the visible-normal route
    // (512² cells, ±10⁻³), and is at most 1.
    for (float eta : {1.5f, 1 / 1.5f})
        for (float alpha : {0.1f, 0.3f, 0.7f})
            for (float theta : {0.0f, 45.0f, 80.0f}) {
                const DielectricLobe lobe = glass(alpha, alpha, eta);
                const Vec3 wo = direction(theta, 0);
                const float a = test::quadratureAlbedo(lobe, wo, TransportMode::Importance).r;
                EXPECT_LE(a, 1.0f + 1e-3f) << eta << " " << alpha << " " << theta;
                EXPECT_NEAR(a, singleScatteringAlbedo(lobe, wo), 2e-3)
                    << "η " << eta << " α " << alpha << " θ " << theta;
            }
}

TEST(Dielectric, RadianceDividesTransmissionByEtaSquared) {
    const DielectricLobe lobe = glass(0.3f, 0.3f, 1.5f);
    const Vec3 wo = direction(30, 0);
    const Vec3 below = direction(160, 170), above = direction(40, 180);
    EXPECT_NEAR(lobe.f(wo, below, TransportMode::Radiance).r,
                lobe.f(wo, below, TransportMode::Importance).r / (1.5f * 1.5f), 1e-6f);
    EXPECT_EQ(lobe.f(wo, above, TransportMode::Radiance),
              lobe.f(wo, above, TransportMode::Importance));
}

TEST(Dielectric, Reciprocity) {
    // Reflection: f(a, b) = f(b, a). Transmission (Veach 5.2): f(ω_o, ω_i) / η_o² =
    // f(ω_i, ω_o) / η_i² in radiance mode, seen from each side (the reverse lobe has 1/η and
    // its directions mirrored through the surface); importance mode is the adjoint,
    // f*(ω_o, ω_i) = f(ω_i, ω_o).
    Rng rng(5, 6);
    const float eta = 1.33f;
    const DielectricLobe out = glass(0.25f, 0.6f, eta), in = glass(0.25f, 0.6f, 1 / eta);
    for (int i = 0; i < 2000; ++i) {
        const Vec3 a = sampleCosineHemisphere(rng.uniform(), rng.uniform());
        const Vec3 b = sampleCosineHemisphere(rng.uniform(), rng.uniform());
        const float r1 = out.f(a, b, TransportMode::Radiance).r;
        EXPECT_NEAR(r1, out.f(b, a, TransportMode::Radiance).r, 1e-4f * r1 + 1e-7f);
        const Vec3 bt = flip(b);  // below: transmission
        const float t1 = out.f(a, bt, TransportMode::Radiance).r;
        const float t2 = in.f(flip(bt), flip(a), TransportMode::Radiance).r;
        EXPECT_NEAR(t1, t2 / (eta * eta), 2e-3f * t1 + 1e-6f);
        EXPECT_NEAR(out.f(a, bt, TransportMode::Importance).r, t2, 2e-3f * t2 + 1e-6f);
    }
}

TEST(Dielectric, SamplerFitsItsPdf) {
    // Entering (η = 1.5) and leaving (η = 1/1.5, with total internal reflection beyond 42°).
    // From α = 0.1: the refracted lobe is narrower than the reflected one by (η − 1)/η, and at
    // α = 0.05 it would be narrower than the histogram's resolution of its pdf.
    const float alphas[][2] = {{0.1f, 0.1f}, {0.3f, 0.3f}, {0.8f, 0.8f}, {0.1f, 0.4f}};
    const float etas[] = {1.5f, 1 / 1.5f};
    const float thetas[] = {0.0f, 50.0f, 80.0f};
    const int tests = 4 * 2 * 3;
    for (const auto& a : alphas)
        for (float eta : etas)
            for (float theta : thetas) {
                const test::Chi2Result r = test::chi2Test(
                    glass(a[0], a[1], eta), direction(theta, 30), TransportMode::Radiance,
                    static_cast<uint64_t>(theta + 100 * a[0] + 1000 * a[1] + 7 * eta));
                EXPECT_GT(r.pValue, test::sidakLevel(tests))
                    << a[0] << " " << a[1] << " η " << eta << " θ " << theta;
                const double sigma = std::sqrt(r.successes * (1 - r.successes) / 200000);
                EXPECT_NEAR(r.pdfIntegral, r.successes, 5 * sigma + 2e-3);
            }
}

TEST(Dielectric, SampleWeightIsFCosOverPdf) {
    Rng rng(2, 8);
    for (TransportMode mode : {TransportMode::Radiance, TransportMode::Importance}) {
        const DielectricLobe lobe = glass(0.35f, 0.2f, 1.45f);
        const Vec3 wo = direction(55, 10);
        int reflected = 0, transmitted = 0;
        for (int i = 0; i < 4000; ++i) {
            auto s = lobe.sample(wo, rng.uniform(), Vec2(rng.uniform(), rng.uniform()), mode);
            if (!s) continue;
            (s->wi.z > 0 ? reflected : transmitted)++;
            EXPECT_EQ(isTransmission(s->flags), s->wi.z < 0);
            const RGB f = lobe.f(wo, s->wi, mode);
            EXPECT_NEAR(s->pdf, lobe.pdf(wo, s->wi, mode), 1e-3f * s->pdf);
            EXPECT_NEAR(s->weight.r, f.r * std::abs(s->wi.z) / s->pdf, 1e-3f * s->weight.r);
        }
        EXPECT_GT(reflected, 100);
        EXPECT_GT(transmitted, 2000);
    }
}

TEST(Dielectric, AlbedoEstimateIsCloseToTheTruth) {
    // The table of E_R and E_T against quadrature, at nodes and between them, as dielectric.h
    // states: the photons' (importance) albedo within 3%; radiance mode's, whose E_T is scaled
    // by 1/η² (2.25 for light leaving glass), within 10%, the worst just past the critical
    // angle of light leaving (41.8° here), where E_T falls steeply between the table's nodes.
    struct Case {
        TransportMode mode;
        float tolerance;
    };
    for (const Case c :
         {Case{TransportMode::Importance, 0.03f}, Case{TransportMode::Radiance, 0.1f}})
        for (float eta : {1.5f, 1 / 1.5f})
            for (float alpha : {0.1f, 0.4f, 0.8f})
                for (float theta : {0.0f, 45.0f, 80.0f}) {
                    const DielectricLobe lobe = glass(alpha, alpha, eta);
                    const Vec3 wo = direction(theta, 0);
                    const float truth = test::quadratureAlbedo(lobe, wo, c.mode).r;
                    EXPECT_NEAR(lobe.albedo(wo, c.mode).r / truth, 1.0f, c.tolerance)
                        << "η " << eta << " α " << alpha << " θ " << theta;
                }
}

TEST(Dielectric, PhotonRouletteKeepsTheTrueAlbedo) {
    for (float eta : {1.5f, 1 / 1.5f})
        for (float theta : {0.0f, 50.0f, 80.0f}) {
            const DielectricLobe lobe = glass(0.3f, 0.2f, eta);
            const Vec3 wo = direction(theta, 25);
            const RGB truth = test::quadratureAlbedo(lobe, wo, TransportMode::Importance);
            const test::RouletteMean m =
                test::rouletteMean(lobe, wo, static_cast<uint64_t>(eta * 10 + theta));
            EXPECT_NEAR(m.mean.r, truth.r, 5 * m.sigma.r + 3e-3f) << "η " << eta << " θ " << theta;
        }
}

}  // namespace
}  // namespace pm
