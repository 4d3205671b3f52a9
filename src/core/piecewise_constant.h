// Piecewise-constant densities on [0, 1) and [0, 1)² built from tabulated non-negative values,
// sampled by inverting their CDFs (pbrt-v4 PiecewiseConstant1D / 2D): the environment map's
// texels, the pixel filters' tables, an emitter's triangles and cells. The inversion is
// continuous and monotone in u, so a stratified u stays stratified.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/vec2.h"

namespace pm {

class PiecewiseConstant1D {
  public:
    PiecewiseConstant1D() = default;
    /// n = f.size() ≥ 1 cells of width 1/n; the density of cell i is |f_i| / mean |f|. Where
    /// every value is 0 (or the sum is not finite) the density is uniform.
    explicit PiecewiseConstant1D(std::span<const float> f);
    /// The same from doubles (the sums are in double either way).
    explicit PiecewiseConstant1D(std::span<const double> f);

    size_t size() const { return cdf_.size() - 1; }
    /// ∫₀¹ |f|: the mean of the tabulated magnitudes (before a uniform fallback: 0 then).
    double integral() const { return integral_; }
    /// x in [0, 1) with density pdf(x) for u in [0, 1); `cell` receives its cell.
    float sample(float u, float* pdf = nullptr, size_t* cell = nullptr) const;
    /// The cell that u falls in by probability, with u rescaled to [0, 1) within it: a discrete
    /// choice that leaves the rest of u for a second decision.
    size_t sampleDiscrete(float& u) const;
    /// Probability of cell i (its share of the total).
    float cellProbability(size_t i) const;
    /// The density at x ∈ [0, 1) (cellProbability · n).
    float pdf(float x) const;

  private:
    /// n + 1 entries from cdf_[0] = 0 to cdf_[n] = 1; cell i has probability cdf_[i+1] − cdf_[i]
    /// (in double: the only copy of the table, exact enough for millions of cells).
    std::vector<double> cdf_{0.0, 1.0};
    double integral_ = 0;
    /// A guide table (Chen and Asau 1974's cutpoints), for more than kGuided cells: with
    /// b(x) = min(⌊x n⌋, n − 1), guide_[k] is the first i with b(cdf_[i]) ≥ k, so the search
    /// for u stays within [guide_[b(u)], guide_[b(u) + 1]]: a cell or two instead of log₂ n
    /// cache misses over an environment map's table, and the same cell as the whole search.
    static constexpr size_t kGuided = 64;
    std::vector<uint32_t> guide_;
    size_t bucket(double x) const;
    template <class T>
    void build(std::span<const T> f);
};

/// A density on [0, 1)² from a table of nx × ny values (row y, column x at f[y·nx + x]):
/// y from the rows' marginal, then x from that row's conditional.
class PiecewiseConstant2D {
  public:
    PiecewiseConstant2D() = default;
    PiecewiseConstant2D(std::span<const float> f, size_t nx, size_t ny);

    size_t width() const { return nx_; }
    size_t height() const { return ny_; }
    /// ∫∫ |f| over [0, 1)²: the mean of the table.
    double integral() const { return marginal_.integral(); }
    /// (x, y) in [0, 1)² with density pdf(x, y); `cell` receives (column, row).
    Vec2 sample(Vec2 u, float* pdf = nullptr, size_t* column = nullptr,
                size_t* row = nullptr) const;
    /// The density at p ∈ [0, 1)².
    float pdf(Vec2 p) const;
    /// The density on cell (column, row): its probability times nx · ny.
    float cellPdf(size_t column, size_t row) const;

  private:
    size_t nx_ = 0, ny_ = 0;
    std::vector<PiecewiseConstant1D> conditional_;  ///< per row
    PiecewiseConstant1D marginal_;                  ///< over rows, from the rows' integrals
};

}  // namespace pm
