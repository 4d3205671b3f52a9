// The padded, scrambled Sobol' points of core/sobol.h, and Rng's prefix that serves them.
#include "core/sobol.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <set>
#include <vector>

#include "core/rng.h"

namespace pm {
namespace {

TEST(Sobol, ReverseBitsAndSecondDimension) {
    EXPECT_EQ(reverseBits(1u), 0x80000000u);
    EXPECT_EQ(reverseBits(0x0000f00du), 0xb00f0000u);
    // Sobol's second dimension: 1/2, 3/4, 1/4, 3/8 … (Joe and Kuo's first direction numbers).
    EXPECT_EQ(sobolSecond(0), 0u);
    EXPECT_EQ(sobolSecond(1), 0x80000000u);
    EXPECT_EQ(sobolSecond(2), 0xc0000000u);
    EXPECT_EQ(sobolSecond(3), 0x40000000u);
    EXPECT_EQ(sobolSecond(4), 0xa0000000u);
}

TEST(Sobol, OwenScrambleIsABijectionThatKeepsEveryPrefixBlock) {
    // A nested uniform scramble permutes [0, 2^32) so that numbers sharing their top k bits
    // still share them: on 2^8 inputs differing in their top 8 bits only, the top bytes of the
    // outputs are a permutation of 0 … 255, whatever the low bits.
    for (uint32_t seed : {0u, 1u, 0xdeadbeefu}) {
        std::set<uint32_t> top;
        for (uint32_t i = 0; i < 256; ++i)
            top.insert(owenScramble((i << 24) | 0x123456u, seed) >> 24);
        EXPECT_EQ(top.size(), 256u) << "seed " << seed;
        // Numbers with the same top byte keep one top byte.
        const uint32_t a = owenScramble(0x7f000001u, seed), b = owenScramble(0x7fffff00u, seed);
        EXPECT_EQ(a >> 24, b >> 24) << "seed " << seed;
    }
}

TEST(Sobol, EachPairOfTheFirst256PointsIsA02Net) {
    // For 2^8 points of a (0, 8, 2)-net in base 2, every elementary interval of area 2^-8
    // (2^a × 2^b cells with a + b = 8) holds exactly one point: checked for every pair of the
    // 16 dimensions, several pixels' seeds, and indices 256 … 511 (the sequence's second net).
    for (uint64_t seed : {uint64_t{1}, uint64_t{77}, uint64_t{123456789}}) {
        for (uint32_t first : {0u, 256u}) {
            std::vector<std::array<float, 16>> points(256);
            for (uint32_t i = 0; i < 256; ++i) paddedSobol(seed, first + i, points[i]);
            for (int d = 0; d < 16; d += 2)
                for (int a = 0; a <= 8; ++a) {
                    const int nx = 1 << a, ny = 1 << (8 - a);
                    std::vector<int> cells(256, 0);
                    for (const auto& p : points) {
                        const int cx = static_cast<int>(p[d] * static_cast<float>(nx));
                        const int cy = static_cast<int>(p[d + 1] * static_cast<float>(ny));
                        ASSERT_GE(p[d], 0.0f);
                        ASSERT_LT(p[d + 1], 1.0f);
                        ++cells[static_cast<size_t>(cy * nx + cx)];
                    }
                    for (int c = 0; c < 256; ++c)
                        ASSERT_EQ(cells[static_cast<size_t>(c)], 1)
                            << "seed " << seed << " dims " << d << ", " << d + 1 << " cells " << nx
                            << " x " << ny << " cell " << c;
                }
        }
    }
}

TEST(Sobol, PairsAndPixelsAreScrambledApart) {
    // Different pairs of one point, and one pair of different pixels, are different numbers;
    // over 4096 pixels the mean of each dimension of point 0 is 1/2 within 4.5 sigma
    // (σ = √(1/12 / 4096) = 0.0045).
    std::array<float, 16> u, v;
    paddedSobol(5, 3, u);
    paddedSobol(6, 3, v);
    for (int d = 0; d < 16; ++d) EXPECT_NE(u[d], v[d]) << d;
    for (int d = 2; d < 16; d += 2) EXPECT_NE(u[d], u[0]) << d;
    std::array<double, 16> mean{};
    for (uint64_t pixel = 0; pixel < 4096; ++pixel) {
        paddedSobol(streamId(9, pixel), 0, u);
        for (int d = 0; d < 16; ++d) mean[d] += u[d] / 4096.0;
    }
    for (int d = 0; d < 16; ++d) EXPECT_NEAR(mean[d], 0.5, 4.5 * std::sqrt(1.0 / 12 / 4096)) << d;
}

TEST(Sobol, RngServesItsPrefixThenItsOwnStream) {
    Rng plain(3, 4), prefixed(3, 4);
    const std::array<float, 3> values{0.25f, 0.5f, 0.75f};
    prefixed.setPrefix(values);
    for (float v : values) EXPECT_EQ(prefixed.uniform(), v);
    for (int i = 0; i < 10; ++i) EXPECT_EQ(prefixed.uniform(), plain.uniform());
    // A prefix longer than kMaxPrefix is cut there.
    std::vector<float> many(Rng::kMaxPrefix + 4, 0.125f);
    Rng cut(3, 4), reference(3, 4);
    cut.setPrefix(many);
    for (int i = 0; i < Rng::kMaxPrefix; ++i) EXPECT_EQ(cut.uniform(), 0.125f);
    EXPECT_EQ(cut.uniform(), reference.uniform());
}

}  // namespace
}  // namespace pm
