// Radiance across a refracting surface (issue 16): a Lambertian floor under water or glass, or
// under a glass slab, seen from above and from below the surface, in every integrator against
// the closed form. Before camera paths carried the (η_i / η_t)² of refraction, the photon-map
// integrators were ~η² too bright seen from above, and the path tracer η² too dark from below.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/sampling.h"
#include "io/scene_json.h"
#include "render/renderer.h"
#include "material/fresnel.h"
#include "scene/scene.h"

namespace pm {
namespace {

/// A unit square floor (albedo ρ = 0.5) at z = 0 with a smooth dielectric above it: a surface
/// at z = 0.5 whose inside is below (water, or a glass half-space), or a slab of glass between
/// z = 0.6 and 0.9. Mirror walls make every plane infinite; the whole ceiling (z = 2) is a
/// one-sided emitter of radiance L_e = 1 facing down, which absorbs what reaches it.
struct Setup {
    const char* name;
    float eta;
    bool slab;
    bool cameraBelow;  ///< at z = 0.45 inside the water (half-space only), else at z = 1.5
};

constexpr float kRho = 0.5f;

std::string sceneJson(const Setup& s) {
    std::string shapes =
        R"({"type": "quad", "corner": [0, 0, 0], "edge1": [1, 0, 0], "edge2": [0, 1, 0],
            "material": "floor"},)";
    // Each interface's normal points out of the glass (the winding sets it).
    if (s.slab)
        shapes += R"({"type": "quad", "corner": [0, 0, 0.6], "edge1": [0, 1, 0], "edge2": [1, 0, 0],
                      "material": "glass"},
                     {"type": "quad", "corner": [0, 0, 0.9], "edge1": [1, 0, 0], "edge2": [0, 1, 0],
                      "material": "glass"},)";
    else
        shapes += R"({"type": "quad", "corner": [0, 0, 0.5], "edge1": [1, 0, 0], "edge2": [0, 1, 0],
                      "material": "glass"},)";
    for (const char* wall : {R"("corner": [0, 0, 0], "edge1": [1, 0, 0])",
                             R"("corner": [0, 1, 0], "edge1": [1, 0, 0])",
                             R"("corner": [0, 0, 0], "edge1": [0, 1, 0])",
                             R"("corner": [1, 0, 0], "edge1": [0, 1, 0])"})
        shapes += std::string(R"({"type": "quad", )") + wall +
                  R"(, "edge2": [0, 0, 2], "material": "mirror"},)";
    shapes.pop_back();
    const std::string cameraZ = s.cameraBelow ? "0.45" : "1.5";
    const std::string fov = s.cameraBelow ? "30" : "10";
    return R"({"camera": {"position": [0.5, 0.5, )" + cameraZ +
           R"(], "look_at": [0.5, 0.5, 0], "up": [0, 1, 0], "fov": )" + fov +
           R"(, "width": 16, "height": 16},
      "materials": {"floor": {"diffuse": [0.5, 0.5, 0.5]}, "mirror": {"specular": [1, 1, 1]},
                    "glass": {"transmission": [1, 1, 1], "ior": )" +
           std::to_string(s.eta) + R"(}},
      "shapes": [)" +
           shapes +
           R"(],
      "lights": [{"type": "area", "corner": [0, 0, 2], "edge1": [0, 1, 0], "edge2": [1, 0, 0],
                  "power": [3.14159265, 3.14159265, 3.14159265]}]})";
}

/// Reflectance of the interface (or of the slab, 2R / (1 + R) for its two faces' incoherent
/// interreflections) for light arriving from the air at cosine c.
double airReflectance(const Setup& s, double c) {
    const double r = fresnelDielectric(static_cast<float>(c), s.eta);
    return s.slab ? 2 * r / (1 + r) : r;
}

/// The floor's radiance L_u = ρE/π. The air above holds L_e = 1 going down at every angle.
/// Half-space: E = π(1 − R̄) L_e + ρE R̄_int with R̄ the cosine-weighted mean reflectance from
/// the air and R̄_int = 1 − (1 − R̄)/η² from below (total internal reflection beyond the
/// critical angle; étendue, η² cos dω, carries the rest). Slab: the air is on both sides, so
/// R̄_int = R̄ of the slab.
double floorRadiance(const Setup& s) {
    constexpr int n = 20000;  // midpoint rule on ∫ 2 R(θ) cos θ sin θ dθ: error ~1e-9
    double rBar = 0;
    for (int i = 0; i < n; ++i) {
        const double theta = (i + 0.5) * (kPi / 2) / n;
        rBar += 2 * airReflectance(s, std::cos(theta)) * std::cos(theta) * std::sin(theta);
    }
    rBar *= (kPi / 2) / n;
    const double below = s.slab ? rBar : 1 - (1 - rBar) / (s.eta * s.eta);
    const double e = kPi * (1 - rBar) / (1 - kRho * below);
    return kRho * e / kPi;
}

/// The image mean the closed form predicts, from each pixel's centre ray: from below, the
/// floor; from above, the light mirrored by the surface plus the floor seen through it, whose
/// radiance refraction into the air divides by η² (1 for the slab, air on both sides).
double expectedMean(const Scene& scene, const Setup& s) {
    const double lu = floorRadiance(s);
    if (s.cameraBelow) return lu;
    const Camera& camera = scene.camera();
    const double eta2 = s.slab ? 1.0 : double{s.eta} * s.eta;
    double sum = 0;
    for (int y = 0; y < camera.height(); ++y)
        for (int x = 0; x < camera.width(); ++x) {
            const Ray r = camera.generateRay(x + 0.5f, y + 0.5f);
            const double c = std::abs(r.d.z) / length(r.d);
            const double refl = airReflectance(s, c);
            sum += refl + (1 - refl) * lu / eta2;
        }
    return sum / (camera.width() * camera.height());
}

struct Variant {
    Setup setup;
    Integrator integrator;
    RenderMode mode = RenderMode::Full;
};

class Refraction : public testing::TestWithParam<Variant> {};

TEST_P(Refraction, FloorRadianceMatchesClosedForm) {
    const Variant& v = GetParam();
    SceneDescription desc = parseScene(sceneJson(v.setup), "refraction.json", ".", nullptr);
    RenderSettings& r = desc.render;
    r.integrator = v.integrator;
    r.mode = v.mode;
    r.seed = 1;
    // Settings whose image mean has σ ≤ 0.8% of the mean in every variant, measured over 8 seeds
    // (path 0.34–0.56%, full 0.66–0.76%, photons 0.73–0.79%, SPPM 0.3–0.8% (16 passes of 50,000),
    // light 0.35%). It is Poisson noise in the photon methods: every photon keeps its power here
    // (lossless dielectric and mirrors; the floor's survival probability is its albedo), ~20,000 of
    // them land where the camera looks.
    r.spp = v.integrator == Integrator::Path ? 256 : 4;
    r.photons = v.integrator == Integrator::Light ? 1000000 : 400000;
    if (v.mode == RenderMode::Full) r.photons = 200000;
    r.causticPhotons = 200000;
    r.gatherRays = 16;
    r.k = v.mode == RenderMode::Full ? 50 : 100;
    r.maxRadius = 0.05f;
    r.passes = 16;
    r.photonsPerPass = 50000;
    Scene scene(std::move(desc));
    const Image image = render(scene, Progress::Style::Quiet).image;
    double sum = 0;
    for (const RGB& p : image.pixels) sum += p.average();
    const double mean = sum / static_cast<double>(image.pixels.size());
    const double expected = expectedMean(scene, v.setup);
    // 4σ; photons mode adds the box estimate's bias 1 / (k − 1) (photon/radiance_estimate.h).
    const double tolerance = 4 * 0.008 + (v.mode == RenderMode::Photons ? 1.0 / (r.k - 1) : 0.0);
    EXPECT_NEAR(mean / expected, 1.0, tolerance) << "mean " << mean << ", closed form " << expected;
}

constexpr Setup kWaterAbove{"WaterSeenFromAbove", 1.33f, false, false};
constexpr Setup kGlassAbove{"GlassSeenFromAbove", 1.5f, false, false};
constexpr Setup kSlabAbove{"UnderAGlassSlab", 1.5f, true, false};
constexpr Setup kWaterBelow{"WaterSeenFromBelow", 1.33f, false, true};
constexpr Setup kGlassBelow{"GlassSeenFromBelow", 1.5f, false, true};

std::vector<Variant> variants() {
    std::vector<Variant> all;
    for (const Setup& s : {kWaterAbove, kGlassAbove, kSlabAbove, kWaterBelow, kGlassBelow}) {
        all.push_back({s, Integrator::Path});
        all.push_back({s, Integrator::PhotonMap, RenderMode::Full});
        all.push_back({s, Integrator::PhotonMap, RenderMode::Photons});
        all.push_back({s, Integrator::Sppm});
        // A pinhole light tracer sees no diffuse surface through a specular one.
        if (s.cameraBelow) all.push_back({s, Integrator::Light});
    }
    return all;
}

std::string variantName(const testing::TestParamInfo<Variant>& info) {
    const Variant& v = info.param;
    std::string integrator = v.integrator == Integrator::Path    ? "Path"
                             : v.integrator == Integrator::Sppm  ? "Sppm"
                             : v.integrator == Integrator::Light ? "Light"
                             : v.mode == RenderMode::Full        ? "Full"
                                                                 : "Photons";
    return std::string(v.setup.name) + "_" + integrator;
}

INSTANTIATE_TEST_SUITE_P(Variants, Refraction, testing::ValuesIn(variants()), variantName);

}  // namespace
}  // namespace pm
