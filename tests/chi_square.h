// Pearson's χ² goodness-of-fit test of a sampler's histogram against the counts its pdf
// predicts (as Mitsuba's and pbrt-v4's sampler tests): cells expecting fewer than 5 samples are
// pooled, and the p-value comes from the Wilson–Hilferty cube-root normal approximation of the
// χ² distribution (accurate to a few per cent in p for the hundreds of degrees of freedom
// used here).
#pragma once

#include <cmath>
#include <vector>

namespace pm::test {

struct ChiSquare {
    double statistic = 0;
    int dof = 0;
    double pValue = 1;
};

inline ChiSquare chiSquare(const std::vector<double>& observed,
                           const std::vector<double>& expected) {
    ChiSquare r;
    double pooledObserved = 0, pooledExpected = 0;
    int cells = 0;
    auto add = [&](double o, double e) {
        r.statistic += (o - e) * (o - e) / e;
        ++cells;
    };
    for (size_t i = 0; i < observed.size(); ++i) {
        if (expected[i] < 5) {
            pooledObserved += observed[i];
            pooledExpected += expected[i];
            if (pooledExpected >= 5) {
                add(pooledObserved, pooledExpected);
                pooledObserved = pooledExpected = 0;
            }
        } else {
            add(observed[i], expected[i]);
        }
    }
    // Samples in cells of (nearly) zero expectation fail the test outright.
    if (pooledExpected > 0)
        add(pooledObserved, pooledExpected);
    else if (pooledObserved > 0)
        r.statistic += 1e30;
    r.dof = cells - 1;
    if (r.dof < 1) return r;
    const double k = r.dof;
    const double z = (std::cbrt(r.statistic / k) - (1 - 2 / (9 * k))) / std::sqrt(2 / (9 * k));
    r.pValue = 0.5 * std::erfc(z / std::sqrt(2.0));
    return r;
}

}  // namespace pm::test
