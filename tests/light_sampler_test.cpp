// The light sampler: every light when there are few, else one per shading point by power.
#include "scene/light_sampler.h"

#include <gtest/gtest.h>

#include <utility>
#include <vector>

namespace pm {
namespace {

TEST(LightSampler, ChoosesInProportionToPowerAndNeverADarkLight) {
    // Channel-average powers 1, 0, 3: probabilities 1/4, 0, 3/4. u swept over [0, 1) in N steps:
    // each light's share of the steps is its probability within 1 / N.
    const std::vector<Light> lights{Light::point(Vec3(0, 0, 0), RGB(1)),
                                    Light::point(Vec3(1, 0, 0), RGB(0)),
                                    Light::point(Vec3(2, 0, 0), RGB(1, 4, 4))};
    const LightSampler sampler(lights);
    const float expected[3] = {0.25f, 0.0f, 0.75f};
    const int n = 100000;
    int count[3] = {0, 0, 0};
    for (int i = 0; i < n; ++i) {
        float pmf = 0;
        const int l = sampler.sample((i + 0.5f) / n, pmf);
        ASSERT_GE(l, 0);
        ASSERT_FLOAT_EQ(pmf, expected[l]);
        ++count[l];
    }
    EXPECT_NEAR(count[0] / double(n), 0.25, 1.0 / n);
    EXPECT_EQ(count[1], 0);
    EXPECT_NEAR(count[2] / double(n), 0.75, 1.0 / n);
    // The top of the unit interval still picks a light with a share.
    float pmf = 0;
    EXPECT_EQ(sampler.sample(1.0f - 0x1p-24f, pmf), 2);
}

TEST(LightSampler, AFewLightsAreAllSampledManyOneByPower) {
    std::vector<Light> lights;
    for (int i = 0; i < 3; ++i) lights.push_back(Light::point(Vec3(i, 0, 0), RGB(i)));
    std::vector<std::pair<int, float>> seen;
    LightSampler(lights).forEachSample(0.3f, [&](int i, float pmf) { seen.emplace_back(i, pmf); });
    // Light 0 emits nothing: the other two, each with pmf 1.
    EXPECT_EQ(seen, (std::vector<std::pair<int, float>>{{1, 1.0f}, {2, 1.0f}}));
    while (lights.size() <= LightSampler::kSampleAllUpTo)
        lights.push_back(Light::point(Vec3(0, 1, 0), RGB(1)));
    const LightSampler many(lights);
    seen.clear();
    many.forEachSample(0.3f, [&](int i, float pmf) { seen.emplace_back(i, pmf); });
    ASSERT_EQ(seen.size(), 1u);
    EXPECT_EQ(seen[0].second, many.pmf(seen[0].first));
    EXPECT_LT(many.pmf(seen[0].first), 1.0f);
}

TEST(LightSampler, NoLightThatEmitsGivesNone) {
    const LightSampler sampler(std::vector<Light>{Light::point(Vec3(0, 0, 0), RGB(0))});
    float pmf = 1;
    EXPECT_EQ(sampler.sample(0.5f, pmf), -1);
    EXPECT_EQ(pmf, 0.0f);
}

}  // namespace
}  // namespace pm
