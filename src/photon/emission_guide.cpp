#include "photon/emission_guide.h"

#include <algorithm>
#include <array>

namespace pm {

EmissionGuide::EmissionGuide(const ProjectionMap& map, int vResolution)
    : map_(&map), vResolution_(vResolution) {
    const size_t n = static_cast<size_t>(map.cellsOccupied()) * static_cast<size_t>(vResolution) *
                     static_cast<size_t>(vResolution);
    setImportance(std::vector<double>(n, 0.0), 1.0);
}

void EmissionGuide::setImportance(std::span<const double> weights, double uniformShare) {
    const size_t n = weights.size();
    double total = 0;
    for (double w : weights) total += w;
    if (!(total > 0)) uniformShare = 1;
    std::vector<double> p(n);
    for (size_t c = 0; c < n; ++c)
        p[c] = uniformShare / static_cast<double>(n) +
               (uniformShare < 1 ? (1 - uniformShare) * weights[c] / total : 0.0);
    count_ = n;
    cells_ = PiecewiseConstant1D(p);
}

double EmissionGuide::probability(size_t cell) const { return cells_.cellProbability(cell); }

float EmissionGuide::weight(size_t cell) const {
    return static_cast<float>(1.0 / (static_cast<double>(cells()) * probability(cell)));
}

int EmissionGuide::neighbourhood(size_t cell, std::array<size_t, 9>& cells) const {
    if (vResolution_ == 1) {
        cells[0] = cell;
        return 1;
    }
    const auto v = static_cast<size_t>(vResolution_);
    const size_t base = cell - cell % (v * v), j = cell % (v * v);
    const int column = static_cast<int>(j % v), row = static_cast<int>(j / v);
    int n = 0;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            const int x = column + dx, y = row + dy;
            if (x >= 0 && y >= 0 && x < vResolution_ && y < vResolution_)
                cells[static_cast<size_t>(n++)] =
                    base + static_cast<size_t>(y) * v + static_cast<size_t>(x);
        }
    return n;
}

void EmissionGuide::addCredit(std::vector<double>& credit, size_t cell, double amount) const {
    std::array<size_t, 9> cells{};
    const int n = neighbourhood(cell, cells);
    for (int i = 0; i < n; ++i) credit[cells[static_cast<size_t>(i)]] += amount / n;
}

std::vector<double> EmissionGuide::neighbourhoodSums(std::span<const double> values) const {
    std::vector<double> sums(values.size(), 0.0);
    std::array<size_t, 9> cells{};
    for (size_t c = 0; c < values.size(); ++c) {
        const int n = neighbourhood(c, cells);
        for (int i = 0; i < n; ++i) sums[c] += values[cells[static_cast<size_t>(i)]];
    }
    return sums;
}

EmissionGuide::Sample EmissionGuide::sample(float u0, float u1, float u2, float v1,
                                            float v2) const {
    // Cells of probability 0 are never chosen (PiecewiseConstant1D: their interval is empty).
    const size_t c = cells_.sampleDiscrete(u0);
    Sample s{};
    s.cell = c;
    s.weight = weight(c);
    const size_t vCells = static_cast<size_t>(vResolution_) * static_cast<size_t>(vResolution_);
    map_->sampleCell(c / vCells, u1, u2, s.s1, s.s2);
    const size_t j = c % vCells;
    const float inv = 1.0f / static_cast<float>(vResolution_);
    // The v cell's column and row (integers), then the sample within it.
    const size_t column = j % static_cast<size_t>(vResolution_);
    const size_t row = j / static_cast<size_t>(vResolution_);
    s.v1 = std::min((static_cast<float>(column) + v1) * inv, 1.0f - 0x1p-24f);
    s.v2 = std::min((static_cast<float>(row) + v2) * inv, 1.0f - 0x1p-24f);
    return s;
}

}  // namespace pm
