#include "core/piecewise_constant.h"

#include <algorithm>
#include <cmath>

namespace pm {
namespace {

constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

}  // namespace

PiecewiseConstant1D::PiecewiseConstant1D(std::span<const float> f) { build(f); }
PiecewiseConstant1D::PiecewiseConstant1D(std::span<const double> f) { build(f); }

template <class T>
void PiecewiseConstant1D::build(std::span<const T> f) {
    const size_t n = std::max<size_t>(f.size(), 1);
    cdf_.assign(n + 1, 0.0);
    // Sums in double: a 4k × 2k image has 8M texels, beyond a float's exact integers.
    double sum = 0;
    for (size_t i = 0; i < f.size(); ++i) {
        const double v = std::abs(static_cast<double>(f[i]));
        sum += std::isfinite(v) ? v : 0.0;
        cdf_[i + 1] = sum;
    }
    integral_ = sum / static_cast<double>(n);
    if (sum > 0 && std::isfinite(sum)) {
        for (double& c : cdf_) c /= sum;
    } else {
        for (size_t i = 0; i <= n; ++i) cdf_[i] = static_cast<double>(i) / static_cast<double>(n);
    }
    cdf_[n] = 1.0;
    if (n > kGuided && n < (size_t{1} << 31)) {
        guide_.resize(n + 1);
        size_t i = 0;
        for (size_t k = 0; k <= n; ++k) {
            while (i < cdf_.size() && bucket(cdf_[i]) < k) ++i;
            guide_[k] = static_cast<uint32_t>(i);
        }
    }
}

size_t PiecewiseConstant1D::bucket(double x) const {
    const size_t n = size();
    const double c = x * static_cast<double>(n);
    if (!(c >= 0)) return 0;  // and NaN
    return c < static_cast<double>(n - 1) ? static_cast<size_t>(c) : n - 1;
}

size_t PiecewiseConstant1D::sampleDiscrete(float& u) const {
    // The last i with cdf_[i] <= u: cells of zero probability have no width and are skipped.
    const double du = u;
    const size_t n = size();
    // b is monotonic: cells before guide_[b(u)] end at or below u, the one at guide_[b(u) + 1]
    // above it.
    auto first = cdf_.begin(), last = cdf_.end();
    if (!guide_.empty()) {
        const size_t k = bucket(du);
        last = first + guide_[k + 1];
        first += guide_[k];
    }
    size_t i = static_cast<size_t>(std::upper_bound(first, last, du) - cdf_.begin());
    i = std::clamp<size_t>(i, 1, n) - 1;
    const double width = cdf_[i + 1] - cdf_[i];
    u = width > 0 ? std::min(static_cast<float>((du - cdf_[i]) / width), kOneMinusEpsilon) : 0.0f;
    return i;
}

float PiecewiseConstant1D::sample(float u, float* pdf, size_t* cell) const {
    const size_t i = sampleDiscrete(u);
    const auto n = static_cast<float>(size());
    if (pdf) *pdf = cellProbability(i) * n;
    if (cell) *cell = i;
    return std::min((static_cast<float>(i) + u) / n, kOneMinusEpsilon);
}

float PiecewiseConstant1D::cellProbability(size_t i) const {
    return static_cast<float>(cdf_[i + 1] - cdf_[i]);
}

float PiecewiseConstant1D::pdf(float x) const {
    const auto n = static_cast<float>(size());
    const auto i = static_cast<size_t>(std::clamp(x * n, 0.0f, n - 1));
    return cellProbability(i) * n;
}

PiecewiseConstant2D::PiecewiseConstant2D(std::span<const float> f, size_t nx, size_t ny)
    : nx_(nx), ny_(ny) {
    std::vector<float> rows(ny);
    conditional_.reserve(ny);
    for (size_t y = 0; y < ny; ++y) {
        conditional_.emplace_back(f.subspan(y * nx, nx));
        rows[y] = static_cast<float>(conditional_.back().integral());
    }
    marginal_ = PiecewiseConstant1D(rows);
}

Vec2 PiecewiseConstant2D::sample(Vec2 u, float* pdf, size_t* column, size_t* row) const {
    float pdfY = 0, pdfX = 0;
    size_t y = 0, x = 0;
    const float sy = marginal_.sample(u.y, &pdfY, &y);
    const float sx = conditional_[y].sample(u.x, &pdfX, &x);
    if (pdf) *pdf = pdfX * pdfY;
    if (column) *column = x;
    if (row) *row = y;
    return {sx, sy};
}

float PiecewiseConstant2D::cellPdf(size_t column, size_t row) const {
    return marginal_.cellProbability(row) * conditional_[row].cellProbability(column) *
           static_cast<float>(nx_ * ny_);
}

float PiecewiseConstant2D::pdf(Vec2 p) const {
    const auto cell = [](float v, size_t n) {
        const auto fn = static_cast<float>(n);
        return static_cast<size_t>(std::clamp(v * fn, 0.0f, fn - 1));
    };
    return cellPdf(cell(p.x, nx_), cell(p.y, ny_));
}

}  // namespace pm
