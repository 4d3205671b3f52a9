#include "photon/radiance_estimate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "core/rng.h"

namespace pm {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

/// Unit vector in the hemisphere around +z (side > 0) or -z (side < 0).
Vec3 hemisphereDirection(Rng& rng, float side) {
    float z = std::max(rng.uniform(), 1e-3f);
    float s = std::sqrt(1.0f - z * z);
    float phi = 2.0f * kPi * rng.uniform();
    return {s * std::cos(phi), s * std::sin(phi), side * z};
}

/// n photons spread uniformly over the unit square in z = 0, arriving from the side `side`,
/// carrying the total flux `flux` (W per channel): irradiance E = flux on the square.
std::vector<Photon> planePhotons(size_t n, RGB flux, float side, uint64_t seed) {
    Rng rng(seed, 0);
    std::vector<Photon> photons;
    photons.reserve(n);
    for (size_t i = 0; i < n; ++i)
        photons.push_back(Photon({rng.uniform(), rng.uniform(), 0.0f},
                                 hemisphereDirection(rng, side), flux / static_cast<float>(n),
                                 {0, 0, side}));
    return photons;
}

/// Query points on a 50 x 50 grid away from the square's edges, spaced 0.0163 apart: wider than
/// the ~0.013 diameter of a 50-photon disc at 400k photons, so the estimates are independent.
std::vector<Vec3> gridPoints() {
    std::vector<Vec3> points;
    for (int i = 0; i < 50; ++i)
        for (int j = 0; j < 50; ++j)
            points.push_back({0.1f + 0.8f * i / 49.0f, 0.1f + 0.8f * j / 49.0f, 0.0f});
    return points;
}

struct Moments {
    double mean = 0, stddev = 0;
};

/// Mean and sample standard deviation of the green channel of the estimates on the grid.
template <class F>
Moments estimateMoments(const PhotonMap& map, const EstimateOptions& options, F f) {
    EstimateScratch scratch;
    std::vector<double> values;
    for (Vec3 x : gridPoints())
        values.push_back(estimateRadiance(map, x, {0, 0, 1}, options, scratch, f).g);
    Moments m;
    for (double v : values) m.mean += v;
    m.mean /= values.size();
    for (double v : values) m.stddev += (v - m.mean) * (v - m.mean);
    m.stddev = std::sqrt(m.stddev / (values.size() - 1));
    return m;
}

constexpr size_t kPlanePhotons = 400000;
const RGB kFlux(2.0f, 4.0f, 6.0f);  // W per channel over the unit square: E = kFlux
const RGB kBrdf(0.5f / kPi, 0.25f / kPi, 0.125f / kPi);  // Lambertian, rho = (0.5, 0.25, 0.125)

PhotonMap planeMap() {
    PhotonMap map;
    map.append(planePhotons(kPlanePhotons, kFlux, 1.0f, 1));
    map.build();
    return map;
}

TEST(RadianceEstimateTest, UniformPlaneGivesBrdfTimesIrradiance) {
    // With the n-th nearest photon at distance r, pi r^2 lambda ~ Gamma(n, 1) (lambda the photon
    // density), so L = f E n / Gamma(n, 1): mean f E n / (n - 1), relative standard deviation
    // 1 / sqrt(n - 2) per estimate. Over M = 2500 independent estimates the mean's relative
    // standard deviation is 1 / sqrt((n - 2) M) = 0.29% at n = 50; we allow 4 sigma. The n/(n-1)
    // factor (2%) is the known boundary bias of eq. 7 and is distinguished from 1 by this test.
    const PhotonMap map = planeMap();
    const uint32_t n = 50;
    EstimateOptions options;
    options.photonCount = n;
    Moments m = estimateMoments(map, options, [](Vec3) { return kBrdf; });
    const double expected = kBrdf.g * kFlux.g * n / (n - 1.0);
    const double sigma = 1.0 / std::sqrt((n - 2.0) * 2500.0);
    EXPECT_NEAR(m.mean / expected, 1.0, 4 * sigma);
    EXPECT_NEAR(m.stddev / m.mean, 1.0 / std::sqrt(n - 2.0), 0.02);  // the spread, too
}

TEST(RadianceEstimateTest, ConeFilterIsUnbiasedOnUniformDensity) {
    // With coneK = 1 the farthest photon has weight 0 and the other n - 1 are uniform in the disc,
    // so after dividing by (1 - 2/(3k)) the mean is exactly f E. Tolerance: 4 sigma of the mean,
    // sigma from the sample standard deviation of the 2500 independent estimates (~0.3%).
    const PhotonMap map = planeMap();
    EstimateOptions options;
    options.photonCount = 50;
    options.filter = EstimateFilter::Cone;
    options.coneK = 1.0f;
    Moments m = estimateMoments(map, options, [](Vec3) { return kBrdf; });
    const double expected = kBrdf.g * kFlux.g;
    EXPECT_NEAR(m.mean / expected, 1.0, 4 * m.stddev / m.mean / std::sqrt(2500.0));
}

TEST(RadianceEstimateTest, GaussianFilterKeepsAUniformDensity) {
    // With α normalised so the weights integrate to 1 over the disc, the n - 1 photons inside
    // average f E; the n-th, on the boundary, adds its weight w(r) = 0.473 / (n - 1) of it.
    // Tolerance: 4 sigma of the mean from the sample spread of the 2500 independent estimates.
    const PhotonMap map = planeMap();
    EstimateOptions options;
    options.photonCount = 50;
    options.filter = EstimateFilter::Gaussian;
    Moments m = estimateMoments(map, options, [](Vec3) { return kBrdf; });
    const double wr =
        kGaussianAlpha * (1 - (1 - std::exp(-kGaussianBeta / 2)) / (1 - std::exp(-kGaussianBeta)));
    const double expected = kBrdf.g * kFlux.g * (1 + wr / (options.photonCount - 1));
    EXPECT_NEAR(m.mean / expected, 1.0, 4 * m.stddev / m.mean / std::sqrt(2500.0));
}

TEST(RadianceEstimateTest, PhotonsOffTheTangentPlaneAreNotUsed) {
    // A floor (z = 0) meeting a wall (x = 0.5, photons at heights 0.001..1) that is 20 times
    // brighter: at a floor point 0.01 from the wall the estimate must not borrow wall photons
    // (a light leak) once they lie farther than maxPlaneDistance from the floor's plane.
    std::vector<Photon> floor = planePhotons(100000, kFlux, 1.0f, 4);
    Rng rng(9, 9);
    std::vector<Photon> wall;
    for (int i = 0; i < 100000; ++i)
        wall.push_back(Photon({0.5f, rng.uniform(), 0.001f + 0.999f * rng.uniform()}, {-1, 0, 0.2f},
                              kFlux * (20.0f / 100000), {-1, 0, 0}));
    PhotonMap floorOnly, both;
    floorOnly.append(floor);
    both.append(floor);
    both.append(wall);
    floorOnly.build();
    both.build();
    EstimateOptions options;
    options.photonCount = 50;
    options.maxRadius = 0.1f;
    options.maxPlaneDistance = 1e-4f;
    options.minNormalCosine = -1;  // the plane test alone
    EstimateScratch scratch;
    auto f = [](Vec3) { return RGB(1.0f); };
    const Vec3 x{0.49f, 0.5f, 0.0f}, n{0, 0, 1};
    // The same photons either way; only the order of the sum may differ.
    RGB without = estimateRadiance(floorOnly, x, n, options, scratch, f);
    EXPECT_NEAR(estimateRadiance(both, x, n, options, scratch, f).g, without.g, 1e-5f * without.g);
    options.maxPlaneDistance = std::numeric_limits<float>::infinity();
    EXPECT_GT(estimateRadiance(both, x, n, options, scratch, f).g,
              1.5f * estimateRadiance(floorOnly, x, n, options, scratch, f).g);
}

TEST(RadianceEstimateTest, PhotonsOfAnotherSurfaceAreNotUsed) {
    // The wall's photons at the foot of the wall (heights 0..0.02) pass the plane test of the
    // integrator's floor estimate (maxPlaneDistance 0.2 · maxRadius = 0.02): only their
    // normal, (-1, 0, 0) against the floor's (0, 0, 1), tells them apart.
    std::vector<Photon> floor = planePhotons(100000, kFlux, 1.0f, 4);
    Rng rng(9, 10);
    std::vector<Photon> wall;
    for (int i = 0; i < 20000; ++i)
        wall.push_back(Photon({0.5f, rng.uniform(), 0.02f * rng.uniform()}, {-1, 0, 0.2f},
                              kFlux * (20.0f / 100000), {-1, 0, 0}));
    PhotonMap floorOnly, both;
    floorOnly.append(floor);
    both.append(floor);
    both.append(wall);
    floorOnly.build();
    both.build();
    EstimateOptions options;
    options.photonCount = 50;
    options.maxRadius = 0.1f;
    options.maxPlaneDistance = 0.02f;
    EstimateScratch scratch;
    auto f = [](Vec3) { return RGB(1.0f); };
    const Vec3 x{0.49f, 0.5f, 0.0f}, n{0, 0, 1};
    RGB without = estimateRadiance(floorOnly, x, n, options, scratch, f);
    EXPECT_NEAR(estimateRadiance(both, x, n, options, scratch, f).g, without.g, 1e-5f * without.g);
    options.minNormalCosine = -1;
    EXPECT_GT(estimateRadiance(both, x, n, options, scratch, f).g, 1.5f * without.g);
}

TEST(RadianceEstimateTest, BackFacingPhotonsAreIgnored) {
    std::vector<Photon> front = planePhotons(100000, kFlux, 1.0f, 2);
    std::vector<Photon> back = planePhotons(100000, kFlux * 5.0f, -1.0f, 3);
    PhotonMap frontOnly, both, backOnly;
    frontOnly.append(front);
    both.append(front);
    both.append(back);
    backOnly.append(back);
    frontOnly.build();
    both.build();
    backOnly.build();

    EstimateOptions options;
    options.photonCount = 40;
    // Bounded search: with no photon on the side of n it would otherwise scan the whole map.
    options.maxRadius = 0.05f;
    EstimateScratch scratch;
    auto f = [](Vec3 wp) {
        EXPECT_GT(wp.z, 0.0f);  // only photons from the side of n reach the BRDF
        return kBrdf;
    };
    for (Vec3 x : gridPoints()) {
        RGB a = estimateRadiance(frontOnly, x, {0, 0, 1}, options, scratch, f);
        RGB b = estimateRadiance(both, x, {0, 0, 1}, options, scratch, f);
        ASSERT_GT(a.g, 0.0f);
        EXPECT_NEAR(b.r / a.r, 1.0f, 1e-5f);
        EXPECT_NEAR(b.g / a.g, 1.0f, 1e-5f);
        EXPECT_NEAR(b.b / a.b, 1.0f, 1e-5f);
        EXPECT_TRUE(estimateRadiance(backOnly, x, {0, 0, 1}, options, scratch, f).isBlack());
    }
}

TEST(RadianceEstimateTest, ExactSumOverAFewPhotons) {
    // Three photons at distances 0.1, 0.2, 0.3 from x, n = 3: r = 0.3, every photon used.
    PhotonMap map;
    map.push_back(Photon({0.1f, 0, 0}, {0, 0, 1}, RGB(1, 2, 3), {0, 0, 1}));
    map.push_back(Photon({0, 0.2f, 0}, {0, 1, 1}, RGB(2, 2, 2), {0, 0, 1}));
    map.push_back(Photon({-0.3f, 0, 0}, {1, 0, 1}, RGB(4, 0, 1), {0, 0, 1}));
    map.push_back(Photon({5, 0, 0}, {0, 0, 1}, RGB(100.0f), {0, 0, 1}));  // beyond maxRadius
    map.build();
    EstimateOptions options;
    options.photonCount = 3;
    options.maxRadius = 1.0f;
    EstimateScratch scratch;
    const RGB f(0.5f, 1.0f, 2.0f);
    RGB plain =
        estimateRadiance(map, {0, 0, 0}, {0, 0, 1}, options, scratch, [&](Vec3) { return f; });
    const float area = kPi * 0.09f;
    EXPECT_NEAR(plain.r, 0.5f * 7 / area, 1e-4f);
    EXPECT_NEAR(plain.g, 1.0f * 4 / area, 1e-4f);
    EXPECT_NEAR(plain.b, 2.0f * 6 / area, 1e-4f);

    // n = 10 but only three within maxRadius = 1: they were counted in the whole search disc.
    options.photonCount = 10;
    RGB limited =
        estimateRadiance(map, {0, 0, 0}, {0, 0, 1}, options, scratch, [&](Vec3) { return f; });
    EXPECT_NEAR(limited.g, 1.0f * 4 / kPi, 1e-4f);
    options.photonCount = 3;

    options.filter = EstimateFilter::Cone;
    options.coneK = 2.0f;
    RGB cone =
        estimateRadiance(map, {0, 0, 0}, {0, 0, 1}, options, scratch, [&](Vec3) { return f; });
    // w = 1 - d / (k r) = 5/6, 2/3, 1/2; normalisation 1 - 2/(3k) = 2/3.
    const float norm = (2.0f / 3.0f) * area;
    EXPECT_NEAR(cone.r, 0.5f * (5.0f / 6 * 1 + 2.0f / 3 * 2 + 0.5f * 4) / norm, 1e-4f);
    EXPECT_NEAR(cone.g, 1.0f * (5.0f / 6 * 2 + 2.0f / 3 * 2 + 0.5f * 0) / norm, 1e-4f);
    EXPECT_NEAR(cone.b, 2.0f * (5.0f / 6 * 3 + 2.0f / 3 * 2 + 0.5f * 1) / norm, 1e-4f);

    // A photon alone within maxRadius, lying at x itself (as an irradiance site's photon does):
    // the search disc is still the area it was counted in, so it is not black.
    options.filter = EstimateFilter::Box;
    PhotonMap lone;
    lone.push_back(Photon({0, 0, 0}, {0, 0, 1}, RGB(1, 2, 3), {0, 0, 1}));
    lone.build();
    options.photonCount = 10;
    RGB alone =
        estimateRadiance(lone, {0, 0, 0}, {0, 0, 1}, options, scratch, [&](Vec3) { return f; });
    EXPECT_NEAR(alone.g, 1.0f * 2 / kPi, 1e-5f);
    // n photons all at x and no search limit: no disc to divide by, black.
    options.photonCount = 1;
    options.maxRadius = std::numeric_limits<float>::infinity();
    EXPECT_TRUE(estimateRadiance(lone, {0, 0, 0}, {0, 0, 1}, options, scratch, [&](Vec3) {
                    return f;
                }).isBlack());
    options.photonCount = 3;

    options.maxRadius = 0.05f;  // nothing within reach
    EXPECT_TRUE(estimateRadiance(map, {0, 0, 0}, {0, 0, 1}, options, scratch, [&](Vec3) {
                    return f;
                }).isBlack());
    PhotonMap empty;
    empty.build();
    EXPECT_TRUE(estimateRadiance(empty, {0, 0, 0}, {0, 0, 1}, options, scratch, [&](Vec3) {
                    return f;
                }).isBlack());
}

TEST(RadianceEstimateTest, ABsdfSubsetIsTheWholeEstimateOnAverage) {
    // f evaluated for m = 8 of the 100 photons found, a systematic sample from a random start,
    // the sum scaled by 100/8: over starts spread evenly on [0, 1) every photon is taken
    // equally often, so the mean is the full estimate (to float rounding); one start is a
    // noisy estimate of it.
    const PhotonMap map = planeMap();
    EstimateOptions options;
    options.photonCount = 100;
    EstimateScratch scratch;
    auto f = [](Vec3 wp) { return RGB(0.1f + wp.z * wp.z); };  // varies from photon to photon
    const Vec3 x{0.5f, 0.5f, 0}, n{0, 0, 1};
    const RGB full = estimateRadiance(map, x, n, options, scratch, f);
    options.bsdfSubset = 8;
    double sum = 0;
    const int starts = 1000;
    bool varies = false;
    float first = -1;
    for (int i = 0; i < starts; ++i) {
        options.subsetOffset = (static_cast<float>(i) + 0.5f) / starts;
        const float g = estimateRadiance(map, x, n, options, scratch, f).g;
        varies = varies || (first >= 0 && g != first);
        if (first < 0) first = g;
        sum += g;
    }
    EXPECT_NEAR(sum / starts / full.g, 1.0, 1e-3);
    EXPECT_TRUE(varies);
}

}  // namespace
}  // namespace pm
