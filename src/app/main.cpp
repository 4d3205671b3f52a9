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
#include <type_traits>
#include <variant>
#include <vector>

#include "app/interrupt.h"
#include "core/error.h"
#include "core/image_compare.h"
#include "distributed/agreement.h"
#include "distributed/cluster.h"
#include "distributed/fault_injection.h"
#include "io/atomic_file.h"
#include "io/comparison_report.h"
#include "io/image_io.h"
#include "io/scene_file.h"
#include "io/stats_json.h"
#include "render/memory_estimate.h"
#include "render/progressive.h"
#include "render/render_options.h"
#include "render/renderer.h"
#include "render/sppm_run.h"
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

/// Options of `photonmap render`: the library's render options (render/render_options.h) and
/// what only the command line has (files, output, fault injection).
struct RenderOptions {
    std::string scene;
    std::string output;
    pm::RenderOverrides values;
    std::string stats;
    bool quiet = false;
    bool strict = false;
    std::optional<double> writeEvery;
    std::string checkpoint;  ///< SPPM only
    FaultOptions fault;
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

/// A table option as CLI11 takes it: its value into `values`, its bound as a check.
void addTableOption(CLI::App& cmd, const pm::RenderOption& spec, pm::RenderOverrides& values) {
    const std::string name = "--" + std::string(spec.name), help(spec.help);
    std::visit(
        [&](auto field) {
            using T = std::remove_reference_t<decltype(values.*field)>;
            if constexpr (std::is_same_v<T, bool>) {
                cmd.add_flag(name, values.*field, help);
            } else {
                using V = typename T::value_type;
                CLI::Option* option = cmd.add_option(name, values.*field, help);
                switch (spec.bound) {
                    case pm::OptionBound::Range:
                        if constexpr (std::is_integral_v<V>)
                            option->check(
                                CLI::Range(static_cast<V>(spec.min), static_cast<V>(spec.max)));
                        break;
                    case pm::OptionBound::Finite:
                        option->check(kFinite);
                        break;
                    case pm::OptionBound::Positive:
                        option->check(kFinitePositive);
                        break;
                    case pm::OptionBound::OpenUnit:
                        option->check(kOpenUnitInterval);
                        break;
                    case pm::OptionBound::NonNegative:
                        option->check(kNonNegativeInteger);
                        break;
                    case pm::OptionBound::Choice:
                        option->check(CLI::IsMember(
                            std::vector<std::string>(spec.choices.begin(), spec.choices.end())));
                        break;
                    case pm::OptionBound::ByteSize:
                        option->transform(CLI::AsSizeValue(true))
                            ->check(CLI::Range(uint64_t{1}, std::numeric_limits<uint64_t>::max()));
                        break;
                    case pm::OptionBound::None:
                        break;
                }
            }
        },
        spec.field);
}

void addRenderOptions(CLI::App& cmd, RenderOptions& o) {
    cmd.add_option("scene", o.scene,
                   "Scene file: JSON, or pbrt-v4 (.pbrt); the built-in Cornell box if omitted");
    cmd.add_option("-o,--output", o.output, "Output image: .png, .exr or .pfm")
        ->required()
        ->check(kImageExtension);
    for (const pm::RenderOption& spec : pm::renderOptions()) addTableOption(cmd, spec, o.values);
    cmd.add_option("--stats", o.stats, "Write statistics as JSON to this file");
    cmd.add_flag("-q,--quiet", o.quiet, "No progress output");
    cmd.add_flag("--strict", o.strict,
                 "Whatever is ignored (a pbrt file's unsupported directives, shapes and "
                 "parameters; options the integrator does not read) is an error instead of a "
                 "warning");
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

/// Runs an SPPM job (fresh or resumed): every rank runs the passes; rank 0 alone writes the
/// image, checkpoint and stats and prints.
int runSppm(pm::SppmJob job, const std::string& statsPath, bool quiet, const FaultOptions& fault,
            const pm::Cluster& cluster) {
    const std::optional<pm::FaultInjectingCluster> faulty = faultyCluster(fault, cluster);
    pm::SppmRun run(std::move(job), cluster, faulty ? *faulty : cluster);
    pm::Stats stats;
    {
        // Until the last file is written: a second signal then still ends the process at once.
        // Under mpirun the signals are mpirun's way of ending the job: they keep their default.
        std::optional<pm::app::InterruptScope> interruptible;
        if (cluster.size() == 1) interruptible.emplace();
        stats = run.run(&pm::app::interrupted(), pm::Progress::defaultStyle(quiet));
    }
    if (!cluster.isRoot()) return 0;
    if (!statsPath.empty()) pm::writeStatsJson(statsPath, stats);
    if (!quiet) {
        const pm::SppmState& state = run.state();
        const std::string& checkpoint = run.job().checkpointPath;
        std::fprintf(stderr, "wrote %s (%dx%d) after %d passes in %.2f s%s%s\n",
                     run.job().checkpoint.output.c_str(), state.width, state.height, state.pass,
                     stats.totalSeconds, checkpoint.empty() ? "" : ", checkpoint ",
                     checkpoint.c_str());
        if (pm::app::interrupted().load())
            std::fprintf(stderr, "interrupted after pass %d%s%s\n", state.pass,
                         checkpoint.empty() ? "" : ": continue with photonmap resume ",
                         checkpoint.c_str());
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
    pm::SppmJob job;
    // Every rank reads the checkpoint and the scene; all stop together if any cannot.
    pm::agreeOn(cluster, [&] {
        failAtStart(o.fault, cluster);
        job = pm::resumedSppmJob(o.checkpoint, {o.output, o.passes, o.seconds, o.writeEvery});
        if (cluster.isRoot()) {
            pm::checkImageWritable(job.checkpoint.output);
            pm::checkWritable(o.checkpoint);
            if (!o.stats.empty()) pm::checkWritable(o.stats);
        }
    });
    std::optional<tbb::global_control> threads;
    if (o.threads) threads.emplace(tbb::global_control::max_allowed_parallelism, *o.threads);
    return runSppm(std::move(job), o.stats, o.quiet, o.fault, cluster);
}

/// Every rank loads the scene and renders its share; rank 0 alone writes files and prints.
int runRender(const RenderOptions& o, const pm::Cluster& cluster) {
    std::vector<std::string> warnings;
    // Warnings are printed also when loading fails: a misspelled key often explains the error.
    auto printWarnings = [&] {
        if (!cluster.isRoot()) return;
        for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    };
    const pm::RenderOverrides& values = o.values;
    if (const std::string conflict = pm::conflictingOverrides(values); !conflict.empty())
        throw UsageError(conflict);
    pm::SceneDescription desc;
    // All ranks stop together, with one message, if any cannot load the scene.
    pm::agreeOn(cluster, [&] {
        failAtStart(o.fault, cluster);
        // Fail fast on output paths, before any work and without creating a file.
        if (cluster.isRoot()) {
            pm::checkImageWritable(o.output);
            if (!o.stats.empty()) pm::checkWritable(o.stats);
        }
        try {
            desc = pm::loadSceneFile(o.scene, &warnings, o.strict);
        } catch (...) {
            printWarnings();
            throw;
        }
        printWarnings();
        pm::applyOverrides(values, desc);
        const bool sppm = desc.render.integrator == pm::Integrator::Sppm;
        if (sppm && cluster.isRoot() && !o.checkpoint.empty()) pm::checkWritable(o.checkpoint);
    });
    // Every rank reads the same options and scene: no agreement is needed.
    const pm::Integrator integrator = desc.render.integrator;
    if (!o.checkpoint.empty() && integrator != pm::Integrator::Sppm)
        throw UsageError("--checkpoint applies to --integrator sppm only");
    // A warning, not an error (unless --strict): one set of options may serve several
    // integrators in a script.
    for (const pm::RenderOption* unread : pm::optionsNotReadBy(values, integrator)) {
        const std::string message = "--" + std::string(unread->name) +
                                    " is not read by --integrator " +
                                    std::string(pm::integratorName(integrator));
        if (o.strict) throw UsageError(message);
        if (cluster.isRoot()) std::fprintf(stderr, "warning: %s: ignored\n", message.c_str());
    }

    std::optional<tbb::global_control> threads;
    if (values.threads)
        threads.emplace(tbb::global_control::max_allowed_parallelism, *values.threads);

    if (desc.render.integrator == pm::Integrator::Sppm) {
        const int passes = pm::passTarget(values, desc.render);
        pm::SppmJob job = pm::freshSppmJob(std::move(desc), o.scene, o.output, passes);
        job.seconds = values.seconds;
        job.writeEvery = o.writeEvery;
        job.checkpointPath = o.checkpoint;
        return runSppm(std::move(job), o.stats, o.quiet, o.fault, cluster);
    }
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
        control.passes = pm::passTarget(values, scene.settings());
        control.seconds = values.seconds;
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
