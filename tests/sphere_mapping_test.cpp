// Square–sphere maps (src/core/sphere_mapping.h): each inverts the other, the equal-area map
// preserves area (uniform points of the square land uniformly on the sphere, by χ²), and the
// conventions: the octahedral square's centre is +z, the equirectangular image's top row +y and
// its centre −z.
#include "core/sphere_mapping.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "chi_square.h"
#include "core/rng.h"
#include "core/sampling.h"

namespace pm {
namespace {

void expectNear(Vec3 a, Vec3 b, float tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

TEST(SphereMapping, EqualAreaRoundTrips) {
    Rng rng(5, 6);
    for (int i = 0; i < 10000; ++i) {
        const Vec2 p(rng.uniform(), rng.uniform());
        const Vec3 d = equalAreaSquareToSphere(p);
        ASSERT_NEAR(length(d), 1.0f, 1e-5f);
        const Vec2 q = equalAreaSphereToSquare(d);
        // The square's border folds onto itself (its edges meet on the southern hemisphere):
        // compare directions, not points.
        expectNear(equalAreaSquareToSphere(q), d, 1e-4f);
        if (std::abs(p.x - 0.5f) + std::abs(p.y - 0.5f) < 0.45f) {
            EXPECT_NEAR(q.x, p.x, 1e-4f);
            EXPECT_NEAR(q.y, p.y, 1e-4f);
        }
    }
    expectNear(equalAreaSquareToSphere({0.5f, 0.5f}), {0, 0, 1}, 1e-6f);
    expectNear(equalAreaSquareToSphere({0, 0}), {0, 0, -1}, 1e-6f);
    expectNear(equalAreaSquareToSphere({1, 0.5f}), {1, 0, 0}, 1e-6f);
    expectNear(equalAreaSquareToSphere({0.5f, 1}), {0, 1, 0}, 1e-6f);
}

TEST(SphereMapping, EqualAreaIsUniformOnTheSphere) {
    // Uniform points of the square, binned by (cos θ, φ): each bin of the sphere is an equal
    // solid angle, so each expects the same count.
    const int nz = 16, nphi = 32, n = 256000;
    std::vector<double> observed(nz * nphi, 0), expected(nz * nphi, double(n) / (nz * nphi));
    Rng rng(9, 10);
    for (int i = 0; i < n; ++i) {
        const Vec3 d = equalAreaSquareToSphere({rng.uniform(), rng.uniform()});
        const int iz = std::min(nz - 1, int((d.z + 1) * 0.5f * nz));
        float phi = std::atan2(d.y, d.x);
        if (phi < 0) phi += 2 * kPi;
        const int ip = std::min(nphi - 1, int(phi / (2 * kPi) * nphi));
        observed[size_t(iz * nphi + ip)] += 1;
    }
    const test::ChiSquare c = test::chiSquare(observed, expected);
    EXPECT_GT(c.pValue, 1e-3) << "χ² " << c.statistic << " on " << c.dof << " degrees of freedom";
}

TEST(SphereMapping, EquirectangularRoundTripsAndFacesMinusZ) {
    Rng rng(11, 12);
    for (int i = 0; i < 10000; ++i) {
        const Vec2 p(rng.uniform(), 0.001f + 0.998f * rng.uniform());
        const Vec3 d = equirectangularToSphere(p);
        ASSERT_NEAR(length(d), 1.0f, 1e-5f);
        const Vec2 q = sphereToEquirectangular(d);
        EXPECT_NEAR(q.x, p.x, 1e-4f);
        EXPECT_NEAR(q.y, p.y, 1e-4f);
    }
    expectNear(equirectangularToSphere({0.5f, 0.5f}), {0, 0, -1}, 1e-6f);
    expectNear(equirectangularToSphere({0.75f, 0.5f}), {1, 0, 0}, 1e-6f);
    expectNear(equirectangularToSphere({0.3f, 0}), {0, 1, 0}, 1e-6f);
    expectNear(equirectangularToSphere({0.3f, 1}), {0, -1, 0}, 1e-6f);
}

}  // namespace
}  // namespace pm
