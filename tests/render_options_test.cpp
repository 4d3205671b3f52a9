// The render options' table (render/render_options.h): names, bounds and what applying does.
#include "render/render_options.h"

#include <gtest/gtest.h>

#include <limits>
#include <set>
#include <string>

namespace pm {
namespace {

TEST(RenderOptions, NamesAreUniqueAndFoundInBothSpellings) {
    std::set<std::string> names;
    for (const RenderOption& o : renderOptions()) {
        EXPECT_TRUE(names.insert(std::string(o.name)).second) << o.name;
        EXPECT_FALSE(o.help.empty()) << o.name;
        EXPECT_EQ(findRenderOption(o.name), &o);
        EXPECT_EQ(findRenderOption(o.keyword()), &o);
        EXPECT_EQ(o.keyword().find('-'), std::string::npos);
        if (o.bound == OptionBound::Choice) {
            EXPECT_FALSE(o.choices.empty()) << o.name;
        }
    }
    EXPECT_EQ(findRenderOption("caustic_photons")->name, "caustic-photons");
    EXPECT_EQ(findRenderOption("bogus"), nullptr);
}

TEST(RenderOptions, ValuesAreCheckedAgainstTheirBounds) {
    const RenderOption& spp = *findRenderOption("spp");
    EXPECT_EQ(checkValue(spp, 1), "");
    EXPECT_EQ(checkValue(spp, 65536), "");
    EXPECT_EQ(checkValue(spp, 0), "'0' is not an integer in [1, 65536]");
    EXPECT_EQ(checkValue(spp, 1.5), "'1.5' is not an integer in [1, 65536]");
    EXPECT_EQ(checkValue(*findRenderOption("max_radius"), -0.1),
              "'-0.1' is not a finite number > 0");
    EXPECT_NE(checkValue(*findRenderOption("max_radius"), std::numeric_limits<double>::infinity()),
              "");
    EXPECT_EQ(checkValue(*findRenderOption("alpha"), 1), "'1' is not a number in (0, 1)");
    EXPECT_EQ(checkValue(*findRenderOption("seed"), -1), "'-1' is not an integer >= 0");
    EXPECT_EQ(checkValue(*findRenderOption("exposure"), std::nan("")),
              "'nan' is not a finite number");
    const RenderOption& mode = *findRenderOption("mode");
    EXPECT_EQ(checkChoice(mode, "photons"), "");
    EXPECT_EQ(checkChoice(mode, "wrong"), "'wrong' is not one of full, photons");
}

TEST(RenderOptions, OverridesSetTheSceneAndLeaveTheRest) {
    SceneDescription desc;
    desc.camera.width = 320;
    desc.render.k = 77;
    RenderOverrides o;
    o.spp = 9;
    o.integrator = "sppm";
    o.causticFilter = "gaussian";
    o.noPrecompute = true;
    o.noDiscCoverage = true;
    o.height = 10;
    o.maxDepth = 7;
    applyOverrides(o, desc);
    EXPECT_EQ(desc.render.spp, 9);
    EXPECT_EQ(desc.render.integrator, Integrator::Sppm);
    EXPECT_EQ(desc.render.causticFilter, EstimateFilter::Gaussian);
    EXPECT_FALSE(desc.render.precomputeIrradiance);
    EXPECT_FALSE(desc.render.discCoverage);
    EXPECT_EQ(desc.camera.height, 10);
    EXPECT_EQ(desc.render.maxDepth, 7);
    EXPECT_EQ(desc.camera.width, 320);
    EXPECT_EQ(desc.render.k, 77);
}

// SPPM guides its emission unless told not to; the photon mapper only when told to.
TEST(RenderOptions, GuidedEmissionIsSppmsDefaultAndEitherFlagOverridesIt) {
    SceneDescription desc;
    EXPECT_FALSE(desc.render.guidesEmission());
    desc.render.integrator = Integrator::Sppm;
    EXPECT_TRUE(desc.render.guidesEmission());
    RenderOverrides off;
    off.noGuideEmission = true;
    EXPECT_EQ(conflictingOverrides(off), "");
    applyOverrides(off, desc);
    EXPECT_FALSE(desc.render.guidesEmission());
    RenderOverrides on;
    on.guideEmission = true;
    SceneDescription photonMapper;
    applyOverrides(on, photonMapper);
    EXPECT_TRUE(photonMapper.render.guidesEmission());
    on.noGuideEmission = true;
    EXPECT_EQ(conflictingOverrides(on),
              "--guide-emission and --no-guide-emission contradict each other");
}

TEST(RenderOptions, PassTargetFollowsPassesThenTimeThenTheIntegrator) {
    RenderSettings sppm;
    sppm.integrator = Integrator::Sppm;
    RenderOverrides o;
    EXPECT_EQ(passTarget(o, sppm), 64);
    EXPECT_EQ(passTarget(o, RenderSettings{}), 1);
    o.seconds = 2.0;
    EXPECT_EQ(passTarget(o, sppm), std::numeric_limits<int>::max());
    o.passes = 5;
    EXPECT_EQ(passTarget(o, sppm), 5);
}

}  // namespace
}  // namespace pm
