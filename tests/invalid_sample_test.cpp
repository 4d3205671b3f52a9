// NaN and infinite radiance: dropped where it arises, counted in the stats, never in an image.
#include <gtest/gtest.h>

#include <cmath>

#include "io/scene_json.h"
#include "io/stats_json.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace pm {
namespace {

// A point light of nearly the largest float power just above a plane: its direct light
// overflows to infinity on the pixels right under it (Φ / 4πd² > FLT_MAX for d < ~0.3), and
// stays finite farther out.
const char* kOverflowScene = R"({
  "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov": 90,
             "width": 16, "height": 16},
  "render": {"photons": 20000, "caustic_photons": 0, "spp": 2, "gather_rays": 4},
  "materials": {"grey": {"diffuse": [0.5, 0.5, 0.5]}},
  "shapes": [{"type": "quad", "corner": [-3, -3, 0], "edge1": [6, 0, 0], "edge2": [0, 6, 0],
              "material": "grey"}],
  "lights": [{"type": "point", "position": [0, 0, 0.01], "power": [3e38, 3e38, 3e38]}]
})";

TEST(InvalidSamples, AreDroppedAndCounted) {
    for (Integrator integrator : {Integrator::Path, Integrator::PhotonMap, Integrator::Light}) {
        SceneDescription desc = parseScene(kOverflowScene, "overflow.json", ".", nullptr);
        desc.render.integrator = integrator;
        if (integrator == Integrator::Light) {
            // Ten photons of 3e37 W each: their splats into pixels of (2/256)² overflow.
            desc.render.photons = 10;
            desc.camera.width = desc.camera.height = 256;
        }
        Scene scene(std::move(desc));
        RenderResult r = render(scene, Progress::Style::Quiet);
        SCOPED_TRACE(static_cast<int>(integrator));
        EXPECT_GT(r.stats.invalidSamples + r.stats.invalidPhotons, 0);
        int finite = 0;
        for (const RGB& p : r.image.pixels) finite += p.isFinite();
        EXPECT_EQ(finite, static_cast<int>(r.image.pixels.size()));
        EXPECT_EQ(statsToJson(r.stats)["invalid_samples"].get<int64_t>(), r.stats.invalidSamples);
    }
}

}  // namespace
}  // namespace pm
