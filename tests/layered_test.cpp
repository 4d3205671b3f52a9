// pbrt-v4's layered BSDF (src/material/layered.h): its estimate of f against a brute-force
// simulation of light in the slab, the white furnace, its sampler's weights against f (a χ²
// test), the photon roulette's mean, reciprocity, and the albedo estimate.
#include "material/layered.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "core/sampling.h"
#include "lobe_checks.h"
#include "material/bsdf.h"
#include "material/fresnel.h"
#include "medium/phase_function.h"

namespace pm {
namespace {

Vec3 direction(float thetaDeg, float phiDeg = 0) {
    const float t = thetaDeg * kPi / 180, p = phiDeg * kPi / 180;
    return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

struct Setting {
    float alpha, albedo, thickness, g, reflectance;
};

CoatedDiffuseLobe coated(const Setting& s, int maxDepth = 10, int nSamples = 1) {
    return CoatedDiffuseLobe{CoatInterface{TrowbridgeReitz(s.alpha, s.alpha), 1.5f},
                             LambertianLobe{RGB(s.reflectance)},
                             CoatSlab{s.thickness, RGB(s.albedo), s.g, maxDepth, nSamples}};
}

/// Bins of exit directions: kMu bands of equal cosine-weighted measure (μ² uniform) × kPhi
/// bands of |φ| in [0, π] (f is symmetric about the plane of incidence, φ = 0).
constexpr int kMu = 6, kPhi = 4, kBins = kMu * kPhi;
int binOf(Vec3 d) {
    const int i = std::min(kMu - 1, static_cast<int>(d.z * d.z * kMu));
    const float phi = std::abs(std::atan2(d.y, d.x));
    const int j = std::min(kPhi - 1, static_cast<int>(phi / kPi * kPhi));
    return i * kPhi + j;
}
/// Each bin's cosine-weighted solid angle ∫ cos θ dω: (1/kMu)/2 in μ², π/kPhi in φ, both sides.
constexpr double kBinMeasure = 0.5 / kMu * (kPi / kPhi) * 2;

struct Estimate {
    std::vector<double> mean, variance;  // of the estimate (variance of the mean)
};

/// ∫_bin f(ω_o, ω) cos θ dω per bin by Monte Carlo: `m` directions uniform in each bin's
/// (μ², ±φ), the lobe's estimate of f at each; the variance of the mean from the samples.
template <class L>
Estimate binIntegrals(const L& lobe, Vec3 wo, int m, uint64_t seed) {
    Estimate e{std::vector<double>(kBins), std::vector<double>(kBins)};
    Rng rng(seed, 3);
    for (int i = 0; i < kMu; ++i)
        for (int j = 0; j < kPhi; ++j) {
            double sum = 0, sum2 = 0;
            for (int n = 0; n < m; ++n) {
                const float s = (static_cast<float>(i) + rng.uniform()) / kMu;
                float phi = (static_cast<float>(j) + rng.uniform()) * kPi / kPhi;
                if (rng.uniform() < 0.5f) phi = -phi;
                const float sinTheta = std::sqrt(1 - s);
                const Vec3 d{sinTheta * std::cos(phi), sinTheta * std::sin(phi), std::sqrt(s)};
                const double x = lobe.f(wo, d, TransportMode::Importance).r * kBinMeasure;
                sum += x;
                sum2 += x * x;
            }
            const double mean = sum / m;
            e.mean[static_cast<size_t>(i * kPhi + j)] = mean;
            e.variance[static_cast<size_t>(i * kPhi + j)] =
                std::max(0.0, sum2 / m - mean * mean) / m;
        }
    return e;
}

/// A brute-force simulation of the slab, independent of the lobe's estimators: `n` photons
/// arriving from `from`, each refracted into the slab by the coat (photons the coat reflects
/// are the coat's reflection lobe's, not counted), flying free paths of unit extinction,
/// scattered by HG with the albedo as a weight, reflected by the Lambertian base with its
/// reflectance as a weight, and reflected or refracted by the coat from below until they
/// leave; no limit on the number of events (the lobe is run with a large maxDepth). The
/// weights that leave through each bin estimate ∫_bin f(from, ω) cos θ dω (importance).
Estimate bruteForce(const Setting& s, Vec3 from, int n, uint64_t seed) {
    const CoatInterface top{TrowbridgeReitz(s.alpha, s.alpha), 1.5f};
    const HenyeyGreenstein phase(s.g);
    std::vector<double> sum(kBins), sum2(kBins);
    Rng rng(seed, 9);
    const TransportMode mode = TransportMode::Importance;
    for (int p = 0; p < n; ++p) {
        std::optional<LobeSample> e =
            top.sample(from, rng.uniform(), Vec2(rng.uniform(), rng.uniform()), mode,
                       LobeFlags::Reflection | LobeFlags::Transmission);
        if (!e || e->wi.z >= 0) continue;
        double weight = e->weight.r;
        Vec3 w = e->wi;  // the direction the photon travels
        float z = s.thickness;
        for (int event = 0; event < 100000 && weight > 0; ++event) {
            const float flight = -std::log1p(-rng.uniform());
            const float zp = z + flight * w.z;
            if (s.albedo > 0 && zp > 0 && zp < s.thickness) {
                weight *= s.albedo;
                w = phase.sample(-w, rng.uniform(), rng.uniform()).wi;
                z = zp;
                continue;
            }
            if (s.albedo == 0) weight *= std::exp(-s.thickness / std::abs(w.z));
            if (w.z < 0) {  // the base
                z = 0;
                weight *= s.reflectance;
                w = sampleCosineHemisphere(rng.uniform(), rng.uniform());
                continue;
            }
            z = s.thickness;  // the coat from below
            e = top.sample(-w, rng.uniform(), Vec2(rng.uniform(), rng.uniform()), mode,
                           LobeFlags::Reflection | LobeFlags::Transmission);
            if (!e) break;
            weight *= e->weight.r;
            w = e->wi;
            if (w.z > 0) {
                const size_t b = static_cast<size_t>(binOf(w));
                sum[b] += weight;
                sum2[b] += weight * weight;
                break;
            }
        }
    }
    Estimate r{std::vector<double>(kBins), std::vector<double>(kBins)};
    for (size_t b = 0; b < kBins; ++b) {
        r.mean[b] = sum[b] / n;
        r.variance[b] = std::max(0.0, sum2[b] / n - r.mean[b] * r.mean[b]) / n;
    }
    return r;
}

const Setting kSettings[] = {
    {0.3f, 0.0f, 0.01f, 0.0f, 0.8f},  // pbrt-v4's default slab under a rough coat
    {0.0f, 0.8f, 0.5f, 0.5f, 0.5f},   // a smooth coat over a thick forward-scattering slab
    {0.5f, 0.9f, 0.2f, -0.3f, 0.3f},  // rough, backward-scattering
};

TEST(Layered, CoatedDiffuseAgreesWithABruteForceSimulationOfTheSlab) {
    // Per bin and setting, the lobe's f (24 bins × 256 directions, 8 walks each) against 200000
    // simulated photons: within 4.5 standard deviations of the difference (both variances
    // estimated from their samples; 72 comparisons, so a family error below 10⁻³).
    for (const Setting& s : kSettings) {
        const Vec3 from = direction(40, 0);
        const Estimate lobe = binIntegrals(coated(s, 400, 8), from, 256, 11);
        const Estimate brute = bruteForce(s, from, 200000, 12);
        double total = 0;
        for (size_t b = 0; b < kBins; ++b) {
            const double sigma = std::sqrt(lobe.variance[b] + brute.variance[b]);
            EXPECT_NEAR(lobe.mean[b], brute.mean[b], 4.5 * sigma)
                << "α " << s.alpha << " albedo " << s.albedo << " bin " << b;
            total += brute.mean[b];
        }
        EXPECT_GT(total, 0.05) << "the slab reflects something";
    }
}

/// ∫ f cos dω by cosine-weighted Monte Carlo: π × the mean of f, with its standard deviation.
template <class L>
std::pair<RGB, RGB> monteCarloAlbedo(const L& lobe, Vec3 wo, int m, uint64_t seed) {
    Rng rng(seed, 4);
    double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
    for (int n = 0; n < m; ++n) {
        const Vec3 d = sampleCosineHemisphere(rng.uniform(), rng.uniform());
        const RGB x = lobe.f(wo, d, TransportMode::Importance) * kPi;
        for (int c = 0; c < 3; ++c) {
            sum[c] += x[c];
            sum2[c] += double(x[c]) * x[c];
        }
    }
    RGB mean, sigma;
    for (int c = 0; c < 3; ++c) {
        const double mu = sum[c] / m;
        mean[c] = static_cast<float>(mu);
        sigma[c] = static_cast<float>(std::sqrt(std::max(0.0, sum2[c] / m - mu * mu) / m));
    }
    return {mean, sigma};
}

TEST(Layered, WhiteFurnaceLosesOnlyTheCoatsSingleScatteringShare) {
    // Base of reflectance 1, a clear slab of no thickness, walks long enough (maxDepth 400): the
    // light that enters leaves cosine-distributed from the base every time, so of what crosses
    // the coat inward, E_T(ω_o), the share E / (1 − C) leaves, with E = ∫ 2μ E_T↑(μ) dμ and
    // C = ∫ 2μ E_R↑(μ) dμ the coat's transmission and reflection of light from inside (their
    // quadrature over the coat's own f). Nothing else is lost: a smooth coat conserves energy
    // (E + C = 1), a rough one loses what single scattering loses at each crossing. 5σ of the
    // Monte Carlo mean of 20000 estimates of f, + 2·10⁻³ for the quadrature of E and C (32 cells
    // in μ², the coat's albedo on 400 × 90).
    for (float alpha : {0.0f, 0.3f})
        for (float theta : {0.0f, 60.0f}) {
            const Setting s{alpha, 0.0f, 0.0f, 0.0f, 1.0f};
            const CoatedDiffuseLobe lobe = coated(s, 400, 1);
            const Vec3 wo = direction(theta);
            const auto [a, sigma] = monteCarloAlbedo(lobe, wo, 20000, 21);
            // The coat's own albedos, by quadrature of its f (exact for the smooth coat).
            auto coatAlbedo = [&](Vec3 w, bool inside, LobeFlags events) -> double {
                const float eta = inside ? 1 / 1.5f : 1.5f;
                if (alpha == 0) {
                    const float fr = fresnelDielectric(w.z, eta);
                    return events == LobeFlags::Reflection ? fr : 1 - fr;
                }
                const DielectricLobe d{TrowbridgeReitz(alpha, alpha), eta, RGB(1.0f), events};
                return test::quadratureAlbedo(d, w, TransportMode::Importance, 400, 90).r;
            };
            double e = 0, c = 0;
            constexpr int kCells = 32;
            for (int i = 0; i < kCells; ++i) {
                const double mu = std::sqrt((i + 0.5) / kCells);
                const Vec3 w{static_cast<float>(std::sqrt(1 - mu * mu)), 0.0f,
                             static_cast<float>(mu)};
                e += coatAlbedo(w, true, LobeFlags::Transmission) / kCells;
                c += coatAlbedo(w, true, LobeFlags::Reflection) / kCells;
            }
            const double entering = coatAlbedo(wo, false, LobeFlags::Transmission);
            const double reflected = coatAlbedo(wo, false, LobeFlags::Reflection);
            const double expected = entering * e / (1 - c);
            EXPECT_NEAR(a.r, expected, 5 * sigma.r + 2e-3) << "α " << alpha << " θ " << theta;
            EXPECT_LE(a.r + reflected, 1 + 5 * sigma.r) << "α " << alpha << " θ " << theta;
            if (alpha == 0) {
                EXPECT_NEAR(a.r + reflected, 1, 5 * sigma.r + 2e-3) << "θ " << theta;
            }
        }
}

TEST(Layered, AlbedoAtMostOneAtEveryAngle) {
    // pbrt-v4's defaults (maxDepth 10) and a scattering slab, base 1: the coat's reflection
    // plus the layered lobe stay below 1 (5σ of 4000 estimates).
    for (const Setting& base : kSettings)
        for (float theta : {0.0f, 45.0f, 80.0f}) {
            Setting s = base;
            s.reflectance = 1;
            const CoatedDiffuseLobe lobe = coated(s);
            const Vec3 wo = direction(theta);
            const auto [a, sigma] = monteCarloAlbedo(lobe, wo, 4000, 31);
            const float coat = s.alpha == 0 ? fresnelDielectric(wo.z, 1.5f)
                                            : DielectricLobe{TrowbridgeReitz(s.alpha, s.alpha),
                                                             1.5f, RGB(1.0f), LobeFlags::Reflection}
                                                  .albedo(wo, TransportMode::Importance)
                                                  .r;
            EXPECT_LE(a.r + coat, 1 + 5 * sigma.r) << "α " << s.alpha << " θ " << theta;
        }
}

TEST(Layered, SamplerWeightsMatchFChiSquare) {
    // The sampler's weights binned by direction estimate ∫_bin f cos dω as f's own estimate
    // does; Pearson's statistic Σ (W − F)² / (σ_W² + σ_F²) over the 24 bins is χ² with 24
    // degrees of freedom when they agree (the variances estimated from the samples).
    // (pbrt-v4's layered pdf is not its sampler's density, by design: the walk's density has
    // no closed form, so the usual χ² of directions against pdf does not apply; pdf serves
    // MIS only and is checked below to be positive wherever f is.)
    for (const Setting& s : kSettings) {
        const CoatedDiffuseLobe lobe = coated(s, 10, 4);
        const Vec3 wo = direction(50, 0);
        const Estimate f = binIntegrals(lobe, wo, 256, 41);
        std::vector<double> sum(kBins), sum2(kBins);
        Rng rng(42, 1);
        constexpr int kSamples = 100000;
        for (int n = 0; n < kSamples; ++n) {
            const float uc = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
            const std::optional<LobeSample> x =
                lobe.sample(wo, uc, Vec2(u1, u2), TransportMode::Importance);
            if (!x) continue;
            ASSERT_GT(x->wi.z, 0);
            ASSERT_GT(x->pdf, 0);
            const size_t b = static_cast<size_t>(binOf(x->wi));
            sum[b] += x->weight.r;
            sum2[b] += double(x->weight.r) * x->weight.r;
        }
        double chi2 = 0;
        for (size_t b = 0; b < kBins; ++b) {
            const double mean = sum[b] / kSamples;
            const double var = std::max(0.0, sum2[b] / kSamples - mean * mean) / kSamples;
            chi2 += (mean - f.mean[b]) * (mean - f.mean[b]) / (var + f.variance[b]);
        }
        const double p = test::upperIncompleteGamma(kBins / 2.0, chi2 / 2);
        EXPECT_GT(p, test::sidakLevel(3)) << "α " << s.alpha << " χ² " << chi2;
        // pdf: positive where f is, and (uniform part included) below 1 over the hemisphere.
        const double pdfIntegral = test::integrateSphere(
            [&](Vec3 w) { return lobe.pdf(wo, w, TransportMode::Importance); }, 40, 40);
        EXPECT_GT(pdfIntegral, 0.45);
        EXPECT_LT(pdfIntegral, 1.0);
    }
}

TEST(Layered, PhotonRouletteKeepsTheTrueAlbedo) {
    // E[power after the bounce] = the lobe's albedo, whatever the estimate the roulette steers
    // by: 5σ of 200000 photons against 5σ of the Monte Carlo albedo of 20000 estimates of f.
    const Setting colours{0.2f, 0.3f, 0.1f, 0.2f, 0.0f};
    for (float theta : {10.0f, 70.0f}) {
        CoatedDiffuseLobe lobe = coated(colours);
        lobe.base.albedoValue = RGB(0.9f, 0.5f, 0.1f);
        const Vec3 wo = direction(theta, 30);
        const auto [truth, sigma] = monteCarloAlbedo(lobe, wo, 20000, 51);
        const test::RouletteMean m = test::rouletteMean(lobe, wo, 52, 200000);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(m.mean[c], truth[c], 5 * std::hypot(m.sigma[c], sigma[c]))
                << "θ " << theta << " channel " << c;
    }
    // A coated conductor too (rough coat and conductor, gold-like η and k).
    const CoatedConductorLobe metal{
        CoatInterface{TrowbridgeReitz(0.2f, 0.2f), 1.5f},
        ConductorLobe{TrowbridgeReitz(0.3f, 0.3f), RGB(0.2f, 0.4f, 1.3f) / 1.5f,
                      RGB(3.5f, 2.4f, 1.8f) / 1.5f},
        CoatSlab{}};
    const Vec3 wo = direction(35, 0);
    const auto [truth, sigma] = monteCarloAlbedo(metal, wo, 20000, 53);
    const test::RouletteMean m = test::rouletteMean(metal, wo, 54, 200000);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(m.mean[c], truth[c], 5 * std::hypot(m.sigma[c], sigma[c])) << "channel " << c;
}

TEST(Layered, Reciprocal) {
    // f(ω_o, ω_i) = f(ω_i, ω_o): each side the mean of 64 estimates (directions turned by
    // 10⁻⁵ rad, so each draws its own numbers), within 5σ of the difference.
    for (const Setting& s : kSettings)
        for (auto [a, b] : {std::pair{20.0f, 60.0f}, std::pair{5.0f, 75.0f}}) {
            const CoatedDiffuseLobe lobe = coated(s, 10, 16);
            double m[2] = {0, 0}, v[2] = {0, 0};
            constexpr int kRuns = 64;
            for (int side = 0; side < 2; ++side) {
                double sum = 0, sum2 = 0;
                for (int k = 0; k < kRuns; ++k) {
                    const float jitter = 1e-5f * static_cast<float>(k) * 180 / kPi;
                    const Vec3 wo = direction(side == 0 ? a : b, jitter);
                    const Vec3 wi = direction(side == 0 ? b : a, 140 + jitter);
                    const double x = lobe.f(wo, wi, TransportMode::Radiance).r;
                    sum += x;
                    sum2 += x * x;
                }
                m[side] = sum / kRuns;
                v[side] = std::max(0.0, sum2 / kRuns - m[side] * m[side]) / kRuns;
            }
            EXPECT_NEAR(m[0], m[1], 5 * std::sqrt(v[0] + v[1]) + 1e-4)
                << "α " << s.alpha << " θ " << a << ", " << b;
            EXPECT_GT(m[0], 0);
        }
}

TEST(Layered, AlbedoEstimateIsClose) {
    // The closed-form estimate the roulette steers by, against the Monte Carlo albedo of f
    // (pbrt-v4's defaults: maxDepth 10, 5σ of 8000 estimates of f): exact in the limit of a
    // smooth coat and a clear slab; within 5% of the albedo (+ 0.01) for the default slab and
    // the forward-scattering one; within 25% for the thick backward-scattering slab, whose
    // backscatter the estimate leaves out (−22% at 75°: its accuracy, not noise).
    for (const Setting& s : kSettings)
        for (float theta : {0.0f, 45.0f, 75.0f}) {
            const CoatedDiffuseLobe lobe = coated(s);
            const Vec3 wo = direction(theta);
            const auto [a, sigma] = monteCarloAlbedo(lobe, wo, 8000, 61);
            const RGB estimate = lobe.albedo(wo, TransportMode::Importance);
            const float accuracy = s.g < 0 ? 0.25f : 0.05f;
            EXPECT_NEAR(estimate.r, a.r, accuracy * a.r + 0.01f + 5 * sigma.r)
                << "α " << s.alpha << " albedo " << s.albedo << " θ " << theta;
        }
}

TEST(Layered, SmoothCoatOverSmoothConductorIsOneDeltaLobe) {
    // Its weight is the closed-form chain T² R τ² Σ (R F τ²)^k; the walks of the rough lobe
    // find nothing there (every path is delta), and its albedo estimate is 0.
    const CoatSlab slab{0.01f, RGB(0.0f), 0.0f, 10, 1};
    const RGB eta = RGB(0.2f, 0.9f, 1.1f) / 1.5f, k = RGB(3.9f, 2.4f, 2.2f) / 1.5f;
    const CoatedMirrorLobe mirror{1.5f, eta, k, slab};
    const Vec3 wo = direction(30, 10);
    const float fr = fresnelDielectric(wo.z, 1.5f);
    const float muT = std::sqrt(1 - (1 - wo.z * wo.z) / (1.5f * 1.5f));
    const RGB r = fresnelConductor(muT, eta, k);
    const float tau2 = std::exp(-2 * 0.01f / muT);
    RGB expected;
    for (int c = 0; c < 3; ++c) {
        double sum = 0, term = (1 - fr) * (1 - fr) * r[c] * tau2;
        for (int b = 0; b < 5; ++b, term *= r[c] * fr * tau2) sum += term;
        expected[c] = static_cast<float>(sum);
    }
    const auto s = mirror.sample(wo, 0.5f, Vec2(0.5f, 0.5f), TransportMode::Radiance);
    ASSERT_TRUE(s);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(s->weight[c], expected[c], 1e-5f);
    const CoatedConductorLobe walk{CoatInterface{TrowbridgeReitz(0, 0), 1.5f},
                                   ConductorLobe{TrowbridgeReitz(0, 0), eta, k}, slab};
    EXPECT_TRUE(walk.albedo(wo, TransportMode::Radiance).maxComponent() < 1e-5f);
    Rng rng(7, 7);
    for (int n = 0; n < 1000; ++n)
        EXPECT_FALSE(walk.sample(wo, rng.uniform(), Vec2(rng.uniform(), rng.uniform()),
                                 TransportMode::Radiance));
}

TEST(Layered, EstimatesAreFixedFunctionsOfTheDirections) {
    // The same arguments give the same numbers (renders do not depend on threads or order).
    const CoatedDiffuseLobe lobe = coated(kSettings[2]);
    const Vec3 wo = direction(30, 10), wi = direction(50, 200);
    EXPECT_EQ(lobe.f(wo, wi, TransportMode::Radiance).r, lobe.f(wo, wi, TransportMode::Radiance).r);
    EXPECT_EQ(lobe.pdf(wo, wi, TransportMode::Radiance), lobe.pdf(wo, wi, TransportMode::Radiance));
    const auto a = lobe.sample(wo, 0.3f, Vec2(0.2f, 0.7f), TransportMode::Radiance);
    const auto b = lobe.sample(wo, 0.3f, Vec2(0.2f, 0.7f), TransportMode::Radiance);
    ASSERT_EQ(a.has_value(), b.has_value());
    if (a) {
        EXPECT_EQ(a->wi.x, b->wi.x);
    }
}

}  // namespace
}  // namespace pm
