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
    EXPECT_TRUE(desc.render.guidesEmission(Integrator::Sppm));
    EXPECT_FALSE(desc.render.guidesEmission(Integrator::PhotonMap));
    RenderOverrides off;
    off.noGuideEmission = true;
    EXPECT_EQ(conflictingOverrides(off), "");
    applyOverrides(off, desc);
    EXPECT_FALSE(desc.render.guidesEmission(Integrator::Sppm));
    RenderOverrides on;
    on.guideEmission = true;
    SceneDescription photonMapper;
    applyOverrides(on, photonMapper);
    EXPECT_TRUE(photonMapper.render.guidesEmission(Integrator::PhotonMap));
    on.noGuideEmission = true;
    EXPECT_EQ(conflictingOverrides(on),
              "--guide-emission and --no-guide-emission contradict each other");
}

TEST(RenderOptions, PassTargetFollowsPassesThenTimeThenTheIntegrator) {
    RenderSettings sppm;
    RenderSettings photonMapper;
    photonMapper.integrator = Integrator::PhotonMap;
    RenderOverrides o;
    EXPECT_EQ(passTarget(o, sppm), 64);
    EXPECT_EQ(passTarget(o, photonMapper), 1);
    o.seconds = 2.0;
    EXPECT_EQ(passTarget(o, sppm), std::numeric_limits<int>::max());
    o.passes = 5;
    EXPECT_EQ(passTarget(o, sppm), 5);
}

// SPPM is the default; an option only the photon mapper reads, without --integrator, selects
// the photon mapper instead; --integrator always wins.
TEST(RenderOptions, PhotonMapperOptionsWithoutAnIntegratorSelectThePhotonMapper) {
    auto integratorAfter = [](const RenderOverrides& o, Integrator scene = Integrator::Sppm) {
        SceneDescription desc;
        desc.render.integrator = scene;
        applyOverrides(o, desc);
        return desc.render.integrator;
    };
    RenderOverrides shared;
    shared.seed = 3;
    shared.alpha = 0.5f;
    shared.photonsPerPass = 1000;
    EXPECT_EQ(integratorAfter(shared), Integrator::Sppm);
    for (auto set :
         {+[](RenderOverrides& o) { o.mode = "photons"; }, +[](RenderOverrides& o) { o.k = 50; },
          +[](RenderOverrides& o) { o.spp = 4; }, +[](RenderOverrides& o) { o.photons = 1000; },
          +[](RenderOverrides& o) { o.noPrecompute = true; }}) {
        RenderOverrides o = shared;
        set(o);
        EXPECT_EQ(integratorAfter(o), Integrator::PhotonMap);
        // A scene that names another integrator keeps it.
        EXPECT_EQ(integratorAfter(o, Integrator::Path), Integrator::Path);
        o.integrator = "sppm";
        EXPECT_EQ(integratorAfter(o), Integrator::Sppm);
    }
    EXPECT_EQ(integratorName(Integrator::Sppm), "sppm");
    EXPECT_EQ(integratorName(Integrator::Light), "light");
}

TEST(RenderOptions, OptionsAnIntegratorDoesNotReadAreListed) {
    RenderOverrides o;
    o.k = 50;
    o.spp = 2;
    o.photons = 1000;
    o.seed = 1;
    o.initialRadius = 0.1f;
    o.noProjectionMaps = true;
    auto names = [&](Integrator i) {
        std::string n;
        for (const RenderOption* option : optionsNotReadBy(o, i))
            n += std::string(option->name) + " ";
        return n;
    };
    EXPECT_EQ(names(Integrator::Sppm), "spp photons k ");
    EXPECT_EQ(names(Integrator::PhotonMap), "initial-radius ");
    EXPECT_EQ(names(Integrator::Path), "photons k no-projection-maps initial-radius ");
    EXPECT_EQ(names(Integrator::Light), "spp k initial-radius ");
    EXPECT_TRUE(optionsNotReadBy(RenderOverrides{}, Integrator::Path).empty());
}

}  // namespace
}  // namespace pm
