#include "photon/photon_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/parallel.h"
#include "core/rng.h"

namespace pm {
namespace {

Vec3 randomPoint(Rng& rng) { return {rng.uniform(), rng.uniform(), rng.uniform()}; }

Vec3 randomDirection(Rng& rng) {
    float z = 1.0f - 2.0f * rng.uniform();
    float s = std::sqrt(std::max(0.0f, 1.0f - z * z));
    float phi = 2.0f * std::numbers::pi_v<float> * rng.uniform();
    return {s * std::cos(phi), s * std::sin(phi), z};
}

PhotonMap randomMap(size_t n, uint64_t seed) {
    Rng rng(seed, 1);
    PhotonMap map;
    map.reserve(n);
    for (size_t i = 0; i < n; ++i)
        map.push_back(Photon(randomPoint(rng), {0, 0, 1}, RGB(1.0f), {0, 0, 1}));
    map.build();
    return map;
}

/// Squared distances of the k nearest photons within maxRadius, by brute force, sorted.
std::vector<float> bruteForceKNearest(const PhotonMap& map, Vec3 x, size_t k, float maxRadius) {
    std::vector<float> d2;
    for (const Photon& p : map.photons()) {
        float d = lengthSquared(p.position - x);
        if (d <= maxRadius * maxRadius) d2.push_back(d);
    }
    const size_t kept = std::min(k, d2.size());
    std::partial_sort(d2.begin(), d2.begin() + kept, d2.end());
    d2.resize(kept);
    return d2;
}

std::vector<float> sortedDistances(const PhotonMap& map, Vec3 x, const KNearestResult& r) {
    std::vector<float> d2;
    for (const PhotonNeighbor& nb : r.neighbors) {
        // The reported distance must be the photon's own.
        EXPECT_EQ(nb.distance2, lengthSquared(map[nb.index].position - x));
        d2.push_back(nb.distance2);
    }
    std::sort(d2.begin(), d2.end());
    return d2;
}

TEST(PhotonTest, DirectionAndNormalRoundTripWithinOctahedralQuantisation) {
    // 16 bits per octahedral coordinate of the direction: a step of 1/32767, stretched at most
    // ~2x by the octahedral warp, so every direction comes back within 1e-4 rad (measured:
    // ~5e-5). The normal's 12 bits: a step of 1/2047, within 2e-3 rad.
    Rng rng(7, 0);
    float worstDirection = 0, worstNormal = 0;
    for (int i = 0; i < 100000; ++i) {
        Vec3 d = randomDirection(rng);
        Vec3 normal = randomDirection(rng);
        const int depth = i % 256;
        Photon p({1, 2, 3}, d * 3.0f, RGB(1, 2, 3), normal * 0.5f, depth);
        EXPECT_EQ(p.depth(), depth);
        Vec3 back = p.direction();
        EXPECT_NEAR(length(p.normal()), 1.0f, 1e-6f);
        worstNormal = std::max(worstNormal, length(p.normal() - normal));
        EXPECT_NEAR(length(back), 1.0f, 1e-6f);
        Vec3 n = randomDirection(rng);
        EXPECT_EQ(p.arrivedFromSideOf(n), dot(back, n) > 0) << dot(back, n);
        for (float c : {-0.7f, 0.0f, 0.5f, 0.9f})  // away from the boundary, rounding aside
            if (std::abs(dot(p.normal(), n) - c) > 1e-4f) {
                EXPECT_EQ(p.normalWithin(n, c), dot(p.normal(), n) >= c) << c;
            }
        // The chord length equals the angle to first order (acos near 1 is too coarse in float).
        worstDirection = std::max(worstDirection, length(back - d));
    }
    EXPECT_LT(worstDirection, 1e-4f);
    EXPECT_LT(worstNormal, 2e-3f);
    for (Vec3 axis : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1),
                      Vec3(0, 0, -1)}) {
        const Photon a({}, axis, RGB(), axis, 255);
        EXPECT_GT(dot(a.direction(), axis), 1.0f - 1e-6f);
        EXPECT_GT(dot(a.normal(), axis), 1.0f - 1e-6f);
        EXPECT_EQ(a.depth(), 255);
    }
    Photon p({1, 2, 3}, {0, 1, 0}, RGB(0.5f, 0.25f, 0.125f), {0, 0, 1});
    EXPECT_EQ(p.position, Vec3(1, 2, 3));
    EXPECT_EQ(p.power, RGB(0.5f, 0.25f, 0.125f));
    EXPECT_EQ(p.depth(), 1);  // straight from the light unless told
    EXPECT_EQ(Photon({}, {0, 0, 1}, RGB(), {0, 0, 1}, 1000).depth(), 255);  // saturates
}

TEST(PhotonMapTest, KNearestEqualsBruteForce) {
    const PhotonMap map = randomMap(100000, 1);
    Rng rng(2, 0);
    std::vector<PhotonNeighbor> buffer(500);
    // Radii from "finds fewer than k" (0.01: ~0.4 photons expected) to unlimited.
    for (uint32_t k : {1u, 10u, 50u, 100u, 500u}) {
        for (float radius : {0.01f, 0.03f, 0.1f, std::numeric_limits<float>::infinity()}) {
            for (int q = 0; q < 60; ++q) {
                // Some queries outside the cube, where every photon is far.
                Vec3 x = randomPoint(rng) * 1.2f - Vec3(0.1f, 0.1f, 0.1f);
                KNearestResult r = map.kNearest(x, k, radius, buffer);
                std::vector<float> expected = bruteForceKNearest(map, x, k, radius);
                ASSERT_EQ(sortedDistances(map, x, r), expected) << "k " << k << " r " << radius;
                EXPECT_EQ(r.maxDistance2, expected.empty() ? 0.0f : expected.back());
            }
        }
    }
}

TEST(PhotonMapTest, RadiusQueryEqualsBruteForce) {
    const PhotonMap map = randomMap(100000, 3);
    Rng rng(4, 0);
    for (float radius : {0.0f, 0.005f, 0.05f, 0.2f}) {
        for (int q = 0; q < 100; ++q) {
            Vec3 x = randomPoint(rng);
            std::vector<uint32_t> found;
            map.forEachInRadius(x, radius, [&](uint32_t i, float d2) {
                EXPECT_EQ(d2, lengthSquared(map[i].position - x));
                found.push_back(i);
            });
            std::vector<uint32_t> expected;
            for (uint32_t i = 0; i < map.size(); ++i)
                if (lengthSquared(map[i].position - x) <= radius * radius) expected.push_back(i);
            std::sort(found.begin(), found.end());
            ASSERT_EQ(found, expected) << "radius " << radius;
        }
    }
}

TEST(PhotonMapTest, BuildKeepsEveryPhoton) {
    Rng rng(5, 0);
    PhotonMap map;
    std::vector<Photon> batch;
    RGB total;
    for (int i = 0; i < 5000; ++i) {
        batch.push_back(Photon(randomPoint(rng), {0, 0, 1}, RGB(static_cast<float>(i)), {0, 0, 1}));
        total += batch.back().power;
    }
    map.append(std::vector<Photon>(batch.begin(), batch.begin() + 100));  // moved in
    map.append(std::span<const Photon>(batch).subspan(100));              // copied
    map.push_back(Photon({0.5f, 0.5f, 0.5f}, {0, 0, 1}, RGB(1.0f), {0, 0, 1}));
    total += RGB(1.0f);
    map.build();
    ASSERT_EQ(map.size(), 5001u);
    RGB sum;
    for (const Photon& p : map.photons()) sum += p.power;
    EXPECT_EQ(sum, total);  // sums of small integers are exact in float
}

TEST(PhotonMapTest, EmptyMap) {
    PhotonMap map;
    EXPECT_THROW(map.kNearest({0, 0, 0}, 1, 1.0f, {}), std::logic_error);
    map.build();
    EXPECT_TRUE(map.empty());
    std::vector<PhotonNeighbor> buffer(4);
    KNearestResult r = map.kNearest({0, 0, 0}, 4, 1.0f, buffer);
    EXPECT_TRUE(r.empty());
    EXPECT_EQ(r.maxDistance2, 0.0f);
    int calls = 0;
    map.forEachInRadius({0, 0, 0}, 1.0f, [&](uint32_t, float) { ++calls; });
    EXPECT_EQ(calls, 0);
}

TEST(PhotonMapTest, SinglePhotonAndKLargerThanMap) {
    PhotonMap map;
    map.push_back(Photon({1, 0, 0}, {0, 0, 1}, RGB(1.0f), {0, 0, 1}));
    map.build();
    std::vector<PhotonNeighbor> buffer(10);
    KNearestResult r = map.kNearest({0, 0, 0}, 10, 2.0f, buffer);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r.neighbors[0].index, 0u);
    EXPECT_EQ(r.maxDistance2, 1.0f);
    EXPECT_TRUE(map.kNearest({0, 0, 0}, 10, 0.5f, buffer).empty());
    // Exactly at the maximum radius counts as within it.
    EXPECT_EQ(map.kNearest({0, 0, 0}, 10, 1.0f, buffer).size(), 1u);

    const PhotonMap big = randomMap(1000, 6);
    std::vector<PhotonNeighbor> large(5000);
    EXPECT_EQ(big.kNearest({0.5f, 0.5f, 0.5f}, 5000, 10.0f, large).size(), 1000u);
    EXPECT_THROW(big.kNearest({0, 0, 0}, 11, 1.0f, buffer), std::invalid_argument);
}

TEST(PhotonMapTest, AllPhotonsAtOnePoint) {
    PhotonMap map;
    for (int i = 0; i < 1000; ++i)
        map.push_back(Photon({0.25f, 0.5f, 0.75f}, {0, 0, 1}, RGB(), {0, 0, 1}));
    map.build();
    std::vector<PhotonNeighbor> buffer(50);
    KNearestResult r = map.kNearest({0.25f, 0.5f, 1.75f}, 50, 2.0f, buffer);
    ASSERT_EQ(r.size(), 50u);
    EXPECT_EQ(r.maxDistance2, 1.0f);
    size_t inRadius = 0;
    map.forEachInRadius({0.25f, 0.5f, 0.75f}, 0.0f, [&](uint32_t, float) { ++inRadius; });
    EXPECT_EQ(inRadius, 1000u);
}

TEST(PhotonMapTest, RejectsNonFinitePositions) {
    PhotonMap map = randomMap(100, 11);
    map.push_back(Photon({0, std::nanf(""), 0}, {0, 0, 1}, RGB(), {0, 0, 1}));
    EXPECT_THROW(map.build(), std::invalid_argument);
    EXPECT_FALSE(map.built());
}

TEST(PhotonMapTest, FillingAgainNeedsANewBuild) {
    PhotonMap map = randomMap(100, 8);
    EXPECT_TRUE(map.built());
    map.push_back(Photon({0, 0, 0}, {0, 0, 1}, RGB(), {0, 0, 1}));
    EXPECT_FALSE(map.built());
    std::vector<PhotonNeighbor> buffer(1);
    EXPECT_THROW(map.kNearest({0, 0, 0}, 1, 1.0f, buffer), std::logic_error);
    map.build();
    EXPECT_EQ(map.kNearest({0, 0, 0}, 1, 1.0f, buffer).maxDistance2, 0.0f);
}

TEST(PhotonMapTest, ConcurrentQueriesMatchSerialOnes) {
    const PhotonMap map = randomMap(50000, 9);
    constexpr int kQueries = 2000;
    std::vector<Vec3> points(kQueries);
    Rng rng(10, 0);
    for (Vec3& p : points) p = randomPoint(rng);
    std::vector<float> serial(kQueries), parallel(kQueries);
    std::vector<PhotonNeighbor> buffer(30);
    for (int i = 0; i < kQueries; ++i)
        serial[i] = map.kNearest(points[i], 30, 1.0f, buffer).maxDistance2;
    pm::parallelFor(kQueries, [&](size_t i) {
        std::vector<PhotonNeighbor> local(30);
        parallel[i] = map.kNearest(points[i], 30, 1.0f, local).maxDistance2;
    });
    EXPECT_EQ(serial, parallel);
}

}  // namespace
}  // namespace pm
