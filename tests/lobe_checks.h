// Checks every lobe of src/material/ must pass, written once for all of them: the directional
// albedo by deterministic quadrature of f |cos θ_i| over the sphere, the integral of the pdf,
// and Pearson's χ² goodness of fit of a lobe's sampler against its pdf (as pbrt-v4's and
// Mitsuba's BSDF tests: the sphere cut into equal-area bins in (cos θ, φ), the expected counts the
// pdf integrated over each bin, the samples' histogram compared with them).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "core/rng.h"
#include "core/sampling.h"
#include "material/bsdf.h"
#include "material/lobe.h"

namespace pm::test {

inline constexpr double kPiD = std::numbers::pi;

/// The unit direction of sphere coordinates z = cos θ in [−1, 1], φ in [0, 2π).
inline Vec3 sphereDirection(double z, double phi) {
    const double s = std::sqrt(std::max(0.0, 1 - z * z));
    return Vec3(static_cast<float>(s * std::cos(phi)), static_cast<float>(s * std::sin(phi)),
                static_cast<float>(z));
}

/// ∫ g(ω) dω over the sphere by the midpoint rule in (θ, φ), dω = sin θ dθ dφ: ntheta × nphi
/// cells, uniform in angle so that lobes peaked at a pole are resolved as well as elsewhere.
template <class G>
auto integrateSphere(G&& g, int ntheta, int nphi) {
    using T = decltype(g(Vec3()));
    T sum{};
    const double dTheta = kPiD / ntheta, dPhi = 2 * kPiD / nphi;
    for (int i = 0; i < ntheta; ++i) {
        const double theta = (i + 0.5) * dTheta, z = std::cos(theta);
        const float weight = static_cast<float>(std::sin(theta) * dTheta * dPhi);
        T row{};
        for (int j = 0; j < nphi; ++j) row += g(sphereDirection(z, (j + 0.5) * dPhi));
        sum += row * weight;
    }
    return sum;
}

/// The directional albedo ∫ f(ω_o, ω_i) |cos θ_i| dω_i per channel by integrateSphere on
/// 1000 × 720 cells: for lobes of α >= 0.1 (widths >= 0.05 rad, 15 cells) within 10⁻³ of
/// 4000 × 2880 cells.
template <class Lobe>
RGB quadratureAlbedo(const Lobe& lobe, Vec3 wo, TransportMode mode, int ntheta = 1000,
                     int nphi = 720) {
    return integrateSphere([&](Vec3 wi) { return lobe.f(wo, wi, mode) * std::abs(wi.z); }, ntheta,
                           nphi);
}

/// Q(a, x) = Γ(a, x) / Γ(a), the regularised upper incomplete gamma function: the series of
/// γ(a, x) below x = a + 1, Legendre's continued fraction for Γ(a, x) above (Lentz's method).
inline double upperIncompleteGamma(double a, double x) {
    if (x <= 0) return 1.0;
    const double logPrefix = a * std::log(x) - x - std::lgamma(a);
    if (x < a + 1) {
        double term = 1 / a, sum = term;
        for (int n = 1; n < 100000 && std::abs(term) > 1e-15 * std::abs(sum); ++n) {
            term *= x / (a + n);
            sum += term;
        }
        return 1 - sum * std::exp(logPrefix);
    }
    const double tiny = 1e-300;
    double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
    for (int n = 1; n < 100000; ++n) {
        const double an = -n * (n - a);
        b += 2;
        d = an * d + b;
        if (std::abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1 / d;
        const double delta = d * c;
        h *= delta;
        if (std::abs(delta - 1) < 1e-15) break;
    }
    return std::exp(logPrefix) * h;
}

struct Chi2Result {
    double pValue = 0;       ///< probability of a χ² at least this large if the sampler is right
    double successes = 0;    ///< fraction of sample() calls that returned a direction
    double pdfIntegral = 0;  ///< ∫ pdf dω over the sphere (the success probability if right)
    int degreesOfFreedom = 0;
};

/// Draws `samples` directions from lobe.sample(wo, ·) (its numbers from a seeded Rng) into a
/// kTheta × kPhi histogram over (θ, φ), and compares it with the counts the lobe's pdf
/// predicts: its integral over each bin, ∫ pdf sin θ dθ dφ, by a kSubTheta × kSubPhi midpoint
/// rule (bins uniform in θ, as pbrt-v4's tests, resolve lobes of α = 0.05 at the pole, where
/// equal-area bins would not). kSubTheta = 48: with 12 the rule missed 0.3% of a rough
/// dielectric's pdf just below the horizon at 80° and put 0.2% too much at the pole under
/// normal incidence, enough to fail the test with a correct sampler (200000 samples resolve
/// 0.03%). The calls that return no direction are one more bin, expected
/// N (1 − ∫ pdf). Bins expected below 5 are pooled (Mitsuba's chi2.py), so that the statistic
/// is χ²-distributed.
template <class Lobe>
Chi2Result chi2Test(const Lobe& lobe, Vec3 wo, TransportMode mode, uint64_t seed,
                    int samples = 200000) {
    constexpr int kTheta = 40, kPhi = 80, kSubTheta = 48, kSubPhi = 12;
    std::vector<double> observed(kTheta * kPhi + 1, 0.0), expected(kTheta * kPhi + 1, 0.0);
    auto bin = [&](Vec3 w) {
        const double theta = std::acos(std::clamp(static_cast<double>(w.z), -1.0, 1.0));
        double phi = std::atan2(static_cast<double>(w.y), static_cast<double>(w.x));
        if (phi < 0) phi += 2 * kPiD;
        const int i = std::min(kTheta - 1, static_cast<int>(theta / kPiD * kTheta));
        const int j = std::min(kPhi - 1, static_cast<int>(phi / (2 * kPiD) * kPhi));
        return i * kPhi + j;
    };
    Rng rng(seed, 77);
    int succeeded = 0;
    for (int n = 0; n < samples; ++n) {
        const float uc = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
        auto s = lobe.sample(wo, uc, Vec2(u1, u2), mode);
        if (s && s->pdf > 0) {
            observed[static_cast<size_t>(bin(s->wi))] += 1;
            ++succeeded;
        } else {
            observed.back() += 1;
        }
    }
    double total = 0;
    const double dTheta = kPiD / (kTheta * kSubTheta), dPhi = 2 * kPiD / (kPhi * kSubPhi);
    for (int i = 0; i < kTheta; ++i)
        for (int j = 0; j < kPhi; ++j) {
            double sum = 0;
            for (int a = 0; a < kSubTheta; ++a) {
                const double theta = (i * kSubTheta + a + 0.5) * dTheta;
                const double z = std::cos(theta), sinTheta = std::sin(theta);
                for (int b = 0; b < kSubPhi; ++b) {
                    const double phi = (j * kSubPhi + b + 0.5) * dPhi;
                    sum += lobe.pdf(wo, sphereDirection(z, phi), mode) * sinTheta;
                }
            }
            const double integral = sum * dTheta * dPhi;
            expected[static_cast<size_t>(i * kPhi + j)] = integral * samples;
            total += integral;
        }
    expected.back() = std::max(0.0, 1 - total) * samples;

    // Pool the bins of small expectation, in order of expectation, into one.
    std::vector<size_t> order(expected.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return expected[a] < expected[b]; });
    double chi2 = 0, pooledObserved = 0, pooledExpected = 0;
    int bins = 0;
    for (size_t k : order) {
        if (expected[k] < 5 || (pooledExpected > 0 && pooledExpected < 5)) {
            pooledObserved += observed[k];
            pooledExpected += expected[k];
            continue;
        }
        chi2 += (observed[k] - expected[k]) * (observed[k] - expected[k]) / expected[k];
        ++bins;
    }
    if (pooledExpected > 0) {
        chi2 +=
            (pooledObserved - pooledExpected) * (pooledObserved - pooledExpected) / pooledExpected;
        ++bins;
    } else if (pooledObserved > 0) {
        chi2 = std::numeric_limits<double>::infinity();  // samples where the pdf is 0
    }
    Chi2Result r;
    r.degreesOfFreedom = std::max(1, bins - 1);
    r.pValue = upperIncompleteGamma(r.degreesOfFreedom / 2.0, chi2 / 2);
    r.successes = static_cast<double>(succeeded) / samples;
    r.pdfIntegral = total;
    return r;
}

/// Mean photon power per channel after one Bsdf::scatter (the seed's Russian roulette) of a
/// photon of power 1 arriving from wo at a BSDF of this one lobe (normal +z), over `count`
/// photons, with the standard deviation of that mean.
struct RouletteMean {
    RGB mean, sigma;
};
template <class Lobe>
RouletteMean rouletteMean(const Lobe& lobe, Vec3 wo, uint64_t seed, int count = 400000) {
    const Vec3 up{0, 0, 1};
    Bsdf bsdf(Frame(up), up, wo, TransportMode::Importance);
    bsdf.add(lobe);
    Rng rng(seed, 5);
    double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
    for (int n = 0; n < count; ++n) {
        RGB power(1.0f);
        const float xi = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
        if (!bsdf.scatter(xi, Vec2(u1, u2), power)) continue;
        for (int c = 0; c < 3; ++c) {
            sum[c] += power[c];
            sum2[c] += double(power[c]) * power[c];
        }
    }
    RouletteMean r;
    for (int c = 0; c < 3; ++c) {
        const double m = sum[c] / count;
        r.mean[c] = static_cast<float>(m);
        r.sigma[c] = static_cast<float>(std::sqrt(std::max(0.0, sum2[c] / count - m * m) / count));
    }
    return r;
}

/// The significance each of `tests` χ² tests must pass for the family to fail with probability
/// 0.01 when every sampler is right (Šidák's correction, as Mitsuba's tests).
inline double sidakLevel(int tests) { return 1 - std::pow(0.99, 1.0 / tests); }

}  // namespace pm::test
