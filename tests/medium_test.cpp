// Participating media (src/medium/): the Henyey–Greenstein phase function, exact and tracked
// transmittance, the majorant grid's bounds along a ray, and delta tracking's free paths.
#include "medium/medium.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/sampling.h"

namespace pm {
namespace {

TEST(HenyeyGreenstein, IntegratesToOneAndSamplesItsMeanCosine) {
    for (float g : {-0.7f, 0.0f, 0.3f, 0.9f}) {
        HenyeyGreenstein hg(g);
        const Vec3 wo(0, 0, 1);
        // ∫ p dω by the midpoint rule in cos θ (p depends on θ only): 2π Σ p Δμ.
        double integral = 0;
        const int n = 20000;
        for (int i = 0; i < n; ++i) {
            const float mu = -1 + (i + 0.5f) * 2.0f / n;
            const Vec3 wi(std::sqrt(1 - mu * mu), 0, -mu);  // scattering angle cos θ = mu
            integral += 2 * kPi * hg.p(wo, wi) * 2.0 / n;
        }
        EXPECT_NEAR(integral, 1.0, 2e-3) << "g " << g;
        // The mean of cos θ = −wo·wi over samples is g. Var(cos θ) ≤ 1: with 2·10⁵ samples
        // σ ≤ 0.0023; 0.01 is over 4σ.
        Rng rng(1, 2);
        double sum = 0;
        const int m = 200000;
        for (int i = 0; i < m; ++i) {
            const float u1 = rng.uniform(), u2 = rng.uniform();
            PhaseSample s = hg.sample(wo, u1, u2);
            ASSERT_NEAR(length(s.wi), 1.0f, 1e-4f);
            ASSERT_NEAR(s.pdf, hg.p(wo, s.wi), 1e-3f * s.pdf + 1e-6f);
            sum += -dot(wo, s.wi);
        }
        EXPECT_NEAR(sum / m, g, 0.01) << "g " << g;
    }
}

TEST(Medium, HomogeneousTransmittanceIsBeerLambert) {
    Medium m = Medium::homogeneous({0.5f, 1, 2}, {0.25f, 0, 1}, 0);
    Rng rng(0, 0);
    RGB T = m.transmittance(Ray{{0, 0, 0}, {0, 0, 1}}, 1.5f, rng);
    EXPECT_FLOAT_EQ(T.r, std::exp(-0.75f * 1.5f));
    EXPECT_FLOAT_EQ(T.g, std::exp(-1.0f * 1.5f));
    EXPECT_FLOAT_EQ(T.b, std::exp(-3.0f * 1.5f));
    // To infinity: nothing gets through a medium that attenuates at all.
    EXPECT_EQ(m.transmittance(Ray{{0, 0, 0}, {0, 0, 1}}, INFINITY, rng), RGB(0.0f));
    EXPECT_EQ(Medium::homogeneous(RGB(0.0f), RGB(0.0f), 0)
                  .transmittance(Ray{{0, 0, 0}, {1, 0, 0}}, INFINITY, rng),
              RGB(1.0f));
}

/// A 4 × 2 × 2 density grid over [0, 4] × [0, 1] × [0, 1], the density of column x being
/// d[x]: along y = z = 0.5, between the voxel centres x = 0.5 and 3.5 the density is the
/// piecewise-linear interpolation of d, so ∫σt is the trapezoid rule exactly.
Medium columnGrid(RGB sigmaA, RGB sigmaS) {
    const float d[4] = {1, 3, 0.5f, 2};
    std::vector<float> values;
    for (int z = 0; z < 2; ++z)
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 4; ++x) values.push_back(d[x]);
    Bounds3 box;
    box.lo = {0, 0, 0};
    box.hi = {4, 1, 1};
    return Medium::densityGrid(VoxelGrid<float>(4, 2, 2, values), sigmaA, sigmaS, 0, box,
                               Affine3());
}

TEST(Medium, GridLookupIsTrilinearAndZeroOutside) {
    Medium m = columnGrid({1, 0, 0}, {0, 0, 2});
    EXPECT_FLOAT_EQ(m.at({0.5f, 0.5f, 0.5f}).sigmaA.r, 1.0f);
    EXPECT_FLOAT_EQ(m.at({1.0f, 0.5f, 0.5f}).sigmaA.r, 2.0f);    // halfway between 1 and 3
    EXPECT_FLOAT_EQ(m.at({2.5f, 0.5f, 0.5f}).sigmaS.b, 1.0f);    // 0.5 · 2
    EXPECT_FLOAT_EQ(m.at({0.25f, 0.5f, 0.5f}).sigmaA.r, 0.75f);  // blends toward 0 outside
    EXPECT_FLOAT_EQ(m.at({0.0f, 0.5f, 0.5f}).sigmaA.r, 0.5f);
    EXPECT_EQ(m.at({5, 0.5f, 0.5f}).sigmaA, RGB(0.0f));
}

TEST(Medium, GridTransmittanceByResidualRatioTracking) {
    const RGB sigmaA(0.4f, 0.1f, 0.0f), sigmaS(0.1f, 0.2f, 0.6f);
    Medium m = columnGrid(sigmaA, sigmaS);
    // From x = 0.5 to 3.5: ∫ density = (1+3)/2 + (3+0.5)/2 + (0.5+2)/2 = 5.
    const Ray ray{{0.5f, 0.5f, 0.5f}, {1, 0, 0}};
    const RGB sigmaT = sigmaA + sigmaS;
    Rng rng(3, 4);
    RGB sum;
    const int n = 20000;
    for (int i = 0; i < n; ++i) sum += m.transmittance(ray, 3.0f, rng);
    for (int c = 0; c < 3; ++c) {
        const double expected = std::exp(-5.0 * sigmaT[c]);
        // Each estimate lies in [0, 1] (Russian roulette lifts it to ≤ 1 as well): σ ≤ 0.5,
        // so the mean of 2·10⁴ is within 0.0035 at 1σ; 0.015 is over 4σ.
        EXPECT_NEAR(sum[c] / n, expected, 0.015) << "channel " << c;
    }
}

TEST(Medium, MajorantsBoundTheMediumAlongAnyRay) {
    Medium m = columnGrid({0.3f, 0.2f, 0.1f}, {0.5f, 0.1f, 0.0f});
    Rng rng(7, 7);
    for (int r = 0; r < 200; ++r) {
        const Vec3 o(rng.uniform() * 6 - 1, rng.uniform() * 3 - 1, rng.uniform() * 3 - 1);
        const Vec3 d = sampleUniformSphere(rng.uniform(), rng.uniform());
        const Ray ray{o, d};
        int collisions = 0;
        m.sampleCollisions(ray, 10.0f, rng, [&](const MediumCollision& c) {
            const RGB sigmaT = c.at.sigmaA + c.at.sigmaS;
            EXPECT_LE(sigmaT.maxComponent(), c.sigmaMaj * (1 + 1e-5f));
            EXPECT_NEAR(length(c.p - (o + d * c.t)), 0.0f, 1e-4f);
            ++collisions;
            return true;
        });
        (void)collisions;
    }
}

TEST(Medium, DeltaTrackingFreePathsAreExponential) {
    // A grey homogeneous medium has no null collisions: the first tentative collision is real
    // and its mean distance is 1/σt. Exponential: σ = 1/σt per sample; 10⁵ samples give a
    // relative σ of 0.32%; 1.5% is over 4σ.
    Medium m = Medium::homogeneous(RGB(0.5f), RGB(1.5f), 0.2f);
    Rng rng(11, 0);
    double sum = 0;
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
        float t = 0;
        m.sampleCollisions(Ray{{0, 0, 0}, {0, 1, 0}}, INFINITY, rng, [&](const MediumCollision& c) {
            t = c.t;
            EXPECT_FLOAT_EQ(c.sigmaMaj, 2.0f);
            return false;
        });
        sum += t;
    }
    EXPECT_NEAR(sum / n, 0.5, 0.5 * 0.015);
}

TEST(Medium, ChromaticDeltaTrackingWithSpectralMisGivesEachChannelsTransmittance) {
    // A chromatic medium with σt = (0.5, 2, 4) across d = 0.6: a ray passes with the estimate
    // ratio_c / avg(ratio) (beta / avg(r) with beta = r = the tracking's ratios), the hero
    // drawn uniformly, whose mean is e^{−σt_c d} per channel. Each estimate lies in [0, 3]:
    // σ ≤ 1.5, so 2·10⁵ samples give σ ≤ 0.0034; 0.014 is 4σ.
    Medium m = Medium::homogeneous({0.5f, 0, 1}, {0, 2, 3}, 0.3f);
    const float d = 0.6f;
    Rng rng(5, 6);
    RGB sum;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        SpectralMis mis;
        mis.hero = i % 3;
        RGB ratio(1.0f);
        if (m.sampleCollision(Ray{{0, 0, 0}, {1, 0, 0}}, d, rng, mis.hero, ratio)) continue;
        mis.r = ratio;
        sum += ratio * mis.weight();
    }
    const RGB sigmaT(0.5f, 2, 4);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(sum[c] / n, std::exp(-sigmaT[c] * d), 0.014) << "channel " << c;
}

TEST(Medium, RussianRouletteKeepsTheAlbedosShareOfThePower) {
    // Issue 15, test 4: the mean surviving power is σs/σt times the incident power per channel.
    // Survivors carry power · a / P with P = max a = 0.8 here: each channel's estimate is
    // a/P or 0, σ = a √((1 − P)/P) ≤ 0.4; 10⁵ photons give σ ≤ 0.0013, and 0.006 is over 4σ.
    const MediumPoint mp{{0.5f, 0.1f, 2.0f}, {0.5f, 0.4f, 0.5f}, RGB(0.0f)};
    const RGB albedo = mp.albedo();
    EXPECT_FLOAT_EQ(albedo.g, 0.8f);
    Rng rng(9, 1);
    RGB sum;
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
        RGB power(1.0f, 2.0f, 3.0f);
        if (mediumRoulette(mp, rng.uniform(), power)) sum += power;
    }
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(sum[c] / n / (c + 1), albedo[c], 0.006) << "channel " << c;
    // A medium that only absorbs ends every photon.
    RGB power(1.0f);
    EXPECT_FALSE(mediumRoulette({RGB(1.0f), RGB(0.0f), RGB(0.0f)}, 0.0f, power));
}

}  // namespace
}  // namespace pm
