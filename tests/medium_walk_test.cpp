// Rays through media (src/scene/medium_walk.h) and the volumetric path tracer built on them
// (src/render/path_integrator.cpp, src/render/medium_direct.cpp), against closed forms: Beer's
// law through a slab, the emissive furnace filled with a scattering medium, single scattering.
#include "scene/medium_walk.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "core/sampling.h"
#include "io/scene_json.h"
#include "render/light_tracer.h"
#include "render/path_integrator.h"
#include "render/photon_integrator.h"
#include "render/renderer.h"
#include "render/sppm.h"
#include "scene/scene.h"

namespace pm {
namespace {

/// The six faces of the box [lo, hi] as quads, each with `extra` JSON members, their normals
/// outward (or inward).
std::string boxQuads(Vec3 lo, Vec3 hi, const std::string& extra, bool inward = false) {
    auto v = [](Vec3 p) {
        return "[" + std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.z) +
               "]";
    };
    const Vec3 d = hi - lo;
    const Vec3 ex(d.x, 0, 0), ey(0, d.y, 0), ez(0, 0, d.z);
    // Outward normals (edge1 × edge2): −z, +z, −y, +y, −x, +x.
    const struct {
        Vec3 corner, e1, e2;
    } faces[6] = {{lo, ey, ex},      {lo + ez, ex, ey}, {lo, ex, ez},
                  {lo + ey, ez, ex}, {lo, ez, ey},      {lo + ex, ey, ez}};
    std::string out;
    for (const auto& f : faces)
        out += std::string(out.empty() ? "" : ",\n") + R"({"type": "quad", "corner": )" +
               v(f.corner) + R"(, "edge1": )" + v(inward ? f.e2 : f.e1) + R"(, "edge2": )" +
               v(inward ? f.e1 : f.e2) + ", " + extra + "}";
    return out;
}

SceneDescription parse(const std::string& text) {
    std::vector<std::string> warnings;
    return parseScene(text, "t.json", ".", &warnings);
}

/// A camera at the origin looking along +z at an emitter (radiance Le, facing it) at z = 3,
/// through a slab z ∈ [1, 2] of `medium` bounded by a box of material "none".
std::string slabScene(const std::string& medium, RGB Le) {
    return R"({"media": {"ink": )" + medium + R"(},
      "camera": {"position": [0, 0, 0], "look_at": [0, 0, 1], "width": 8, "height": 8},
      "materials": {"black": {"diffuse": [0, 0, 0]}},
      "shapes": [)" +
           boxQuads({-5, -5, 1}, {5, 5, 2}, R"("material": "none", "interior": "ink")") +
           R"(,
        {"type": "quad", "corner": [-5, -5, 3], "edge1": [0, 10, 0], "edge2": [10, 0, 0],
         "material": "black", "emission": [)" +
           std::to_string(Le.r) + ", " + std::to_string(Le.g) + ", " + std::to_string(Le.b) +
           R"(]}],
      "lights": []})";
}

TEST(MediumWalk, CameraSeesAnEmitterThroughAnAbsorbingSlabByBeersLaw) {
    const RGB Le(2, 3, 4), sigmaA(0.3f, 1.0f, 2.5f);
    const std::string homogeneous = R"({"sigma_a": [0.3, 1.0, 2.5]})";
    // The grid is wider than the slab, so its density is 1 all through it (the grid blends
    // toward 0 only in its outer half voxel, z < 0.75 and z > 2.25).
    std::string grid = R"({"type": "grid", "sigma_a": [0.3, 1.0, 2.5], "resolution": [2, 2, 4],
        "p0": [-10, -10, 0.5], "p1": [10, 10, 2.5], "density": [)";
    for (int i = 0; i < 16; ++i) grid += i ? ", 1" : "1";
    grid += "]}";
    for (const std::string& medium : {homogeneous, grid}) {
        Scene scene(parse(slabScene(medium, Le)));
        PathIntegrator path(scene, scene.settings());
        Rng rng(1, 2);
        RGB sum;
        const int n = 1000;
        for (int i = 0; i < n; ++i) {
            // Across the slab at up to 45°: the path length is 1 / cos θ.
            const Vec3 d = normalize(Vec3(rng.uniform() - 0.5f, rng.uniform() - 0.5f, 1));
            const RGB L = path.Li(Ray{{0, 0, 0}, d, 0.0f}, rng);
            for (int c = 0; c < 3; ++c) {
                // Both media give T without noise here (the homogeneous medium in closed
                // form; the grid's majorant cells are tight, so residual ratio tracking draws
                // nothing). The boundaries' offsets of ε = 1e-4 shorten the path inside by up
                // to 2ε / cos θ: a relative error up to σa · 2.8e-4 = 7e-4 (blue), within the
                // 1e-3 here and far inside the issue's 0.5%.
                const float expected = Le[c] * std::exp(-sigmaA[c] / d.z);
                ASSERT_NEAR(L[c], expected, 1e-3f * expected) << medium << " " << c;
            }
            sum += L;
        }
        (void)sum;
    }
}

/// The emissive furnace with a medium: the box [−1, 1]³ with walls of albedo ρ that emit Le on
/// both sides, filled with `fog` (the camera's medium, so the whole scene).
std::string furnaceScene(const std::string& fog, float rho, float Le) {
    const std::string r = std::to_string(rho), e = std::to_string(Le);
    return R"({"media": {"fog": )" + fog + R"(},
      "camera": {"position": [0, 0, 0], "look_at": [0, 0, 1], "width": 8, "height": 8,
                 "medium": "fog"},
      "render": {"max_depth": 10000},
      "materials": {"wall": {"diffuse": [)" +
           r + ", " + r + ", " + r + R"(]}},
      "shapes": [)" +
           boxQuads({-1, -1, -1}, {1, 1, 1},
                    R"("material": "wall", "two_sided": true, "emission": [)" + e + ", " + e +
                        ", " + e + "]") +
           R"(],
      "lights": []})";
}

/// Mean and standard error of the path tracer's estimates from random points and directions
/// inside the furnace box.
struct Estimate {
    RGB mean;
    double sigma;  ///< the standard error of the channel average's mean
};

Estimate furnaceEstimate(const Scene& scene, int n, uint64_t seed) {
    PathIntegrator path(scene, scene.settings());
    Rng rng(seed, 0);
    RGB sum;
    double sum2 = 0;
    for (int i = 0; i < n; ++i) {
        const Vec3 o(1.8f * rng.uniform() - 0.9f, 1.8f * rng.uniform() - 0.9f,
                     1.8f * rng.uniform() - 0.9f);
        const Vec3 d = sampleUniformSphere(rng.uniform(), rng.uniform());
        const RGB L = path.Li(Ray{o, d, 0.0f}, rng);
        sum += L;
        sum2 += double(L.average()) * L.average();
    }
    const double mean = sum.average() / n;
    return {sum / float(n), std::sqrt((sum2 / n - mean * mean) / n)};
}

TEST(MediumWalk, EmissiveFurnaceWithAScatteringMediumIsLeOverOneMinusRho) {
    // L = Le / (1 − ρ) = 4/3 everywhere, whatever σs and g: the medium only redirects light
    // that is the same in every direction.
    for (const char* fog : {R"({"sigma_s": [1.5, 1.5, 1.5], "g": 0.6})",
                            R"({"sigma_s": [0.5, 2.0, 4.0], "g": -0.3})"}) {
        Scene scene(parse(furnaceScene(fog, 0.25f, 1.0f)));
        const Estimate e = furnaceEstimate(scene, 30000, 7);
        // The issue's 1%, 0.0133; the standard error is measured (printed): about 0.0039 with
        // 3·10⁴ paths (per path σ ≈ 0.68, Russian roulette's tail), and the test means
        // something only while 3σ stays below the tolerance, which the last line checks.
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(e.mean[c], 4.0 / 3.0, 0.0133) << fog << " σ " << e.sigma;
        EXPECT_LT(3 * e.sigma, 0.0133) << fog;
    }
}

TEST(MediumWalk, AbsorptionMakesTheFurnaceDarker) {
    Scene scene(
        parse(furnaceScene(R"({"sigma_s": [1, 1, 1], "sigma_a": [0.2, 0.2, 0.2]})", 0.5f, 1.0f)));
    const Estimate e = furnaceEstimate(scene, 2000, 9);
    EXPECT_LT(e.mean.average() + 4 * e.sigma, 2.0);
}

/// Issue 15, test 3: the box [0, 4] × [0, 1] × [−2, 2] of a thin medium under a directional
/// light of irradiance E shining down (−y), seen from the side along +x at height y = 0.5.
/// Single scattering: L = σs p(90°) E e^{−σt (1 − y)} (1 − e^{−σt ℓ}) / σt, ℓ = 4 the length
/// of the ray inside. max_depth 1 keeps the single scattering alone.
TEST(MediumWalk, SingleScatteringOfADirectionalLightSeenFromTheSide) {
    const float sigmaS = 0.25f, sigmaA = 0.05f, sigmaT = sigmaS + sigmaA, g = 0.5f, E = 3;
    const std::string text = R"({"media": {"haze": {"sigma_s": [0.25, 0.25, 0.25],
        "sigma_a": [0.05, 0.05, 0.05], "g": 0.5}},
      "camera": {"position": [-1, 0.5, 0], "look_at": [0, 0.5, 0], "width": 8, "height": 8},
      "render": {"max_depth": 1},
      "shapes": [)" + boxQuads({0, 0, -2}, {4, 1, 2}, R"("material": "none", "interior": "haze")") +
                             R"(],
      "lights": [{"type": "directional", "direction": [0, -1, 0], "irradiance": [3, 3, 3]}]})";
    Scene scene(parse(text));
    const double p = (1 - g * g) / (4 * kPi * std::pow(1 + g * g, 1.5));
    const double expected =
        sigmaS * p * E * std::exp(-sigmaT * 0.5) * (1 - std::exp(-sigmaT * 4.0)) / sigmaT;
    // The collision estimator: with probability 1 − e^{−σt ℓ} = 0.70 a collision, whose next-
    // event estimate is the same everywhere along the ray (its depth below the top is), else 0:
    // a relative σ of √(0.30 / 0.70) = 0.66 per ray; 4·10⁴ rays give 0.33%, and the issue's 2%
    // is 6σ.
    PathIntegrator path(scene, scene.settings());
    Rng rng(3, 3);
    double sum = 0;
    const int n = 40000;
    const Ray ray{{-1, 0.5f, 0}, {1, 0, 0}, 0.0f};
    for (int i = 0; i < n; ++i) sum += path.Li(ray, rng).average();
    EXPECT_NEAR(sum / n / expected, 1.0, 0.02) << "expected " << expected;
}

TEST(MediumWalk, LightTracerSeesSingleScatteringOfADirectionalLight) {
    // The same slab, rendered by the light tracer: photons from the directional light collide
    // once (max_depth 1) and each collision splats Φ (σs/σt) p T / (d² A_pix cos³θ_cam). Each
    // pixel against L = ∫ σs p E e^{−σt (1 − y)} e^{−σt (t − t0)} dt along its ray through the
    // box (midpoint rule, 2000 steps), p at cos θ = d.y (light going −y, seen along −d).
    const float sigmaS = 0.25f, sigmaA = 0.05f, sigmaT = sigmaS + sigmaA, g = 0.5f, E = 3;
    const std::string text = R"({"media": {"haze": {"sigma_s": [0.25, 0.25, 0.25],
        "sigma_a": [0.05, 0.05, 0.05], "g": 0.5}},
      "camera": {"position": [-1, 0.5, 0], "look_at": [0, 0.5, 0], "width": 16, "height": 16,
                 "fov": 40},
      "render": {"max_depth": 1, "photons": 2000000, "filter": "box"},
      "shapes": [)" + boxQuads({0, 0, -2}, {4, 1, 2}, R"("material": "none", "interior": "haze")") +
                             R"(],
      "lights": [{"type": "directional", "direction": [0, -1, 0], "irradiance": [3, 3, 3]}]})";
    Scene scene(parse(text));
    Stats stats;
    const Image image = traceLightImage(scene, Progress::Style::Quiet, stats);
    const HenyeyGreenstein hg(g);
    const Camera& camera = scene.camera();
    const float photonPower = stats.lights.at(0).global.photonPower.average();
    double sumImage = 0, sumL = 0, sumVar = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const Ray r =
                camera.generateRay(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
            // The ray enters the box through x = 0 and leaves where it first meets a face.
            const float t0 = -r.o.x / r.d.x;
            float t1 = (4 - r.o.x) / r.d.x;
            if (r.d.y > 0) t1 = std::min(t1, (1 - r.o.y) / r.d.y);
            if (r.d.y < 0) t1 = std::min(t1, -r.o.y / r.d.y);
            if (r.d.z > 0) t1 = std::min(t1, (2 - r.o.z) / r.d.z);
            if (r.d.z < 0) t1 = std::min(t1, (-2 - r.o.z) / r.d.z);
            const double p = hg.p(-r.d, Vec3(0, 1, 0));
            double L = 0;
            const int steps = 2000;
            const double dt = (t1 - t0) / steps;
            for (int i = 0; i < steps; ++i) {
                const double t = t0 + (i + 0.5) * dt;
                const double py = r.o.y + t * r.d.y;
                L += sigmaS * p * E * std::exp(-sigmaT * (1 - py)) * std::exp(-sigmaT * (t - t0)) *
                     dt;
            }
            // A pixel's value is a sum of splats v over its collisions: variance ≈ v L with
            // v the splat of a collision at the ray's midpoint (v varies along the ray with
            // d² and T; the midpoint's is a fair mean for the 4σ bound on the whole image).
            const double tm = 0.5 * (t0 + t1), c = camera.project(r.o + r.d * tm)->cosTheta;
            const double v = photonPower * (sigmaS / sigmaT) * p * std::exp(-sigmaT * (tm - t0)) /
                             (tm * tm * camera.pixelArea() * c * c * c);
            sumImage += image.at(x, y).average();
            sumL += L;
            sumVar += v * L;
        }
    // Measured: 0.998 with σ = 0.37%.
    EXPECT_NEAR(sumImage / sumL, 1.0, 4 * std::sqrt(sumVar) / sumL);
    EXPECT_NEAR(sumImage / sumL, 1.0, 0.02);
}

/// The emissive furnace filled with fog: walls of albedo 0.25 emitting 1 inward, a fog of
/// σs = 1.5 and HG g inside and out, the camera at the centre in the fog (`camera` adds keys
/// to its object). Le / (1 − ρ) = 4/3 everywhere.
std::string fogFurnace(float g, const std::string& camera = "") {
    return R"({"media": {"fog": {"sigma_s": [1.5, 1.5, 1.5], "g": )" + std::to_string(g) +
           R"(}},
      "camera": {"position": [0, 0, 0], "look_at": [0, 0, 1], "width": 8, "height": 8, )" +
           camera + R"("medium": "fog"},
      "render": {"max_depth": 10000},
      "materials": {"wall": {"diffuse": [0.25, 0.25, 0.25]}},
      "shapes": [)" +
           boxQuads({-1, -1, -1}, {1, 1, 1},
                    R"("material": "wall", "emission": [1, 1, 1], )"
                    R"("exterior": "fog", "interior": "fog")",
                    true) +
           R"(],
      "lights": []})";
}

/// The photon mapper's camera pass in the furnace with an isotropic fog (mode photons): single
/// scattering by next-event estimation, the rest from the volume photon map, surfaces from the
/// global map. The walls face inward and emit on that side only, into the fog, which fills the box
/// alone (photons in a fog without end would scatter until the depth guard).
TEST(MediumWalk, PhotonMapperFurnaceWithAScatteringMedium) {
    // Isotropic and forward-scattering fog: the field is isotropic whatever g, but next-event
    // estimation and the volume map split it by the phase function, so a direction convention
    // that differed between the two would show here (the camera rays' collisions lie ahead of
    // their origins, so wo and position correlate near the walls).
    for (const auto& [g, estimate] :
         {std::pair{0.0f, VolumeEstimate::Beam}, std::pair{0.6f, VolumeEstimate::Beam},
          std::pair{0.6f, VolumeEstimate::Collision}}) {
        SCOPED_TRACE("g = " + std::to_string(g) +
                     (estimate == VolumeEstimate::Beam ? ", beam" : ", collision"));
        const std::string text = fogFurnace(g);
        SceneDescription d = parse(text);
        d.render.photons = 50000;
        d.render.k = 50;
        d.render.maxRadius = 0.5f;
        d.render.mode = RenderMode::Photons;
        d.render.volumeEstimate = estimate;
        Scene scene(std::move(d));
        Stats stats;
        const PhotonMaps maps = buildPhotonMaps(scene, stats);
        EXPECT_GT(maps.volume.size(), 0u);
        PhotonIntegrator photon(scene, maps.global, maps.caustic, maps.irradiance, scene.settings(),
                                &maps.volume);
        Rng rng(1, 1);
        EstimateScratch scratch;
        double sum = 0;
        const int n = 4000;
        for (int i = 0; i < n; ++i) {
            const Vec3 o(1.8f * rng.uniform() - 0.9f, 1.8f * rng.uniform() - 0.9f,
                         1.8f * rng.uniform() - 0.9f);
            const Vec3 dir = sampleUniformSphere(rng.uniform(), rng.uniform());
            sum += photon.Li(Ray{o, dir, 0.0f}, rng, scratch).average();
        }
        // Le / (1 − ρ) = 4/3 within 3%: the k-nearest sphere's k/(k − 1) bias is +2% at k = 50
        // (the surface estimate's n/(n − 1) in 3-D), spheres cut by the walls pull the other
        // way, and 4000 camera rays add about 1% of noise (per-ray σ 0.30 for the collision
        // estimate, 0.42 to 0.45 for the beam, whose rays that collide take single scattering
        // only). Measured: collision 1.330 to 1.338 (g = 0) and 1.332 to 1.344 (g = 0.6) over
        // three seeds; beam 1.313 (g = 0), 1.318 (g = 0.6). With light sampling alone for
        // single scattering the collision estimate's means were 1.34 to 1.60 by seed: one
        // collision next to a wall weighs 1/d² (infinite variance), which MIS with phase
        // sampling takes away.
        EXPECT_NEAR(sum / n, 4.0 / 3.0, 0.04);
    }
}

TEST(MediumWalk, FinalGatherRaysScatterInTheMedium) {
    // Full mode in the same furnace: walls seen by camera rays take direct light and final
    // gathering, whose rays collide in the fog and take its in-scattered light (single
    // scattering and the volume map). Gather rays that ignored the fog would see the walls'
    // estimate unattenuated and miss the fog's own light.
    const std::string text = fogFurnace(0.3f);
    SceneDescription d = parse(text);
    d.render.photons = 50000;
    d.render.k = 50;
    d.render.maxRadius = 0.5f;
    d.render.mode = RenderMode::Full;
    d.render.gatherRays = 4;
    d.render.precomputeIrradiance = false;
    Scene scene(std::move(d));
    Stats stats;
    const PhotonMaps maps = buildPhotonMaps(scene, stats);
    PhotonIntegrator photon(scene, maps.global, maps.caustic, maps.irradiance, scene.settings(),
                            &maps.volume);
    Rng rng(1, 1);
    EstimateScratch scratch;
    double sum = 0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
        const Vec3 o(1.8f * rng.uniform() - 0.9f, 1.8f * rng.uniform() - 0.9f,
                     1.8f * rng.uniform() - 0.9f);
        const Vec3 dir = sampleUniformSphere(rng.uniform(), rng.uniform());
        sum += photon.Li(Ray{o, dir, 0.0f}, rng, scratch).average();
    }
    // 4/3 within 3%, as PhotonMapperFurnaceWithAScatteringMedium (the same estimates, one
    // bounce later for the walls' share). Measured 1.329; gather rays that ignore the fog give
    // 1.276.
    EXPECT_NEAR(sum / n, 4.0 / 3.0, 0.04);
}

TEST(MediumWalk, SppmSeesAnEmitterThroughAnAbsorbingSlab) {
    const RGB Le(2, 3, 4), sigmaA(0.3f, 1.0f, 2.5f);
    SceneDescription d = parse(slabScene(R"({"sigma_a": [0.3, 1.0, 2.5]})", Le));
    d.render.photonsPerPass = 100;
    Scene scene(std::move(d));
    SppmRenderer sppm(scene);
    SppmState st = sppm.initialState();
    SppmControl control;
    control.passes = 64;
    Stats stats;
    sppm.run(st, control, Progress::Style::Quiet, stats);
    const Image image = sppm.image(st);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const Ray r = scene.camera().generateRay(static_cast<float>(x) + 0.5f,
                                                     static_cast<float>(y) + 0.5f);
            const float cosTheta = normalize(r.d).z;
            for (int c = 0; c < 3; ++c) {
                // Le e^{−σa / cos θ} at the pixel's centre. A pass's camera ray lands anywhere
                // in the pixel, where σa sin θ / cos² θ, up to 1.3 per radian (blue, 25° off
                // axis), makes the value vary by σ ≈ 3.2% over the pixel's ~5°: 0.4% for the
                // mean of 64 passes, and 2% is 5σ (the mean's offset by the curvature is
                // smaller).
                const float expected = Le[c] * std::exp(-sigmaA[c] / cosTheta);
                EXPECT_NEAR(image.at(x, y)[c], expected, 0.02f * expected)
                    << "pixel " << x << ", " << y << " channel " << c;
            }
        }
}

TEST(MediumWalk, SppmFurnaceWithAScatteringMedium) {
    // SPPM in the fog furnace (g = 0.3): camera paths that collide in the fog leave volumetric
    // visible points that take the photons' collisions within their sphere; those that reach
    // a wall leave surface points.
    const std::string text = fogFurnace(0.3f, R"("fov": 90, )");
    SceneDescription d = parse(text);
    d.render.photonsPerPass = 20000;
    d.render.initialRadius = 0.2f;
    Scene scene(std::move(d));
    SppmRenderer sppm(scene);
    SppmState st = sppm.initialState();
    SppmControl control;
    control.passes = 16;
    Stats stats;
    sppm.run(st, control, Progress::Style::Quiet, stats);
    const Image image = sppm.image(st);
    double sum = 0;
    for (const RGB& p : image.pixels) sum += p.average();
    // 4/3 within 3σ: over seeds 0..9 the image mean is 1.3328 ± 0.0134 (σ; the photons of a
    // pass are shared by all pixels, so their noise does not average over the image), 1.3446
    // for seed 0. The walls alone would give 4/3 too in this isotropic field:
    // SppmSeesAnEmitterThroughAnAbsorbingSlab checks the camera paths' attenuation.
    EXPECT_NEAR(sum / static_cast<double>(image.pixels.size()), 4.0 / 3.0, 0.04);
}

}  // namespace
}  // namespace pm
