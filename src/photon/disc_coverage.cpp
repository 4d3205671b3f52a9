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
/// The rim test: probes evenly around a circle of this share of the radius.
constexpr int kRimProbes = 4;
constexpr float kRimFraction = 0.9f;

/// The probe through y: along −n across the slab within h of the plane through y.
Ray probeRay(Vec3 y, Vec3 n, float h) {
    Ray probe{y + n * h, -n, 0.0f};
    probe.tfar = 2.0f * h;
    return probe;
}

/// Whether a surface lies within h of the plane through y with normal n, facing within 60°
/// (the photons an estimate there may use).
bool probeCovered(const Scene& scene, Vec3 y, Vec3 n, float h) {
    SurfaceHit hit;
    return scene.intersect(probeRay(y, n, h), hit) && std::abs(dot(hit.ng, n)) >= kMinNormalCosine;
}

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
        covered += probeCovered(scene, x + (frame.s * a + frame.t * b) * radius, n, h) ? 1 : 0;
    }
    return static_cast<float>(std::max(covered, 1)) / kProbes;
}

float rimCheckedDiscCoverage(const Scene& scene, Vec3 x, Vec3 n, float radius, float thickness,
                             Rng& rng) {
    const Frame frame(n);
    const float phi = 2 * kPi * rng.uniform(), h = std::isfinite(thickness) ? thickness : radius;
    for (int k = 0; k < kRimProbes; ++k) {
        const float a = phi + 2 * kPi * static_cast<float>(k) / kRimProbes;
        const Vec3 y =
            x + (frame.s * std::cos(a) + frame.t * std::sin(a)) * (kRimFraction * radius);
        // Whether anything is there, by Embree's cheaper occlusion query: a face that crosses
        // the probe at a slant passes for the surface here (and the count is skipped, as
        // without coverage).
        if (!scene.occluded(probeRay(y, n, h)))
            return discCoverage(scene, x, n, radius, thickness, rng);
    }
    return 1.0f;
}

}  // namespace pm
