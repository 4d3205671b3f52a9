// Piecewise-constant distributions (src/core/piecewise_constant.h): the samplers against their
// pdfs by χ², the pdfs' normalisation, zero cells never drawn, the uniform fallback.
#include "core/piecewise_constant.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "chi_square.h"
#include "core/rng.h"

namespace pm {
namespace {

TEST(PiecewiseConstant, OneDimensionalSamplesFollowTheTable) {
    const std::vector<float> f = {1, 0, 3, 0.5f, 0, 2, 7, 0.25f};
    const PiecewiseConstant1D d(f);
    EXPECT_NEAR(d.integral(), 13.75 / 8, 1e-9);
    // 16 bins of half a cell: the density is constant within each.
    const int bins = 16, n = 200000;
    std::vector<double> observed(bins, 0), expected(bins, 0);
    Rng rng(1, 2);
    for (int i = 0; i < n; ++i) {
        float pdf = 0;
        size_t cell = 0;
        const float x = d.sample(rng.uniform(), &pdf, &cell);
        ASSERT_GE(x, 0.0f);
        ASSERT_LT(x, 1.0f);
        ASSERT_NE(f[cell], 0.0f) << "a cell of zero weight was drawn";
        EXPECT_EQ(pdf, d.pdf(x));
        observed[static_cast<size_t>(x * bins)] += 1;
    }
    double total = 0;
    for (int b = 0; b < bins; ++b) {
        expected[size_t(b)] = n * d.pdf((b + 0.5f) / bins) / bins;
        total += d.pdf((b + 0.5f) / bins) / bins;
    }
    EXPECT_NEAR(total, 1.0, 1e-6);
    const test::ChiSquare c = test::chiSquare(observed, expected);
    EXPECT_GT(c.pValue, 1e-3) << "χ² " << c.statistic << " on " << c.dof << " degrees of freedom";
}

TEST(PiecewiseConstant, DiscreteChoiceLeavesAUniformRemainder) {
    const std::vector<float> f = {1, 3};
    const PiecewiseConstant1D d(f);
    float u = 0.125f;  // a quarter of the first cell's share (1/4)
    EXPECT_EQ(d.sampleDiscrete(u), 0u);
    EXPECT_NEAR(u, 0.5f, 1e-6f);
    u = 0.625f;  // half way through the second cell's [1/4, 1)
    EXPECT_EQ(d.sampleDiscrete(u), 1u);
    EXPECT_NEAR(u, 0.5f, 1e-6f);
    EXPECT_NEAR(d.cellProbability(1), 0.75f, 1e-7f);
}

TEST(PiecewiseConstant, GuidedSearchFindsTheCellOfTheWholeSearch) {
    // Tables above the guide's threshold: the cell drawn for u is the last whose cumulative
    // probability is ≤ u, as a search of the whole table (here over a cdf summed the same way)
    // finds it; u at every cell boundary and the floats either side of it, and random u.
    Rng rng(11, 5);
    for (size_t n : {65u, 1000u, 4097u}) {
        for (int pattern = 0; pattern < 4; ++pattern) {
            std::vector<float> f(n);
            for (size_t i = 0; i < n; ++i) {
                const float r = rng.uniform();
                f[i] = pattern == 0   ? r
                       : pattern == 1 ? (r < 0.8f ? 0.0f : r)        // mostly empty cells
                       : pattern == 2 ? (i == n / 3 ? 1e6f : 1e-3f)  // one spike
                                      : std::pow(0.9f, static_cast<float>(i % 200));
            }
            const PiecewiseConstant1D d(f);
            std::vector<double> cdf(n + 1, 0.0);
            for (size_t i = 0; i < n; ++i) cdf[i + 1] = cdf[i] + static_cast<double>(f[i]);
            for (double& c : cdf) c /= cdf[n];
            cdf[n] = 1.0;
            std::vector<float> us{0.0f, 0x1.fffffep-1f};
            for (size_t i = 1; i < n; ++i) {
                const auto c = static_cast<float>(cdf[i]);
                us.insert(us.end(), {c, std::nextafter(c, 0.0f), std::nextafter(c, 1.0f)});
            }
            for (int k = 0; k < 2000; ++k) us.push_back(rng.uniform());
            for (float u : us) {
                if (!(u >= 0.0f && u < 1.0f)) continue;
                const auto whole = static_cast<size_t>(
                    std::upper_bound(cdf.begin(), cdf.end(), static_cast<double>(u)) - cdf.begin());
                const size_t expected = std::clamp<size_t>(whole, 1, n) - 1;
                float v = u;
                ASSERT_EQ(d.sampleDiscrete(v), expected)
                    << "n " << n << " pattern " << pattern << " u " << u;
            }
        }
    }
}

TEST(PiecewiseConstant, AllZeroIsUniform) {
    const std::vector<float> f = {0, 0, 0, 0};
    const PiecewiseConstant1D d(f);
    EXPECT_EQ(d.integral(), 0.0);
    EXPECT_FLOAT_EQ(d.pdf(0.3f), 1.0f);
    EXPECT_NEAR(d.sample(0.6f), 0.6f, 1e-6f);
}

TEST(PiecewiseConstant, TwoDimensionalSamplesFollowTheTable) {
    // 6 × 4 cells, one row and one column black.
    const size_t nx = 6, ny = 4;
    std::vector<float> f(nx * ny);
    Rng values(7, 8);
    for (size_t i = 0; i < f.size(); ++i) f[i] = values.uniform() * 4;
    for (size_t x = 0; x < nx; ++x) f[2 * nx + x] = 0;
    for (size_t y = 0; y < ny; ++y) f[y * nx + 4] = 0;
    const PiecewiseConstant2D d(f, nx, ny);
    const int n = 240000;
    std::vector<double> observed(nx * ny, 0), expected(nx * ny, 0);
    Rng rng(3, 4);
    for (int i = 0; i < n; ++i) {
        float pdf = 0;
        size_t column = 0, row = 0;
        const Vec2 p = d.sample({rng.uniform(), rng.uniform()}, &pdf, &column, &row);
        ASSERT_EQ(column, static_cast<size_t>(p.x * nx));
        ASSERT_EQ(row, static_cast<size_t>(p.y * ny));
        EXPECT_FLOAT_EQ(pdf, d.pdf(p));
        observed[row * nx + column] += 1;
    }
    double sum = 0;
    for (float v : f) sum += v;
    for (size_t i = 0; i < f.size(); ++i) expected[i] = n * f[i] / sum;
    // The cells' pdfs integrate to 1 over the square.
    double total = 0;
    for (size_t y = 0; y < ny; ++y)
        for (size_t x = 0; x < nx; ++x) total += d.cellPdf(x, y) / double(nx * ny);
    EXPECT_NEAR(total, 1.0, 1e-6);
    const test::ChiSquare c = test::chiSquare(observed, expected);
    EXPECT_GT(c.pValue, 1e-3) << "χ² " << c.statistic << " on " << c.dof << " degrees of freedom";
    EXPECT_EQ(observed[2 * nx + 1], 0.0);
    EXPECT_EQ(observed[1 * nx + 4], 0.0);
}

}  // namespace
}  // namespace pm
