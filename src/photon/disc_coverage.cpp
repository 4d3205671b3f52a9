#include "photon/disc_coverage.h"

#include <algorithm>
#include <cmath>

#include "core/frame.h"
#include "core/sampling.h"
#include "scene/scene.h"

namespace pm {
namespace {

constexpr int kProbeSide = 6;  ///< a 6 × 6 grid of strata over the disc
constexpr int kProbes = kProbeSide * kProbeSide;
/// A surface whose normal makes a cosine below this with n would not give the estimate
/// photons (EstimateOptions::minNormalCosine's default).
constexpr float kMinNormalCosine = 0.5f;

}  // namespace

float discCoverage(const Scene& scene, Vec3 x, Vec3 n, float radius, float thickness, Rng& rng) {
    // An unbounded slab would count surfaces far above or below: bound it by the disc.
    const float h = std::isfinite(thickness) ? thickness : radius;
    const Frame frame(n);
    int covered = 0;
    constexpr float kStratum = 1.0f / kProbeSide;
    for (int i = 0; i < kProbes; ++i) {
        // A point of the i-th stratum of the square, mapped to the disc with equal areas.
        const int column = i % kProbeSide, row = i / kProbeSide;
        const float u1 = rng.uniform(), u2 = rng.uniform();
        float a, b;
        sampleConcentricDisk((static_cast<float>(column) + u1) * kStratum,
                             (static_cast<float>(row) + u2) * kStratum, a, b);
        const Vec3 y = x + (frame.s * a + frame.t * b) * radius;
        Ray probe{y + n * h, -n, 0.0f};
        probe.tfar = 2.0f * h;
        SurfaceHit hit;
        if (scene.intersect(probe, hit) && std::abs(dot(hit.ng, n)) >= kMinNormalCosine) ++covered;
    }
    return static_cast<float>(std::max(covered, 1)) / kProbes;
}

}  // namespace pm
