// Photon tracing, the Embree ceiling it runs under, and the camera pass, all on the built-in
// default scene (scenes/cornell-box.json); the path tracer's cost per camera sample with and
// without textures, on that scene and (PHOTONMAP_CLASSROOM=path/to/classroom/scene-v4.pbrt) on
// Bitterli's classroom. Figures and commands: docs/performance.md.
// Rates are per wall-clock second; the CPU column is the whole process's CPU time, which shows
// when other work on the machine took cores away from a run.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <variant>
#include <vector>

#include "core/rng.h"
#include "core/sampling.h"
#include "default_scene.h"
#include "io/pbrt/pbrt_scene.h"
#include "io/pbrt/textures.h"
#include "io/scene_json.h"
#include "photon/photon_tracer.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace pm {
namespace {

/// The default scene as the photon mapper renders it (SPPM, the default integrator, would
/// guide the emission).
SceneDescription defaultDescription() {
    SceneDescription desc =
        parseScene(kDefaultSceneJson, "<built-in>", std::filesystem::current_path(), nullptr);
    desc.render.integrator = Integrator::PhotonMap;
    return desc;
}

const Scene& defaultScene() {
    static const Scene scene(defaultDescription());
    return scene;
}

/// Limits oneTBB to one worker when range(last) is 1 (the single-threaded variants).
std::unique_ptr<tbb::global_control> threadLimit(const benchmark::State& state, int arg) {
    if (state.range(arg) != 1) return nullptr;
    return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, 1);
}

/// tracePhotons as buildPhotonMaps calls it in full mode: args are the global and caustic photon
/// counts and 1 for one thread (0: all cores). Items are photon paths (emitted photons, both
/// passes).
void BM_TracePhotons(benchmark::State& state) {
    const Scene& scene = defaultScene();
    auto limit = threadLimit(state, 2);
    const RenderSettings& s = scene.settings();
    PhotonTracingOptions opt;
    opt.globalPhotons = state.range(0);
    opt.causticPhotons = state.range(1);
    opt.projectionMaps = s.projectionMaps;
    opt.projectionResolution = s.projectionResolution;
    opt.maxDepth = s.maxDepth;
    opt.irradianceStride = 4;  // the renderer's, with precomputed irradiance (full mode)
    size_t stored = 0;
    for (auto _ : state) {
        PhotonTracingResult r = tracePhotons(scene, opt);
        stored += r.global.size() + r.caustic.size();
        benchmark::DoNotOptimize(r.global.data());
        ++opt.seed;
    }
    const auto paths = static_cast<double>(opt.globalPhotons + opt.causticPhotons);
    state.SetItemsProcessed(state.iterations() * (opt.globalPhotons + opt.causticPhotons));
    // Every diffuse hit of a global path is stored, so stored / path is (for global-only runs)
    // the mean number of diffuse hits per path: a lower bound on the rays it cast.
    state.counters["stored/path"] =
        static_cast<double>(stored) / (paths * static_cast<double>(state.iterations()));
}

/// 2^20 incoherent rays: origins uniform in the box's interior, directions uniform.
const std::vector<Ray>& randomRays() {
    static const std::vector<Ray> rays = [] {
        const Bounds3& b = defaultScene().bounds();
        const Vec3 lo = b.lo + b.diagonal() * 0.01f, size = b.diagonal() * 0.98f;
        Rng rng(7, 0);
        std::vector<Ray> r(1 << 20);
        for (Ray& ray : r) {
            const float x = rng.uniform(), y = rng.uniform(), z = rng.uniform();
            const float u1 = rng.uniform(), u2 = rng.uniform();
            ray = Ray{lo + Vec3{x * size.x, y * size.y, z * size.z}, sampleUniformSphere(u1, u2)};
        }
        return r;
    }();
    return rays;
}

/// Embree's ceiling: a bare parallel loop of Scene::intersect (rtcIntersect1) or, with
/// range(0) = 1, Scene::occluded (rtcOccluded1) over randomRays(). range(1) = 1: one thread.
void BM_EmbreeRays(benchmark::State& state) {
    const Scene& scene = defaultScene();
    const std::vector<Ray>& rays = randomRays();
    auto limit = threadLimit(state, 1);
    const bool occlusion = state.range(0) == 1;
    for (auto _ : state) {
        const size_t hits = tbb::parallel_reduce(
            tbb::blocked_range<size_t>(0, rays.size(), 4096), size_t{0},
            [&](const tbb::blocked_range<size_t>& range, size_t n) {
                for (size_t i = range.begin(); i < range.end(); ++i) {
                    SurfaceHit hit;
                    n += occlusion ? scene.occluded(rays[i]) : scene.intersect(rays[i], hit);
                }
                return n;
            },
            [](size_t a, size_t b) { return a + b; });
        benchmark::DoNotOptimize(hits);
    }
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(rays.size()));
    state.SetLabel(occlusion ? "occluded" : "intersect");
}

/// Everything before the camera pass at the default settings (full mode): tracing, both
/// kd-tree builds and the precomputed irradiance.
void BM_BuildPhotonMaps(benchmark::State& state) {
    const Scene& scene = defaultScene();
    for (auto _ : state) {
        Stats stats;
        PhotonMaps maps = buildPhotonMaps(scene, stats);
        benchmark::DoNotOptimize(maps.global.size());
        state.counters["tracing_s"] = stats.photonTracingSeconds;
        state.counters["kd_build_s"] = stats.mapBuildSeconds;
        state.counters["irradiance_s"] = stats.irradianceSeconds;
    }
    const RenderSettings& s = scene.settings();
    state.SetItemsProcessed(state.iterations() * (s.photons + s.causticPhotons));
}

/// The camera pass alone (maps built once, untimed) at 128x128, spp 1. range(0): 0 for photons
/// mode, else full mode with that many gather rays; range(1): precomputed irradiance on (1) or
/// off (0). Items are pixels; "gather_rays" is the nominal count pixels x spp x gather_rays
/// (one final gather per camera sample; glass splits and escaping rays are not counted).
void BM_CameraPass(benchmark::State& state) {
    const bool photonsMode = state.range(0) == 0;
    SceneDescription desc = defaultDescription();
    desc.camera.width = desc.camera.height = 128;
    desc.render.spp = 1;
    desc.render.mode = photonsMode ? RenderMode::Photons : RenderMode::Full;
    desc.render.gatherRays = static_cast<int>(state.range(0));
    desc.render.precomputeIrradiance = state.range(1) == 1;
    const Scene scene(std::move(desc));
    Stats stats;
    const PhotonMaps maps = buildPhotonMaps(scene, stats);
    for (auto _ : state) {
        Stats stats;
        Image image = renderImage(scene, maps, Progress::Style::Quiet, stats);
        benchmark::DoNotOptimize(image.at(0, 0));
    }
    const int64_t pixels = 128 * 128;
    state.SetItemsProcessed(state.iterations() * pixels);
    if (!photonsMode)
        state.counters["gather_rays"] =
            benchmark::Counter(static_cast<double>(state.iterations() * pixels * state.range(0)),
                               benchmark::Counter::kIsRate);
    state.SetLabel(photonsMode ? "photons" : "full");
}

/// Every texture of Jensen's materials in `desc` replaced by its value over the whole surface
/// (an image's mean), every alpha too, and bump and normal maps dropped: the same scene with
/// uniform materials. pbrt-v4's material models keep their textures (the texture set stays, so
/// their indices stay valid): the default scene's textures are all Jensen diffuse colours.
void removeTextures(SceneDescription& desc) {
    const TextureSet& set = desc.textures;
    for (Material& m : desc.materials) {
        if (JensenModel* j = m.jensen()) {
            for (RGBParam* p : {&j->diffuse, &j->specular, &j->transmission, &j->glossy})
                *p = RGBParam(pbrt::wholeSurfaceValue(*p, set));
            j->exponent = FloatParam(pbrt::wholeSurfaceValue(j->exponent, set));
        }
        m.displacement = FloatParam(0);
        m.normalMap = -1;
    }
    for (TriangleMesh& mesh : desc.meshes)
        mesh.alpha = FloatParam(pbrt::wholeSurfaceValue(mesh.alpha, set));
    for (Sphere& sphere : desc.spheres)
        sphere.alpha = FloatParam(pbrt::wholeSurfaceValue(sphere.alpha, set));
}

/// removeTextures, and then every material but the dielectrics a Lambertian: of its base's
/// reflectance for the coated diffuse ones, of 0.8 for the conductors and the rest. Classroom
/// as it rendered before pbrt-v4's material models (issue 13's "uniform materials").
void makeLambertian(SceneDescription& desc) {
    removeTextures(desc);
    for (Material& m : desc.materials) {
        if (m.jensen() || std::holds_alternative<DielectricModel>(m.model) ||
            std::holds_alternative<ThinDielectricModel>(m.model))
            continue;
        JensenModel lambertian;
        lambertian.diffuse = RGBParam(RGB(0.8f));
        if (const auto* c = std::get_if<CoatedDiffuseModel>(&m.model))
            lambertian.diffuse = RGBParam(pbrt::wholeSurfaceValue(c->reflectance, desc.textures));
        m.model = lambertian;
    }
}

/// The default scene with each diffuse colour an image texture: a 256×256 grey pattern of 8-bit
/// sRGB texels, trilinear, scaled to the material's mean albedo (as many lookups per hit as an
/// image-textured interior, at about the same brightness).
SceneDescription texturedDefaultScene() {
    SceneDescription desc = defaultDescription();
    TexelImage image;
    image.format = TexelImage::Format::U8;
    image.width = image.height = 256;
    image.channels = 3;
    image.u8.resize(std::size_t(256) * 256 * 3);
    Rng rng(3, 0);
    for (uint8_t& texel : image.u8) texel = uint8_t(128 + rng.uniform() * 127);
    ColorEncoding srgb;
    srgb.kind = ColorEncoding::Kind::Srgb;
    auto mip = std::make_shared<const MipMap>(std::move(image), srgb);
    const float mean = mip->texel<float>(mip->levels() - 1, 0, 0, WrapMode::Repeat);
    for (Material& m : desc.materials) {
        JensenModel* j = m.jensen();
        if (!j || j->diffuse.value.isBlack()) continue;
        ImageTexture<RGB> t;
        t.image = mip;
        t.filter.filter = FilterFunction::Trilinear;
        t.scale = j->diffuse.value.average() / mean;
        j->diffuse = RGBParam(j->diffuse.value, desc.textures.add(RGBTexture(t)));
    }
    return desc;
}

/// The path tracer's camera pass at spp 1 (Scene built once, untimed): range(0) 0 for the
/// default scene, 1 for classroom at 320×180 (PHOTONMAP_CLASSROOM; skipped without it);
/// range(1) 1 with its textures, 0 with each replaced by its mean, 2 (classroom) with
/// Lambertian materials too (makeLambertian). Items are camera samples.
void BM_PathSamples(benchmark::State& state) {
    const bool classroom = state.range(0) == 1, textured = state.range(1) == 1;
    const bool lambertian = state.range(1) == 2;
    SceneDescription desc;
    if (classroom) {
        const char* file = std::getenv("PHOTONMAP_CLASSROOM");
        if (!file) {
            state.SkipWithError("set PHOTONMAP_CLASSROOM to classroom's scene-v4.pbrt");
            return;
        }
        std::vector<std::string> warnings;
        desc = loadPbrtScene(file, &warnings);
        desc.camera.width = 320;
        desc.camera.height = 180;
        if (lambertian)
            makeLambertian(desc);
        else if (!textured)
            removeTextures(desc);
    } else {
        desc = textured ? texturedDefaultScene() : defaultDescription();
        desc.camera.width = desc.camera.height = 128;
    }
    desc.render.integrator = Integrator::Path;
    desc.render.spp = 1;
    const Scene scene(std::move(desc));
    for (auto _ : state) {
        RenderResult r = render(scene, Progress::Style::Quiet);
        benchmark::DoNotOptimize(r.image.at(0, 0));
    }
    state.SetItemsProcessed(state.iterations() * scene.camera().width() * scene.camera().height());
    state.SetLabel(std::string(classroom ? "classroom" : "default") + (textured     ? ", textured"
                                                                       : lambertian ? ", Lambertian"
                                                                                    : ", uniform"));
}

BENCHMARK(BM_TracePhotons)
    ->ArgNames({"global", "caustic", "1thread"})
    ->Args({200'000, 100'000, 0})
    ->Args({200'000, 0, 0})
    ->Args({0, 100'000, 0})
    ->Args({1'000'000, 500'000, 0})
    ->Args({200'000, 100'000, 1})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EmbreeRays)
    ->ArgNames({"occluded", "1thread"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildPhotonMaps)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PathSamples)
    ->ArgNames({"classroom", "textured"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Args({1, 2})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CameraPass)
    ->ArgNames({"gather_rays", "precompute"})
    ->Args({0, 0})
    ->Args({16, 1})
    ->Args({64, 1})
    ->Args({16, 0})
    ->Args({64, 0})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pm

BENCHMARK_MAIN();
