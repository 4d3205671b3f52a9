// Precomputed irradiance (Christensen 1999): each site holds the estimate of eq. 7 with f_r = 1
// at its own position; a lookup returns the nearest site's value within the search radius whose
// normal agrees, or nothing.
#include "photon/irradiance_map.h"

#include <gtest/gtest.h>

#include <numbers>
#include <vector>

namespace pm {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

EstimateOptions sparseOptions() {
    EstimateOptions options;
    options.photonCount = 50;
    options.maxRadius = 0.1f;
    return options;
}

TEST(IrradianceMapTest, ALonePhotonsSiteHoldsItsPowerOverTheSearchDisc) {
    // The sparse regime of an interior lit through windows: no other photon within the search
    // radius of a site's photon. Its irradiance is ΔΦ / (π R²), as the estimate at any point
    // beside it; a black site would darken every gather ray that lands near it.
    PhotonMap global;
    global.push_back(Photon({0, 0, 0}, {0, 0, 1}, RGB(1, 2, 3), {0, 0, 1}));
    global.push_back(Photon({1, 0, 0}, {0, 0, 1}, RGB(5, 5, 5), {0, 0, 1}));
    global.build();
    const std::vector<SurfacePoint> sites{{{0, 0, 0}, {0, 0, 1}}};
    const IrradianceMap map(global, sites, sparseOptions());
    ASSERT_EQ(map.size(), 1u);
    RGB e;
    ASSERT_TRUE(map.lookup({0.05f, 0, 0}, {0, 0, 1}, 0.1f, e));
    const float area = kPi * 0.1f * 0.1f;
    EXPECT_NEAR(e.r, 1 / area, 1e-3f);
    EXPECT_NEAR(e.g, 2 / area, 1e-3f);
    EXPECT_NEAR(e.b, 3 / area, 1e-3f);
}

TEST(IrradianceMapTest, LookupsNeedASiteWithinReachFacingTheSameWay) {
    PhotonMap global;
    global.push_back(Photon({0, 0, 0}, {0, 0, 1}, RGB(1.0f), {0, 0, 1}));
    global.build();
    const std::vector<SurfacePoint> sites{{{0, 0, 0}, {0, 0, 1}}};
    const IrradianceMap map(global, sites, sparseOptions());
    RGB e;
    EXPECT_FALSE(map.lookup({0.2f, 0, 0}, {0, 0, 1}, 0.1f, e));  // beyond the radius
    EXPECT_FALSE(map.lookup({0, 0, 0}, {0, 0, -1}, 0.1f, e));    // the surface's other side
    EXPECT_FALSE(map.lookup({0, 0, 0}, {0, 1, 0}, 0.1f, e));     // a wall beside the floor
    EXPECT_FALSE(IrradianceMap().lookup({0, 0, 0}, {0, 0, 1}, 0.1f, e));
}

TEST(IrradianceMapTest, SitesHoldOnlyPathsWithinTheirLimit) {
    // A photon straight from the light and one of three events beside it. Sites that keep
    // paths within two events (a gather ray from a camera ray's first hit, max_depth 3) hold
    // the first alone; sites of every photon hold both.
    PhotonMap global;
    global.push_back(Photon({0, 0, 0}, {0, 0, 1}, RGB(1.0f), {0, 0, 1}, 1));
    global.push_back(Photon({0.05f, 0, 0}, {0, 0, 1}, RGB(10.0f), {0, 0, 1}, 3));
    global.build();
    const std::vector<SurfacePoint> sites{{{0, 0, 0}, {0, 0, 1}}};
    const float area = kPi * 0.1f * 0.1f;
    RGB e;
    ASSERT_TRUE(IrradianceMap(global, sites, sparseOptions().withMaxPhotonDepth(2))
                    .lookup({0, 0, 0}, {0, 0, 1}, 0.1f, e));
    EXPECT_NEAR(e.g, 1 / area, 1e-3f);
    ASSERT_TRUE(
        IrradianceMap(global, sites, sparseOptions()).lookup({0, 0, 0}, {0, 0, 1}, 0.1f, e));
    EXPECT_NEAR(e.g, 11 / area, 1e-3f);
}

}  // namespace
}  // namespace pm
