#include "render/gather_guide.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"
#include "core/sampling.h"

namespace pm {
namespace {

TEST(Sampling, PolarCosineMapInvertsExactly) {
    Rng rng(3, 3);
    for (int i = 0; i < 1000; ++i) {
        float u1 = rng.uniform(), u2 = rng.uniform();
        float v1, v2;
        cosineHemispherePolarInverse(sampleCosineHemispherePolar(u1, u2), v1, v2);
        EXPECT_NEAR(v1, u1, 1e-5f);
        EXPECT_NEAR(v2, u2, 1e-5f);
    }
}

TEST(GatherGuide, FollowsThePhotonsAndWeighsBackToTheCosineMean) {
    // All photons arrive from one direction: half the samples go to that cell, and the weights
    // 1/q have mean exactly 1 under q (∫ q · 1/q = 1): checked to 4σ of the sample mean.
    Frame frame(Vec3{0, 0, 1});
    Vec3 from = normalize(Vec3{0.5f, 0.2f, 0.8f});
    PhotonMap map;
    for (int i = 0; i < 200; ++i)
        map.push_back(Photon({0.001f * i, 0, 0}, from, RGB(1.0f), {0, 0, 1}));
    map.build();
    std::vector<PhotonNeighbor> buffer(100);
    KNearestResult found = map.kNearest({0, 0, 0}, 100, 1.0f, buffer);
    GatherGuide guide(map, found, frame);
    float c1, c2;
    cosineHemispherePolarInverse(from, c1, c2);
    int target = static_cast<int>(c2 * GatherGuide::kCells) * GatherGuide::kCells +
                 static_cast<int>(c1 * GatherGuide::kCells);
    Rng rng(4, 4);
    const int n = 200000;
    int inTarget = 0;
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
        float u0 = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform(), s1, s2;
        double w = guide.sample(u0, u1, u2, s1, s2);
        int cell = static_cast<int>(s2 * GatherGuide::kCells) * GatherGuide::kCells +
                   static_cast<int>(s1 * GatherGuide::kCells);
        inTarget += cell == target;
        sum += w;
        sum2 += w * w;
    }
    double mean = sum / n, sigma = std::sqrt((sum2 / n - mean * mean) / n);
    EXPECT_NEAR(mean, 1.0, 4 * sigma);
    // P(target) = (1 − β)/64 + β; binomial σ ≈ 0.0011 at n = 2e5.
    double p = (1 - GatherGuide::kGuidedFraction) / 64 + GatherGuide::kGuidedFraction;
    EXPECT_NEAR(static_cast<double>(inTarget) / n, p, 5 * std::sqrt(p * (1 - p) / n));
}

}  // namespace
}  // namespace pm
