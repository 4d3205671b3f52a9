// The thin dielectric lobe (src/material/thin_dielectric.h): the interreflections' closed form,
// energy conservation at every angle, and its two branches.
#include "material/thin_dielectric.h"

#include <gtest/gtest.h>

#include <cmath>

#include "material/fresnel.h"

namespace pm {
namespace {

TEST(ThinDielectric, ReflectanceSumsTheInterreflections) {
    const ThinDielectricLobe lobe{1.5f};
    // Normal incidence: R = 0.04 and R' = R + T² R / (1 − R²) = 2R / (1 + R).
    EXPECT_NEAR(lobe.reflectance(1), 2 * 0.04f / 1.04f, 1e-6f);
    // The series R + T² R (1 + R² + R⁴ + ...), summed by hand to 50 terms, at 60°.
    const float r = fresnelDielectric(0.5f, 1.5f), t = 1 - r;
    float series = r, bounce = t * t * r;
    for (int i = 0; i < 50; ++i, bounce *= r * r) series += bounce;
    EXPECT_NEAR(lobe.reflectance(0.5f), series, 1e-6f);
    EXPECT_EQ(lobe.reflectance(0), 1.0f);  // grazing: everything reflects
}

TEST(ThinDielectric, BranchesConserveEnergyAndPassStraightThrough) {
    const ThinDielectricLobe lobe{1.33f};
    for (float c : {0.05f, 0.3f, 0.7f, 1.0f}) {
        const Vec3 wo{std::sqrt(1 - c * c), 0, c};
        const SpecularBranches b = lobe.branches(wo, TransportMode::Radiance);
        ASSERT_EQ(b.count, 2);
        EXPECT_NEAR(b.branch[0].weight.r + b.branch[1].weight.r, 1.0f, 1e-6f);
        EXPECT_NEAR(b.branch[0].wi.z, c, 1e-6f);      // the mirror direction
        EXPECT_NEAR(b.branch[1].wi.x, -wo.x, 1e-6f);  // −ω_o: no refraction, no 1/η²
        EXPECT_NEAR(b.branch[1].wi.z, -c, 1e-6f);
        EXPECT_EQ(lobe.albedo(wo, TransportMode::Radiance), RGB(1.0f));
        // The sampler takes reflection with probability R', weight 1 either way.
        auto refl = lobe.sample(wo, 0.5f * lobe.reflectance(c), Vec2(), TransportMode::Radiance);
        auto tran =
            lobe.sample(wo, 0.5f + 0.5f * lobe.reflectance(c), Vec2(), TransportMode::Importance);
        ASSERT_TRUE(refl && tran);
        EXPECT_GT(refl->wi.z, 0);
        EXPECT_LT(tran->wi.z, 0);
        EXPECT_EQ(refl->weight, RGB(1.0f));
        EXPECT_NEAR(refl->pdf, lobe.reflectance(c), 1e-6f);
        EXPECT_NEAR(tran->pdf, 1 - lobe.reflectance(c), 1e-6f);
    }
}

}  // namespace
}  // namespace pm
