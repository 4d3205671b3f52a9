// The light tracer (render/light_tracer.h): a point light over a plane against its closed form,
// the caustic scene as the reference for the photon mapper's caustic, determinism.
#include "render/light_tracer.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "caustic_window.h"
#include "core/sampling.h"
#include "io/scene_json.h"
#include "photon/radiance_estimate.h"
#include "render/photon_integrator.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "scene/shading_point.h"
#include "test_scenes.h"

namespace pm {
namespace {

Image lightTraced(const Scene& scene, Stats& stats) {
    return traceLightImage(scene, Progress::Style::Quiet, stats);
}

TEST(LightTracer, PointLightPlaneMatchesClosedForm) {
    // L = ρΦh / (4π²d³) at distance d from the light (Φ = 100, h = 1, ρ = 0.6). Each photon
    // reaches the plane once and adds v = Φ_p (ρ/π) cos θ_x / (d_cam² A_pix cos³θ_cam) to its
    // pixel, so a pixel's value is v times a Poisson count of mean L / v: variance v L. A 16×16
    // block's mean has σ = √(Σ v L) / 256; we allow 4σ (the pixel-centre evaluation of L is
    // off by (pixel / d)² ≈ 1e-4, negligible).
    SceneDescription desc = test::shippedScene("point-light-plane.json");
    desc.render.photons = 1000000;
    Scene scene(std::move(desc));
    Stats stats;
    Image image = lightTraced(scene, stats);
    const float phi = 100, h = 1, rho = 0.6f;
    const float photonPower = stats.lights.at(0).global.photonPower.average();
    const Camera& camera = scene.camera();
    const Vec3 eye = camera.desc().position;
    double sumImage = 0, sumL = 0, sumVar = 0;
    for (int by = 0; by < image.height / 16; ++by)
        for (int bx = 0; bx < image.width / 16; ++bx) {
            double blockImage = 0, blockL = 0, blockVar = 0;
            for (int y = by * 16; y < by * 16 + 16; ++y)
                for (int x = bx * 16; x < bx * 16 + 16; ++x) {
                    Ray r = camera.generateRay(x + 0.5f, y + 0.5f);
                    Vec3 p = r.o + r.d * (-r.o.z / r.d.z);  // the plane z = 0
                    float d = length(p - Vec3(0, 0, 1));
                    double L = rho * phi * h / (4 * kPi * kPi * d * d * d);
                    float dc = length(eye - p), cosX = eye.z / dc;
                    float cosCam = camera.project(p)->cosTheta;
                    double v = photonPower * rho / kPi * cosX /
                               (dc * dc * camera.pixelArea() * cosCam * cosCam * cosCam);
                    blockImage += image.at(x, y).average();
                    blockL += L;
                    blockVar += v * L;
                }
            EXPECT_NEAR(blockImage / 256, blockL / 256, 4 * std::sqrt(blockVar) / 256)
                << "block (" << bx << ", " << by << ")";
            sumImage += blockImage;
            sumL += blockL;
            sumVar += blockVar;
        }
    EXPECT_NEAR(sumImage / sumL, 1.0, 4 * std::sqrt(sumVar) / sumL);
}

// Issue 3, test 3: the caustic region's total radiance, full mode, within 5% of the light
// tracer. The region: pixels that see the floor directly and where the reference is above twice
// the largest direct radiance the spot gives the floor (inside the sphere's shadow, so the
// caustic and a little indirect light). Where the difference comes from, measured (seeds 0..3):
// - the reference's noise with 4M photons is below 0.5% (seeds 0 and 5 agree to that);
// - the caustic map's estimate over the region is 1.0–1.3% above the flux its own photons bring
//   into the region (the histogram of CausticEstimateConservesTheMapsFlux): the caustic's dense
//   core lies under the sphere, hidden from the camera, and the estimates at the visible edge
//   borrow from it (the k-nearest blur of a steep gradient, not a bias of the photons);
// - the camera pass itself is unbiased but noisy on so sharp a caustic: the region's sum has
//   σ ≈ 2% at 4 samples per pixel, 1.2% at 16, 0.5% at 64 (24 camera seeds on one map).
// So at 64 samples seeds 0..3 give 1.017, 1.023, 1.016, 1.017: 5% is > 6σ from the mean.
TEST(LightTracer, CausticRegionMatchesThePhotonMapper) {
    SceneDescription lightDesc = test::causticScene();
    lightDesc.render.photons = 4000000;
    Scene lightScene(std::move(lightDesc));
    Stats stats;
    Image reference = lightTraced(lightScene, stats);
    SceneDescription mapDesc = test::causticScene();
    mapDesc.render.spp = 64;
    Scene mapScene(std::move(mapDesc));
    Image mapped = render(mapScene, Progress::Style::Quiet).image;

    std::vector<bool> floor = test::directFloorPixels(lightScene);
    const double threshold = 2 * test::directLevel(lightScene);
    double sumRef = 0, sumMap = 0;
    int pixels = 0;
    for (size_t i = 0; i < reference.pixels.size(); ++i) {
        if (!floor[i] || !(reference.pixels[i].average() > threshold)) continue;
        ++pixels;
        sumRef += reference.pixels[i].average();
        sumMap += mapped.pixels[i].average();
    }
    EXPECT_GT(pixels, 200);  // the caustic's visible part: 260 pixels in this window
    EXPECT_NEAR(sumMap / sumRef, 1.0, 0.05);
}

// The part of the comparison above that is the caustic estimate's own: over the same kind of
// region (here from the caustic photons alone), the caustic map's estimate, integrated over each
// pixel by 8×8 samples, against the exact flux its photons bring into the pixel's footprint
// (each photon projected into the camera and counted as the light tracer counts it). Both read
// the same map, so the photons' noise cancels; what remains is the estimate's blur. Measured
// for seeds 0..2: 1.012, 1.010, 1.013 (the hidden core under the sphere, above); the bound
// allows that blur and fails on any loss or gain of flux of a few percent.
TEST(LightTracer, CausticEstimateConservesTheMapsFlux) {
    Scene scene(test::causticScene());
    Stats stats;
    PhotonMaps maps = buildPhotonMaps(scene, stats);
    const Camera& camera = scene.camera();
    const size_t w = static_cast<size_t>(camera.width());
    const float rho = 0.7f;  // the floor's diffuse reflectance (scenes/caustic.json)
    std::vector<double> histogram(w * static_cast<size_t>(camera.height()));
    for (size_t i = 0; i < maps.caustic.size(); ++i) {
        const Photon& p = maps.caustic[i];
        std::optional<FilmPoint> fp = camera.project(p.position);
        if (!fp) continue;
        Vec3 toCamera = camera.desc().position - p.position;
        float d = length(toCamera);
        float c = fp->cosTheta;
        histogram[static_cast<size_t>(fp->y) * w + static_cast<size_t>(fp->x)] +=
            p.power.average() * rho / kPi * (toCamera.z / d) /
            (d * d * camera.pixelArea() * c * c * c);
    }
    std::vector<bool> floor = test::directFloorPixels(scene);
    const double threshold = 2 * test::directLevel(scene);
    const EstimateOptions options = causticEstimateOptions(scene.settings());
    EstimateScratch scratch;
    double sumPhotons = 0, sumEstimate = 0;
    int pixels = 0;
    for (size_t i = 0; i < histogram.size(); ++i) {
        if (!floor[i] || !(histogram[i] > threshold)) continue;
        ++pixels;
        sumPhotons += histogram[i];
        for (int a = 0; a < 8; ++a)
            for (int b = 0; b < 8; ++b) {
                Ray r = camera.generateRay(static_cast<float>(i % w) + (a + 0.5f) / 8,
                                           static_cast<float>(i / w) + (b + 0.5f) / 8);
                Vec3 x = r.o + r.d * (-r.o.z / r.d.z);
                sumEstimate += estimateRadiance(maps.caustic, x, Vec3(0, 0, 1), options, scratch,
                                                [rho](Vec3) { return RGB(rho / kPi); })
                                   .average() /
                               64;
            }
    }
    EXPECT_GT(pixels, 200);
    EXPECT_NEAR(sumEstimate / sumPhotons, 1.0, 0.03);
}

TEST(LightTracer, DeterministicForASeed) {
    SceneDescription desc = test::causticScene();
    desc.camera.width = 32;
    desc.camera.height = 24;
    desc.render.photons = 50000;
    Scene scene(desc);
    Stats a, b, c;
    Image first = lightTraced(scene, a);
    Image oneThread;
    {
        tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
        oneThread = lightTraced(scene, b);
    }
    EXPECT_EQ(first.pixels, oneThread.pixels);
    desc.render.seed = 7;
    Scene reseeded(std::move(desc));
    EXPECT_NE(lightTraced(reseeded, c).pixels, first.pixels);
}

TEST(LightTracer, SceneKeyAndRenderDispatch) {
    // "integrator": "light" selects it, and render() returns the light tracer's image with its
    // emission statistics.
    SceneDescription desc = parseScene(R"({
  "camera": {"position": [0, -3, 3], "look_at": [0, 0, 0], "up": [0, 0, 1], "width": 16,
             "height": 16},
  "render": {"integrator": "light", "photons": 20000},
  "materials": {"grey": {"diffuse": [0.6, 0.6, 0.6]}},
  "shapes": [{"type": "quad", "corner": [-10, -10, 0], "edge1": [20, 0, 0],
              "edge2": [0, 20, 0], "material": "grey"}],
  "lights": [{"type": "point", "position": [0, 0, 1], "power": [100, 100, 100]}]
})",
                                       "light.json", ".", nullptr);
    ASSERT_EQ(desc.render.integrator, Integrator::Light);
    Scene scene(std::move(desc));
    Stats stats;
    Image direct = lightTraced(scene, stats);
    RenderResult result = render(scene, Progress::Style::Quiet);
    EXPECT_EQ(result.image.pixels, direct.pixels);
    ASSERT_EQ(result.stats.lights.size(), 1u);
    EXPECT_EQ(result.stats.lights[0].global.photonsEmitted, 20000);
    EXPECT_GT(test::imageMean(result.image), 0.0);
}

}  // namespace
}  // namespace pm
