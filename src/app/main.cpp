// photonmap: the command line. Parses options, loads the scene, runs the library's pipeline,
// writes the files. Errors become one message on stderr and exit code 1 (2 for misuse).
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <string>

#include "app/interrupt.h"
#include "core/error.h"
#include "core/image_compare.h"
#include "core/peak_memory.h"
#include "default_scene.h"
#include "distributed/agreement.h"
#include "distributed/cluster.h"
#include "distributed/fault_injection.h"
#include "io/atomic_file.h"
#include "io/checkpoint.h"
#include "io/comparison_report.h"
#include "io/image_io.h"
#include "io/pbrt/pbrt_scene.h"
#include "io/scene_json.h"
#include "io/stats_json.h"
#include "render/memory_estimate.h"
#include "render/progressive.h"
#include "render/renderer.h"
#include "render/sppm.h"
#include "scene/scene.h"

namespace {

constexpr int kExitError = 1;
constexpr int kExitUsage = 2;

/// For testing the fault handling of a run on several ranks (hidden options): rank `rank`
/// fails while loading ("start") or instead of entering its N-th collective operation.
struct FaultOptions {
    std::optional<int> rank;
    std::string at;
};

/// Options of `photonmap render`; unset optionals leave the scene file's values.
struct RenderOptions {
    std::string scene;
    std::string output;
    std::optional<int> width, height, spp, k, gatherRays, threads;
    std::optional<int64_t> photons, causticPhotons;
    std::optional<float> maxRadius, exposure;
    std::optional<uint64_t> seed, maxMemory;
    std::optional<std::string> integrator, mode;
    bool noProjectionMaps = false;
    std::optional<std::string> causticFilter;
    std::optional<std::string> filter;
    std::optional<int> causticK;
    std::optional<float> causticMaxRadius;
    bool noPrecompute = false;
    bool gatherImportance = false;
    bool guideEmission = false;
    std::string stats;
    bool quiet = false;
    bool strict = false;
    // Progressive rendering (SPPM and the progressive renderer of the other integrators).
    std::optional<int> passes;
    std::optional<double> seconds, writeEvery;
    std::optional<float> alpha;
    // SPPM (--integrator sppm) only.
    std::optional<int64_t> photonsPerPass;
    std::optional<float> initialRadius;
    std::string checkpoint;
    FaultOptions fault;
    bool anySppmOnlyOption() const {
        return photonsPerPass || initialRadius || !checkpoint.empty();
    }
};

/// Command-line misuse found after the scene is loaded (exit 2, like a parse error).
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Validators for what CLI11 lets through: an unknown output extension, NaN, infinities and
// negative seeds are command-line misuse (exit 2), not errors found after loading the scene.
const CLI::Validator kImageExtension(
    [](const std::string& path) {
        std::string ext = std::filesystem::path(path).extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(),
                       [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        const std::vector<std::string>& known = pm::supportedImageExtensions();
        if (std::find(known.begin(), known.end(), ext) != known.end()) return std::string();
        return "'" + path + "' has " + (ext.empty() ? "no extension" : "extension '" + ext + "'") +
               ": use .png, .exr or .pfm";
    },
    "", "IMAGE");
const CLI::Validator kFinite(
    [](const std::string& s) {
        double x = 0;
        return CLI::detail::lexical_cast(s, x) && std::isfinite(x)
                   ? std::string()
                   : "'" + s + "' is not a finite number";
    },
    "FINITE", "FINITE");
const CLI::Validator kFinitePositive(
    [](const std::string& s) {
        double x = 0;
        return CLI::detail::lexical_cast(s, x) && std::isfinite(x) && x > 0
                   ? std::string()
                   : "'" + s + "' is not a finite number > 0";
    },
    "> 0", "FINITE_POSITIVE");
const CLI::Validator kOpenUnitInterval(
    [](const std::string& s) {
        double x = 0;
        return CLI::detail::lexical_cast(s, x) && x > 0 && x < 1
                   ? std::string()
                   : "'" + s + "' is not a number in (0, 1)";
    },
    "(0, 1)", "OPEN_UNIT_INTERVAL");
const CLI::Validator kNonNegativeInteger(
    [](const std::string& s) {
        return !s.empty() && std::all_of(s.begin(), s.end(),
                                         [](unsigned char c) { return std::isdigit(c) != 0; })
                   ? std::string()
                   : "'" + s + "' is not an integer >= 0";
    },
    ">= 0", "NON_NEGATIVE_INTEGER");

void addFaultOptions(CLI::App& cmd, FaultOptions& f) {
    // Group "": not listed by --help (docs/distributed.md describes them).
    cmd.add_option("--fail-rank", f.rank, "Testing: the rank that fails (see --fail-at)")
        ->group("")
        ->check(CLI::NonNegativeNumber);
    cmd.add_option("--fail-at", f.at,
                   "Testing: 'start' (while loading) or N, instead of its N-th collective")
        ->group("")
        ->check(CLI::IsMember({"start"}) | CLI::PositiveNumber);
}

/// Throws on the rank --fail-at start names.
void failAtStart(const FaultOptions& f, const pm::Cluster& cluster) {
    if (f.rank && *f.rank == cluster.rank() && f.at == "start")
        throw pm::Error("failure injected for testing (--fail-at start)");
}

/// The cluster a render runs on: `cluster`, or the one failing where --fail-at N says.
std::optional<pm::FaultInjectingCluster> faultyCluster(const FaultOptions& f,
                                                       const pm::Cluster& cluster) {
    std::optional<pm::FaultInjectingCluster> faulty;
    if (f.rank && !f.at.empty() && f.at != "start")
        faulty.emplace(cluster, *f.rank, std::stoi(f.at));
    return faulty;
}

void addRenderOptions(CLI::App& cmd, RenderOptions& o) {
    cmd.add_option("scene", o.scene,
                   "Scene file: JSON, or pbrt-v4 (.pbrt); the built-in Cornell box if omitted");
    cmd.add_option("-o,--output", o.output, "Output image: .png, .exr or .pfm")
        ->required()
        ->check(kImageExtension);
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
        ->check(kFinitePositive);
    cmd.add_option("--gather-rays", o.gatherRays, "Final-gathering rays per diffuse hit")
        ->check(CLI::Range(0, 1 << 16));
    cmd.add_option("--integrator", o.integrator,
                   "photonmap: Jensen's photon mapper (default); path: unbiased reference path "
                   "tracer (no photons); light: light tracer, photons splatted into the camera "
                   "(reference for caustics); sppm: stochastic progressive photon mapping")
        ->check(CLI::IsMember({"photonmap", "path", "light", "sppm"}));
    cmd.add_option("--mode", o.mode,
                   "full: direct + caustics + final gathering; photons: global map seen directly")
        ->check(CLI::IsMember({"full", "photons"}));
    cmd.add_flag("--no-projection-maps", o.noProjectionMaps,
                 "Emit photons in every direction instead of only toward geometry");
    cmd.add_option("--caustic-k", o.causticK, "Photons per caustic estimate (default k / 2)")
        ->check(CLI::Range(1, 100000));
    cmd.add_option("--caustic-max-radius", o.causticMaxRadius,
                   "Largest radius of a caustic estimate (default max-radius / 4)")
        ->check(CLI::PositiveNumber);
    cmd.add_option("--caustic-filter", o.causticFilter, "Caustic estimate filter (default cone)")
        ->check(CLI::IsMember({"box", "cone", "gaussian"}));
    cmd.add_option("--filter", o.filter,
                   "Pixel filter, with pbrt-v4's default radius (default: the scene's; box for "
                   "JSON, gaussian for pbrt)")
        ->check(CLI::IsMember({"box", "triangle", "gaussian", "mitchell", "sinc", "lanczos"}));
    cmd.add_flag("--no-precompute", o.noPrecompute,
                 "Final gathering estimates from the photons at every gather ray instead of "
                 "looking up irradiance precomputed at every 4th photon (Christensen)");
    cmd.add_flag("--gather-importance", o.gatherImportance,
                 "Importance-sample final-gather rays from the photons' directions (Jensen 1995)");
    cmd.add_flag("--guide-emission", o.guideEmission,
                 "Emit photons where the camera looks: a pilot of photons finds which parts of "
                 "each light's emission reach what the camera sees (interiors lit through "
                 "windows)");
    cmd.add_option("--threads", o.threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 4096));
    cmd.add_option("--seed", o.seed, "Random seed")->check(kNonNegativeInteger);
    cmd.add_option("--exposure", o.exposure, "Exposure in stops for .png output")->check(kFinite);
    cmd.add_option("--max-memory", o.maxMemory,
                   "Refuse renders estimated to need more memory than this (e.g. 8GB, 512MiB; "
                   "default: what the machine has available)")
        ->transform(CLI::AsSizeValue(true))
        ->check(CLI::Range(uint64_t{1}, std::numeric_limits<uint64_t>::max()));
    cmd.add_option("--stats", o.stats, "Write statistics as JSON to this file");
    cmd.add_flag("-q,--quiet", o.quiet, "No progress output");
    cmd.add_flag("--strict", o.strict,
                 "pbrt files: whatever is ignored (unsupported directives, shapes, parameters) is "
                 "an error instead of a warning");
    cmd.add_option("--passes", o.passes,
                   "Passes to render and average (default: 64 for sppm, 1 for the others; "
                   "unbounded with --time)")
        ->check(CLI::Range(1, 1 << 30));
    cmd.add_option("--time", o.seconds,
                   "Wall-clock budget in seconds; no pass starts after it (one always runs)")
        ->check(kFinitePositive);
    cmd.add_option("--photons-per-pass", o.photonsPerPass, "SPPM: photons emitted per pass")
        ->check(CLI::Range(int64_t{1}, int64_t{1} << 31));
    cmd.add_option("--initial-radius", o.initialRadius,
                   "SPPM: first search radius (default: 2 pixel footprints at the scene's median "
                   "camera distance)")
        ->check(kFinitePositive);
    cmd.add_option("--alpha", o.alpha,
                   "Fraction of new photons kept per pass (sppm) or the radii's shrinking from "
                   "pass to pass (photonmap, Knaus and Zwicker); default 2/3")
        ->check(kOpenUnitInterval);
    cmd.add_option("--write-every", o.writeEvery,
                   "Rewrite the image (and the sppm checkpoint) every this many seconds")
        ->check(kFinitePositive);
    cmd.add_option("--checkpoint", o.checkpoint,
                   "SPPM: save the progressive state here (with --write-every and at the end) "
                   "for 'photonmap resume'");
    addFaultOptions(cmd, o.fault);
    // The statistics written over the image would lose the render silently.
    cmd.callback([&o] {
        namespace fs = std::filesystem;
        auto where = [](const std::string& p) { return fs::weakly_canonical(fs::absolute(p)); };
        if (!o.stats.empty() && where(o.stats) == where(o.output))
            throw CLI::ValidationError("--stats", "'" + o.stats + "' is also the output image");
    });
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
    if (o.integrator)
        r.integrator = *o.integrator == "path"    ? pm::Integrator::Path
                       : *o.integrator == "light" ? pm::Integrator::Light
                       : *o.integrator == "sppm"  ? pm::Integrator::Sppm
                                                  : pm::Integrator::PhotonMap;
    if (o.mode) r.mode = *o.mode == "photons" ? pm::RenderMode::Photons : pm::RenderMode::Full;
    if (o.noProjectionMaps) r.projectionMaps = false;
    if (o.causticK) r.causticK = *o.causticK;
    if (o.causticMaxRadius) r.causticMaxRadius = *o.causticMaxRadius;
    if (o.causticFilter)
        r.causticFilter = *o.causticFilter == "box"    ? pm::EstimateFilter::Box
                          : *o.causticFilter == "cone" ? pm::EstimateFilter::Cone
                                                       : pm::EstimateFilter::Gaussian;
    if (o.filter) r.filter = pm::PixelFilterDesc::defaults(*pm::pixelFilterType(*o.filter));
    if (o.noPrecompute) r.precomputeIrradiance = false;
    if (o.gatherImportance) r.gatherImportance = true;
    if (o.guideEmission) r.guideEmission = true;
    if (o.seed) r.seed = *o.seed;
    if (o.maxMemory) r.maxMemoryBytes = *o.maxMemory;
    if (o.exposure) r.exposure = *o.exposure;
    if (o.passes) r.passes = *o.passes;
    if (o.photonsPerPass) r.photonsPerPass = *o.photonsPerPass;
    if (o.initialRadius) r.initialRadius = *o.initialRadius;
    if (o.alpha) r.alpha = *o.alpha;
}

// ---- SPPM runs: time budgets, snapshots, checkpoints, SIGINT -------------------------------

bool isPbrt(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext == ".pbrt";
}

constexpr const char* kBuiltInSceneName = "<built-in cornell-box.json>";

/// What a checkpoint records of the scene: every file it was read from, hashed; the built-in
/// scene's text when there is no scene file.
std::vector<pm::SceneInput> sceneInputs(const std::string& scenePath,
                                        const pm::SceneDescription& desc) {
    if (scenePath.empty()) return {{kBuiltInSceneName, pm::fnv1a64(pm::kDefaultSceneJson)}};
    return pm::hashSceneInputs(desc.inputs);
}

/// One SPPM run, fresh or resumed.
struct SppmJob {
    pm::SceneDescription desc;
    pm::SppmCheckpoint checkpoint;  ///< scene path and hash, output; state if resumed
    bool resumed = false;
    int passes = 0;
    std::optional<double> seconds, writeEvery;
    std::string checkpointPath, stats;
    bool quiet = false;
    FaultOptions fault;
};

/// Every rank runs the passes; rank 0 alone writes the image, checkpoint and stats and prints.
int runSppm(SppmJob job, const pm::Cluster& cluster) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::optional<pm::FaultInjectingCluster> faulty = faultyCluster(job.fault, cluster);
    std::optional<pm::Scene> scenePlace;
    std::optional<pm::SppmRenderer> sppmPlace;
    pm::SppmCheckpoint& ck = job.checkpoint;
    pm::agreeOn(cluster, [&] {
        scenePlace.emplace(std::move(job.desc));
        pm::checkMemory(*scenePlace, scenePlace->settings().maxMemoryBytes);
        sppmPlace.emplace(*scenePlace, faulty ? &*faulty : &cluster);
        if (!job.resumed) return;
        try {
            sppmPlace->checkState(ck.state);
        } catch (const pm::Error& e) {
            throw pm::Error(pm::FileLoc{job.checkpointPath}, e.message());
        }
    });
    const pm::Scene& scene = *scenePlace;
    const pm::SppmRenderer& sppm = *sppmPlace;
    if (!job.resumed) {
        ck.state = sppm.initialState();
        ck.settings = pm::SppmCheckpointSettings::of(scene.camera().desc(), scene.settings(),
                                                     sppm.initialRadius(), job.passes,
                                                     job.seconds.value_or(0.0));
    }
    const float exposure = scene.settings().exposure;
    auto save = [&](const pm::SppmState& state) {
        if (!cluster.isRoot()) return;
        pm::writeImage(ck.output, sppm.image(state), exposure);
        if (job.checkpointPath.empty()) return;
        // The checkpoint holds a copy of the state: write the one being run.
        pm::SppmCheckpoint snapshot{ck.scenePath, ck.inputs, ck.output, ck.settings, {}};
        snapshot.state = state;
        pm::writeCheckpoint(job.checkpointPath, snapshot);
    };

    pm::SppmControl control;
    control.passes = job.passes;
    control.seconds = job.seconds;
    control.cancel = &pm::app::interrupted();
    if (job.writeEvery) {
        control.snapshotSeconds = *job.writeEvery;
        control.onSnapshot = save;
    }
    pm::Stats stats;
    {
        // Until the last file is written: a second signal then still ends the process at once.
        // Under mpirun the signals are mpirun's way of ending the job: they keep their default.
        std::optional<pm::app::InterruptScope> interruptible;
        if (cluster.size() == 1) interruptible.emplace();
        sppm.run(ck.state, control, pm::Progress::defaultStyle(job.quiet), stats);
        save(ck.state);
    }
    if (!cluster.isRoot()) return 0;
    stats.totalSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats.peakMemoryBytes = pm::peakMemoryBytes();
    if (!job.stats.empty()) pm::writeStatsJson(job.stats, stats);
    if (!job.quiet) {
        std::fprintf(stderr, "wrote %s (%dx%d) after %d passes in %.2f s%s%s\n", ck.output.c_str(),
                     ck.state.width, ck.state.height, ck.state.pass, stats.totalSeconds,
                     job.checkpointPath.empty() ? "" : ", checkpoint ", job.checkpointPath.c_str());
        if (pm::app::interrupted().load())
            std::fprintf(stderr, "interrupted after pass %d%s%s\n", ck.state.pass,
                         job.checkpointPath.empty() ? "" : ": continue with photonmap resume ",
                         job.checkpointPath.c_str());
    }
    return 0;
}

/// Options of `photonmap resume`.
struct ResumeOptions {
    std::string checkpoint;
    std::string output;
    std::optional<int> passes, threads;
    std::optional<double> seconds, writeEvery;
    std::string stats;
    bool quiet = false;
    FaultOptions fault;
};

void addResumeOptions(CLI::App& cmd, ResumeOptions& o) {
    cmd.add_option("checkpoint", o.checkpoint, "Checkpoint written by --checkpoint")->required();
    cmd.add_option("-o,--output", o.output, "Output image (default: the first run's)")
        ->check(kImageExtension);
    CLI::Option* passes =
        cmd.add_option("--passes", o.passes,
                       "Passes in total, those done included (default: the first run's target)")
            ->check(CLI::Range(1, 1 << 30));
    cmd.add_option("--time", o.seconds, "Wall-clock budget of this run in seconds")
        ->check(kFinitePositive)
        ->excludes(passes);
    cmd.add_option("--write-every", o.writeEvery,
                   "Rewrite the image and checkpoint every this many seconds")
        ->check(kFinitePositive);
    cmd.add_option("--threads", o.threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 4096));
    cmd.add_option("--stats", o.stats, "Write statistics as JSON to this file");
    cmd.add_flag("-q,--quiet", o.quiet, "No progress output");
    addFaultOptions(cmd, o.fault);
}

int runResume(const ResumeOptions& o, const pm::Cluster& cluster) {
    SppmJob job;
    job.resumed = true;
    job.checkpointPath = o.checkpoint;
    job.fault = o.fault;
    pm::SppmCheckpoint& ck = job.checkpoint;
    // Every rank reads the checkpoint and the scene; all stop together if any cannot.
    pm::agreeOn(cluster, [&] {
        failAtStart(o.fault, cluster);
        job.checkpoint = pm::readCheckpoint(o.checkpoint);
        if (!o.output.empty()) ck.output = o.output;
        if (cluster.isRoot()) {
            pm::checkImageWritable(ck.output);
            pm::checkWritable(o.checkpoint);
            if (!o.stats.empty()) pm::checkWritable(o.stats);
        }

        std::vector<std::string> warnings;  // printed by the first run
        job.desc = ck.scenePath.empty()   ? pm::parseScene(pm::kDefaultSceneJson, kBuiltInSceneName,
                                                           std::filesystem::current_path(), &warnings)
                   : isPbrt(ck.scenePath) ? pm::loadPbrtScene(ck.scenePath, &warnings)
                                          : pm::loadScene(ck.scenePath, &warnings);
        pm::checkSceneInputs(o.checkpoint, ck.inputs, sceneInputs(ck.scenePath, job.desc));
    });
    ck.settings.applyTo(job.desc);
    // Passes in total; with --time alone, as many as the budget allows.
    job.passes = o.passes    ? *o.passes
                 : o.seconds ? std::numeric_limits<int>::max()
                             : ck.settings.targetPasses;
    if (o.seconds)
        job.seconds = o.seconds;
    else if (!o.passes && ck.settings.targetSeconds > 0)
        job.seconds = ck.settings.targetSeconds;
    // The checkpoint remembers this run's target for the next resume's default.
    ck.settings.targetPasses = job.passes;
    ck.settings.targetSeconds = job.seconds.value_or(0.0);
    job.writeEvery = o.writeEvery;
    job.stats = o.stats;
    job.quiet = o.quiet;

    std::optional<tbb::global_control> threads;
    if (o.threads) threads.emplace(tbb::global_control::max_allowed_parallelism, *o.threads);
    return runSppm(std::move(job), cluster);
}

/// Every rank loads the scene and renders its share; rank 0 alone writes files and prints.
int runRender(const RenderOptions& o, const pm::Cluster& cluster) {
    std::vector<std::string> warnings;
    // Warnings are printed also when loading fails: a misspelled key often explains the error.
    auto printWarnings = [&] {
        if (!cluster.isRoot()) return;
        for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    };
    pm::SceneDescription desc;
    // All ranks stop together, with one message, if any cannot load the scene.
    pm::agreeOn(cluster, [&] {
        failAtStart(o.fault, cluster);
        // Fail fast on output paths, before any work and without creating a file.
        if (cluster.isRoot()) {
            pm::checkImageWritable(o.output);
            if (!o.stats.empty()) pm::checkWritable(o.stats);
        }

        // A directory opens as an empty stream and would read as "invalid JSON".
        if (!o.scene.empty() && std::filesystem::is_directory(o.scene))
            throw pm::Error(pm::FileLoc{o.scene}, "is a directory, not a scene file");
        try {
            desc = o.scene.empty()   ? pm::parseScene(pm::kDefaultSceneJson, kBuiltInSceneName,
                                                      std::filesystem::current_path(), &warnings)
                   : isPbrt(o.scene) ? pm::loadPbrtScene(o.scene, &warnings, o.strict)
                                     : pm::loadScene(o.scene, &warnings);
        } catch (...) {
            printWarnings();
            throw;
        }
        printWarnings();
        applyOverrides(o, desc);
        const bool sppm = desc.render.integrator == pm::Integrator::Sppm;
        if (sppm && cluster.isRoot() && !o.checkpoint.empty()) pm::checkWritable(o.checkpoint);
    });

    std::optional<tbb::global_control> threads;
    if (o.threads) threads.emplace(tbb::global_control::max_allowed_parallelism, *o.threads);

    if (desc.render.integrator == pm::Integrator::Sppm) {
        SppmJob job;
        job.checkpoint.scenePath =
            o.scene.empty() ? std::string() : std::filesystem::absolute(o.scene).string();
        job.checkpoint.inputs = sceneInputs(o.scene, desc);
        job.checkpoint.output = std::filesystem::absolute(o.output).string();
        // --time alone: as many passes as the budget allows.
        job.passes = o.passes    ? *o.passes
                     : o.seconds ? std::numeric_limits<int>::max()
                                 : desc.render.passCount();
        job.desc = std::move(desc);
        job.seconds = o.seconds;
        job.writeEvery = o.writeEvery;
        job.checkpointPath = o.checkpoint;
        job.stats = o.stats;
        job.quiet = o.quiet;
        job.fault = o.fault;
        return runSppm(std::move(job), cluster);
    }
    if (o.anySppmOnlyOption())
        throw UsageError(
            "--photons-per-pass, --initial-radius and --checkpoint apply to --integrator sppm "
            "only");

    std::optional<pm::Scene> scenePlace;
    pm::agreeOn(cluster, [&] {
        scenePlace.emplace(std::move(desc));
        pm::checkMemory(*scenePlace, scenePlace->settings().maxMemoryBytes);
    });
    const pm::Scene& scene = *scenePlace;
    const std::optional<pm::FaultInjectingCluster> faulty = faultyCluster(o.fault, cluster);
    pm::RenderResult result;
    {
        // Under mpirun the signals are mpirun's way of ending the job: they keep their default.
        std::optional<pm::app::InterruptScope> interruptible;
        if (cluster.size() == 1) interruptible.emplace();
        pm::ProgressiveControl control;
        // --time alone: as many passes as the budget allows.
        control.passes = o.passes    ? *o.passes
                         : o.seconds ? std::numeric_limits<int>::max()
                                     : scene.settings().passCount();
        control.seconds = o.seconds;
        control.cancel = &pm::app::interrupted();
        if (o.writeEvery && cluster.isRoot()) {
            control.snapshotSeconds = *o.writeEvery;
            control.onSnapshot = [&](const pm::Image& image, int) {
                pm::writeImage(o.output, image, scene.settings().exposure);
            };
        }
        result = pm::renderProgressive(scene, control, pm::Progress::defaultStyle(o.quiet),
                                       faulty ? &*faulty : &cluster);
        if (cluster.isRoot()) {
            pm::writeImage(o.output, result.image, scene.settings().exposure);
            if (!o.stats.empty()) pm::writeStatsJson(o.stats, result.stats);
        }
    }
    if (!cluster.isRoot())
        return result.stats.pixelsSkipped > 0 ? 128 + pm::app::interruptSignal() : 0;
    if (result.stats.pixelsSkipped > 0) {
        // The image of the tiles finished so far is written; the exit code says it is partial.
        const int64_t total = static_cast<int64_t>(result.image.width) * result.image.height;
        std::fprintf(stderr,
                     "photonmap: interrupted: wrote %s with %lld of %lld pixels rendered, the rest "
                     "black\n",
                     o.output.c_str(), static_cast<long long>(total - result.stats.pixelsSkipped),
                     static_cast<long long>(total));
        return 128 + pm::app::interruptSignal();
    }
    if (!o.quiet) {
        std::fprintf(stderr, "wrote %s (%dx%d)", o.output.c_str(), result.image.width,
                     result.image.height);
        if (result.stats.passes > 1) std::fprintf(stderr, " after %d passes", result.stats.passes);
        std::fprintf(stderr, " in %.2f s", result.stats.totalSeconds);
        if (scene.settings().integrator == pm::Integrator::PhotonMap)
            std::fprintf(stderr, ": %lld global, %lld caustic photons",
                         static_cast<long long>(result.stats.globalMapPhotons),
                         static_cast<long long>(result.stats.causticMapPhotons));
        std::fprintf(stderr, "\n");
        if (pm::app::interrupted().load())
            std::fprintf(stderr, "interrupted after pass %d\n", result.stats.passes);
    }
    return 0;
}

/// Options of `photonmap compare`.
struct CompareOptions {
    std::string a, b;
    std::string errorImage, json;
    std::optional<double> errorMax;
    double clamp = 1;
};

void addCompareOptions(CLI::App& cmd, CompareOptions& o) {
    cmd.add_option("A", o.a, "Image to check (.pfm or .exr)")->required();
    cmd.add_option("B", o.b, "Reference image (.pfm or .exr)")->required();
    cmd.add_option("--error-image", o.errorImage,
                   "Write the per-pixel relative error in false colour (viridis) to this image")
        ->check(kImageExtension);
    cmd.add_option("--error-max", o.errorMax,
                   "Relative error at the top of the error image's ramp (default: the largest)")
        ->check(kFinitePositive);
    cmd.add_option("--json", o.json, "Write the numbers as JSON to this file");
    cmd.add_option(
           "--clamp", o.clamp,
           "Clamp values to [0, MAX] for the clamped RMSE (default 1: what a display shows)")
        ->check(kFinitePositive);
}

int runCompare(const CompareOptions& o) {
    if (!o.errorImage.empty()) pm::checkImageWritable(o.errorImage);
    if (!o.json.empty()) pm::checkWritable(o.json);
    const pm::Image a = pm::readImage(o.a), b = pm::readImage(o.b);
    auto size = [](const pm::Image& i) {
        return std::to_string(i.width) + "x" + std::to_string(i.height);
    };
    if (a.width != b.width || a.height != b.height)
        throw pm::Error(o.a + " is " + size(a) + " but " + o.b + " is " + size(b) +
                        ": compare needs images of one size");
    const pm::ImageComparison c = pm::compareImages(a, b, o.clamp);
    std::string text = pm::comparisonText(c, o.a, o.b);
    nlohmann::json json = pm::comparisonToJson(c, o.a, o.b);
    if (!o.errorImage.empty()) {
        const double max = o.errorMax.value_or(c.maxPixelRelativeError);
        pm::writeImage(o.errorImage, pm::falseColour(pm::relativeErrorImage(a, b), max));
        char scale[64];
        std::snprintf(scale, sizeof scale, "%.6g", max);
        text += "error image: " + o.errorImage + ", relative error 0 (violet) to " + scale +
                " (yellow)\n";
        json["error_image"] = {{"path", o.errorImage}, {"max", max}};
    }
    if (!o.json.empty()) pm::writeFileAtomically(o.json, json.dump(2) + "\n");
    std::fputs(text.c_str(), stdout);
    return 0;
}

/// Reports an error that ended this rank: on several ranks it names the rank and ends them all
/// (the others may be waiting for this one in a collective).
int fail(const pm::Cluster& cluster, const char* what) {
    if (cluster.size() > 1)
        cluster.abort("photonmap: error: rank " + std::to_string(cluster.rank()) + " of " +
                      std::to_string(cluster.size()) + ": " + what);
    std::fprintf(stderr, "photonmap: error: %s\n", what);
    return kExitError;
}

/// The command line's work; main() only guards it against what escapes.
int run(int argc, char** argv) {
    // Under mpirun, every rank runs this same main (docs/distributed.md).
    const std::unique_ptr<pm::Cluster> cluster = pm::joinCluster(argc, argv);
    const bool root = cluster->isRoot();
    CLI::App app{"photonmap: global illumination by photon mapping (Jensen)"};
    app.require_subcommand(1);
    RenderOptions renderOptions;
    CLI::App* render = app.add_subcommand("render", "Render a scene to an image");
    addRenderOptions(*render, renderOptions);
    CompareOptions compareOptions;
    CLI::App* compare =
        app.add_subcommand("compare", "Compare image A with a reference image B (.pfm, .exr)");
    addCompareOptions(*compare, compareOptions);
    ResumeOptions resumeOptions;
    CLI::App* resume = app.add_subcommand(
        "resume", "Continue an SPPM render from its checkpoint (bit for bit as if uninterrupted)");
    addResumeOptions(*resume, resumeOptions);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        // `photonmap --help` shows every subcommand's options, not only the subcommand names.
        if (!root) return e.get_exit_code();
        if (app.get_subcommands().empty()) {
            std::cout << app.help("", CLI::AppFormatMode::All);
            return 0;
        }
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return root ? app.exit(e) : e.get_exit_code();
    } catch (const CLI::ParseError& e) {
        // Every rank parses the same command line: rank 0 speaks for all.
        if (root)
            std::fprintf(stderr,
                         "photonmap: %s\nRun 'photonmap --help' or 'photonmap render --help'.\n",
                         e.what());
        return kExitUsage;
    }
    try {
        if (render->parsed()) return runRender(renderOptions, *cluster);
        // Comparing needs no ranks: rank 0 compares, once.
        if (compare->parsed()) return root ? runCompare(compareOptions) : 0;
        if (resume->parsed()) return runResume(resumeOptions, *cluster);
    } catch (const UsageError& e) {
        if (root) std::fprintf(stderr, "photonmap: %s\n", e.what());
        return kExitUsage;
    } catch (const pm::ClusterStopped&) {
        return kExitError;  // rank 0 reports why
    } catch (const pm::ClusterFailure& e) {
        std::fprintf(stderr, "photonmap: error: %s\n", e.what());
        return kExitError;
    } catch (const std::exception& e) {  // pm::Error among them
        return fail(*cluster, e.what());
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    // Joining the cluster or building the command line can throw (bad_alloc, an MPI start
    // failure) before run() has a cluster to report through.
    try {
        // Before anything starts a thread, so that none but its own takes SIGINT or SIGTERM.
        pm::app::startInterruptWatcher();
        return run(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "photonmap: error: %s\n", e.what());
    } catch (...) {
        std::fprintf(stderr, "photonmap: error: unknown exception\n");
    }
    return kExitError;
}
