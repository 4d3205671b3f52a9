// photonmap: the command line. Parses options, loads the scene, runs the library's pipeline,
// writes the files. Errors become one message on stderr and exit code 1 (2 for misuse).
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "core/error.h"
#include "default_scene.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "io/scene_json.h"
#include "io/stats_json.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace {

constexpr int kExitError = 1;
constexpr int kExitUsage = 2;

/// Options of `photonmap render`; unset optionals leave the scene file's values.
struct RenderOptions {
    std::string scene;
    std::string output;
    std::optional<int> width, height, spp, k, gatherRays, threads;
    std::optional<int64_t> photons, causticPhotons;
    std::optional<float> maxRadius, exposure;
    std::optional<uint64_t> seed;
    std::optional<std::string> mode;
    bool noProjectionMaps = false;
    bool coneFilter = false;
    std::string stats;
    bool quiet = false;
};

void addRenderOptions(CLI::App& cmd, RenderOptions& o) {
    cmd.add_option("scene", o.scene, "Scene file (JSON); the built-in Cornell box if omitted")
;
    cmd.add_option("-o,--output", o.output, "Output image: .png, .exr or .pfm")->required();
    cmd.add_option("--width", o.width, "Image width in pixels")->check(CLI::Range(1, 16384));
    cmd.add_option("--height", o.height, "Image height in pixels")->check(CLI::Range(1, 16384));
    cmd.add_option("--spp", o.spp, "Jittered camera samples per pixel")
        ->check(CLI::Range(1, 1 << 16));
    cmd.add_option("--photons", o.photons, "Photons emitted for the global map")
        ->check(CLI::Range(int64_t{0}, int64_t{1} << 31));
    cmd.add_option("--caustic-photons", o.causticPhotons,
                   "Photons emitted toward specular objects for the caustic map")
        ->check(CLI::Range(int64_t{0}, int64_t{1} << 31));
    cmd.add_option("--k", o.k, "Photons per radiance estimate")->check(CLI::Range(1, 10000));
    cmd.add_option("--max-radius", o.maxRadius, "Largest radius of a radiance estimate")
        ->check(CLI::PositiveNumber);
    cmd.add_option("--gather-rays", o.gatherRays, "Final-gathering rays per diffuse hit")
        ->check(CLI::Range(0, 1 << 16));
    cmd.add_option("--mode", o.mode,
                   "full: direct + caustics + final gathering; photons: global map seen directly")
        ->check(CLI::IsMember({"full", "photons"}));
    cmd.add_flag("--no-projection-maps", o.noProjectionMaps,
                 "Emit photons in every direction instead of only toward geometry");
    cmd.add_flag("--cone-filter", o.coneFilter, "Cone filter on the caustic estimate");
    cmd.add_option("--threads", o.threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 4096));
    cmd.add_option("--seed", o.seed, "Random seed");
    cmd.add_option("--exposure", o.exposure, "Exposure in stops for .png output");
    cmd.add_option("--stats", o.stats, "Write statistics as JSON to this file");
    cmd.add_flag("-q,--quiet", o.quiet, "No progress output");
}

/// Command-line values override the scene's "render" block and camera size.
void applyOverrides(const RenderOptions& o, pm::SceneDescription& desc) {
    pm::RenderSettings& r = desc.render;
    if (o.width) desc.camera.width = *o.width;
    if (o.height) desc.camera.height = *o.height;
    if (o.spp) r.spp = *o.spp;
    if (o.photons) r.photons = *o.photons;
    if (o.causticPhotons) r.causticPhotons = *o.causticPhotons;
    if (o.k) r.k = *o.k;
    if (o.maxRadius) r.maxRadius = *o.maxRadius;
    if (o.gatherRays) r.gatherRays = *o.gatherRays;
    if (o.mode) r.mode = *o.mode == "photons" ? pm::RenderMode::Photons : pm::RenderMode::Full;
    if (o.noProjectionMaps) r.projectionMaps = false;
    if (o.coneFilter) r.coneFilter = true;
    if (o.seed) r.seed = *o.seed;
    if (o.exposure) r.exposure = *o.exposure;
}

int runRender(const RenderOptions& o) {
    // Fail fast on output paths, before any work and without creating a file.
    pm::checkImageWritable(o.output);
    if (!o.stats.empty()) pm::checkWritable(o.stats);

    std::vector<std::string> warnings;
    pm::SceneDescription desc =
        o.scene.empty() ? pm::parseScene(pm::kDefaultSceneJson, "<built-in cornell-box.json>",
                                         std::filesystem::current_path(), &warnings)
                        : pm::loadScene(o.scene, &warnings);
    for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    applyOverrides(o, desc);

    std::optional<tbb::global_control> threads;
    if (o.threads) threads.emplace(tbb::global_control::max_allowed_parallelism, *o.threads);

    pm::Scene scene(std::move(desc));
    pm::RenderResult result = pm::render(scene, pm::Progress::defaultStyle(o.quiet));
    pm::writeImage(o.output, result.image, scene.settings().exposure);
    if (!o.stats.empty()) pm::writeStatsJson(o.stats, result.stats);
    if (!o.quiet)
        std::fprintf(stderr, "wrote %s (%dx%d) in %.2f s: %lld global, %lld caustic photons\n",
                     o.output.c_str(), result.image.width, result.image.height,
                     result.stats.totalSeconds,
                     static_cast<long long>(result.stats.globalMapPhotons),
                     static_cast<long long>(result.stats.causticMapPhotons));
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"photonmap: global illumination by photon mapping (Jensen)"};
    app.require_subcommand(1);
    RenderOptions renderOptions;
    CLI::App* render = app.add_subcommand("render", "Render a scene to an image");
    addRenderOptions(*render, renderOptions);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr,
                     "photonmap: %s\nRun 'photonmap --help' or 'photonmap render --help'.\n",
                     e.what());
        return kExitUsage;
    }
    try {
        if (render->parsed()) return runRender(renderOptions);
    } catch (const pm::Error& e) {
        std::fprintf(stderr, "photonmap: error: %s\n", e.what());
        return kExitError;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "photonmap: error: %s\n", e.what());
        return kExitError;
    }
    return 0;
}
