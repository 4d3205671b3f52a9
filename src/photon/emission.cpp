#include "photon/emission.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "core/error.h"

namespace pm {

std::vector<int64_t> splitPhotonBudget(int64_t total, const std::vector<double>& weights) {
    std::vector<int64_t> counts(weights.size(), 0);
    double sum = std::accumulate(weights.begin(), weights.end(), 0.0);
    if (!std::isfinite(sum))
        throw Error("the lights' powers add up to more than can be represented (" +
                    std::to_string(sum) + " W)");
    if (sum <= 0 || total <= 0) return counts;
    std::vector<std::pair<double, size_t>> remainders;
    int64_t given = 0;
    for (size_t i = 0; i < weights.size(); ++i) {
        double exact = static_cast<double>(total) * weights[i] / sum;
        counts[i] = static_cast<int64_t>(std::floor(exact));
        given += counts[i];
        if (weights[i] > 0) remainders.emplace_back(exact - std::floor(exact), i);
    }
    std::stable_sort(remainders.begin(), remainders.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    for (size_t j = 0; given < total && j < remainders.size(); ++j, ++given)
        ++counts[remainders[j].second];
    return counts;
}

}  // namespace pm
