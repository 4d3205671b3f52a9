// Sharing a photon budget among lights (Jensen: "more photons from brighter lights").
#pragma once

#include <cstdint>
#include <vector>

namespace pm {

/// Splits `total` photons in proportion to `weights` (largest remainders, so the counts sum to
/// `total` exactly). Lights of weight 0 get none.
std::vector<int64_t> splitPhotonBudget(int64_t total, const std::vector<double>& weights);

}  // namespace pm
