// A light's photon emission over cells with chosen probabilities (importance-driven emission,
// photon/emission_pilot.h chooses them): each photon carries the ratio of the uniform density
// to the actual one, Φ_photon = Φ_light / n_e · (cells_objects / cells_total) · (1 / n) / p_cell
// (Jensen eqs. 1 and 2 with the importance weight: an unbiased change of density).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/piecewise_constant.h"
#include "photon/projection_map.h"

namespace pm {

/// A light's emission cells, each a projection-map cell (its sample u) times a cell of the
/// light's second sample v (the position on the environment's disc; one cell for lights whose
/// photons' direction alone decides where they go), with their selection probabilities.
class EmissionGuide {
  public:
    /// Uniform over the cells: what the pilot samples.
    EmissionGuide(const ProjectionMap& map, int vResolution);
    /// Number of cells.
    size_t cells() const { return count_; }
    /// Sets the cells' probabilities to uniformShare / cells + (1 − uniformShare) · w_c / Σ w
    /// (uniform if Σ w = 0).
    void setImportance(std::span<const double> weights, double uniformShare);
    /// The probability of drawing `cell`.
    double probability(size_t cell) const;
    /// A photon's importance factor when drawn from `cell`: (1 / cells) / p_cell.
    float weight(size_t cell) const;
    /// Adds `amount` to `credit` (one entry per cell) at the cell and, evenly, at its
    /// neighbours in the position grid: a few photons per cell find a window through some
    /// cells only, and those beside them see it too.
    void addCredit(std::vector<double>& credit, size_t cell, double amount) const;
    /// Each cell's sum of `values` over it and its neighbours in the position grid.
    std::vector<double> neighbourhoodSums(std::span<const double> values) const;
    /// A cell drawn by u0 and uniform samples within it from (u1, u2) and (v1, v2).
    struct Sample {
        size_t cell;
        float s1, s2;  ///< the light's direction sample u (Light::emit)
        float v1, v2;  ///< its position sample v
        float weight;  ///< (1 / cells) / p_cell: the photon's importance factor
    };
    Sample sample(float u0, float u1, float u2, float v1, float v2) const;

  private:
    /// The cell and its neighbours in the position grid (up to 3 × 3) into cells; their number.
    int neighbourhood(size_t cell, std::array<size_t, 9>& cells) const;

    const ProjectionMap* map_;
    int vResolution_;
    size_t count_ = 0;
    PiecewiseConstant1D cells_;  ///< the cells' probabilities (one uniform cell when count_ = 0)
};

}  // namespace pm
