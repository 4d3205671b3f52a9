#include "render/render_options.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <type_traits>

namespace pm {
namespace {

using O = RenderOverrides;
using B = OptionBound;

// In the order of enum Integrator.
constexpr std::array<std::string_view, 4> kIntegrators{"photonmap", "path", "light", "sppm"};
constexpr std::array<std::string_view, 2> kModes{"full", "photons"};
constexpr std::array<std::string_view, 3> kEstimateFilters{"box", "cone", "gaussian"};
constexpr std::array<std::string_view, 2> kVolumeEstimates{"beam", "collision"};
constexpr std::array<std::string_view, 6> kPixelFilters{"box",      "triangle", "gaussian",
                                                        "mitchell", "sinc",     "lanczos"};
constexpr int64_t kMaxPhotons = int64_t{1} << 31;

RenderOption range(std::string_view name, std::string_view help, OptionField field, int64_t min,
                   int64_t max) {
    return {name, help, field, B::Range, min, max, {}};
}
RenderOption bounded(std::string_view name, std::string_view help, OptionField field, B bound) {
    return {name, help, field, bound, 0, 0, {}};
}
RenderOption choice(std::string_view name, std::string_view help, OptionField field,
                    std::span<const std::string_view> choices) {
    return {name, help, field, B::Choice, 0, 0, choices};
}
RenderOption flag(std::string_view name, std::string_view help, bool O::*field) {
    return {name, help, field, B::None, 0, 0, {}};
}

// Which integrators read an option (render/render_options.h: optionNotReadBy).
constexpr unsigned kPhotonMap = integratorBit(Integrator::PhotonMap);
constexpr unsigned kPath = integratorBit(Integrator::Path);
constexpr unsigned kLight = integratorBit(Integrator::Light);
constexpr unsigned kSppm = integratorBit(Integrator::Sppm);

RenderOption readBy(unsigned readers, RenderOption o) {
    o.readers = readers;
    return o;
}

const std::array kOptions{
    range("width", "Image width in pixels", &O::width, 1, 16384),
    range("height", "Image height in pixels", &O::height, 1, 16384),
    readBy(kPhotonMap | kPath, range("spp", "Jittered camera samples per pixel (photonmap, path)",
                                     &O::spp, 1, 1 << 16)),
    readBy(kPhotonMap | kLight,
           range("photons", "Photons emitted for the global map (photonmap), or traced (light)",
                 &O::photons, 0, kMaxPhotons)),
    readBy(kPhotonMap,
           range("caustic-photons", "Photons emitted toward specular objects for the caustic map",
                 &O::causticPhotons, 0, kMaxPhotons)),
    readBy(kPhotonMap, range("k", "Photons per radiance estimate", &O::k, 1, 10000)),
    readBy(kPhotonMap, bounded("max-radius", "Largest radius of a radiance estimate", &O::maxRadius,
                               B::Positive)),
    readBy(kPhotonMap, range("gather-rays", "Final-gathering rays per diffuse hit", &O::gatherRays,
                             0, 1 << 16)),
    readBy(kPhotonMap,
           range("gather-bounces",
                 "Diffuse or glossy hits a gather ray path-traces before it looks the global "
                 "map up (default 0: at its first hit, as Jensen)",
                 &O::gatherBounces, 0, 16)),
    range("max-depth",
          "Most scattering events on a path (default: the scene's; 64 for JSON, the pbrt file's "
          "maxdepth or 5)",
          &O::maxDepth, 1, 1 << 16),
    choice("integrator",
           "sppm: stochastic progressive photon mapping (default); photonmap: Jensen's photon "
           "mapper (the default where an option only it reads is given: --mode, --k, "
           "--gather-rays, ...); path: unbiased reference path tracer (no photons); light: light "
           "tracer, photons splatted into the camera (reference for caustics)",
           &O::integrator, kIntegrators),
    readBy(kPhotonMap, choice("mode",
                              "full: direct + caustics + final gathering; photons: global map "
                              "seen directly",
                              &O::mode, kModes)),
    readBy(kPhotonMap | kLight | kSppm,
           flag("no-projection-maps",
                "Emit photons in every direction instead of only toward "
                "geometry",
                &O::noProjectionMaps)),
    readBy(kPhotonMap, range("caustic-k", "Photons per caustic estimate (default k / 2)",
                             &O::causticK, 1, 100000)),
    readBy(kPhotonMap, bounded("caustic-max-radius",
                               "Largest radius of a caustic estimate (default max-radius / 4)",
                               &O::causticMaxRadius, B::Positive)),
    readBy(kPhotonMap, choice("caustic-filter", "Caustic estimate filter (default cone)",
                              &O::causticFilter, kEstimateFilters)),
    choice("filter",
           "Pixel filter, with pbrt-v4's default radius (default: the scene's; box for JSON, "
           "gaussian for pbrt)",
           &O::filter, kPixelFilters),
    readBy(kPhotonMap | kSppm,
           flag("no-disc-coverage",
                "Radius-limited estimates (and SPPM's) divide by their whole disc (Jensen eq. "
                "7), not by the part the surface covers (dark at edges and thin objects)",
                &O::noDiscCoverage)),
    readBy(kPhotonMap,
           flag("no-precompute",
                "Final gathering estimates from the photons at every gather ray instead of "
                "looking up irradiance precomputed at every 4th photon (Christensen)",
                &O::noPrecompute)),
    readBy(kPhotonMap,
           flag("gather-importance",
                "Importance-sample final-gather rays from the photons' directions (Jensen 1995)",
                &O::gatherImportance)),
    readBy(kPhotonMap | kSppm,
           flag("guide-emission",
                "Emit photons where the camera looks: a pilot of photons finds which parts of "
                "each light's emission reach what the camera sees (interiors lit through "
                "windows)",
                &O::guideEmission)),
    readBy(kPhotonMap | kSppm,
           flag("no-guide-emission",
                "Emit photons uniformly over each light's emission (SPPM's default guides them: "
                "docs/sppm.md)",
                &O::noGuideEmission)),
    readBy(kPhotonMap,
           choice("volume-estimate",
                  "How camera rays take the volume photon map's light: beam (the beam radiance "
                  "estimate along the whole ray) or collision (the 3-D estimate at one "
                  "collision; default collision)",
                  &O::volumeEstimate, kVolumeEstimates)),
    range("threads", "Worker threads (default: all cores)", &O::threads, 1, 4096),
    bounded("seed", "Random seed", &O::seed, B::NonNegative),
    bounded("exposure", "Exposure in stops for .png output", &O::exposure, B::Finite),
    bounded("max-memory",
            "Refuse renders estimated to need more memory than this (e.g. 8GB, 512MiB; default: "
            "what the machine has available)",
            &O::maxMemory, B::ByteSize),
    range("passes",
          "Passes to render and average (default: 64 for sppm, 1 for the others; unbounded with "
          "--time)",
          &O::passes, 1, 1 << 30),
    bounded("time", "Wall-clock budget in seconds; no pass starts after it (one always runs)",
            &O::seconds, B::Positive),
    readBy(kSppm, range("photons-per-pass", "SPPM: photons emitted per pass", &O::photonsPerPass, 1,
                        kMaxPhotons)),
    readBy(kSppm,
           bounded("initial-radius",
                   "SPPM: first search radius (default: 2 pixel footprints at the scene's median "
                   "camera distance)",
                   &O::initialRadius, B::Positive)),
    readBy(kPhotonMap | kSppm,
           bounded("alpha",
                   "Fraction of new photons kept per pass (sppm) or the radii's shrinking from "
                   "pass to pass (photonmap, Knaus and Zwicker); default 2/3",
                   &O::alpha, B::OpenUnit)),
};

/// "'x' " and then `problem`: built by snprintf, which GCC 12's -Wrestrict does not misread
/// as std::string's operator+ on a literal.
std::string problem(const char* value, const char* problem) {
    char text[512];
    std::snprintf(text, sizeof text, "'%s' %s", value, problem);
    return text;
}
std::string problem(double x, const char* what) {
    char value[32];
    std::snprintf(value, sizeof value, "%.9g", x);
    return problem(value, what);
}

}  // namespace

std::string RenderOption::keyword() const {
    std::string k(name);
    std::replace(k.begin(), k.end(), '-', '_');
    return k;
}

bool RenderOption::isGiven(const RenderOverrides& o) const {
    return std::visit(
        [&](auto member) {
            if constexpr (std::is_same_v<decltype(member), bool O::*>)
                return o.*member;
            else
                return (o.*member).has_value();
        },
        field);
}

std::span<const RenderOption> renderOptions() { return kOptions; }

std::string_view integratorName(Integrator integrator) {
    return kIntegrators[static_cast<size_t>(integrator)];
}

const RenderOption* findRenderOption(std::string_view name) {
    std::string dashed(name);
    std::replace(dashed.begin(), dashed.end(), '_', '-');
    for (const RenderOption& o : kOptions)
        if (o.name == dashed) return &o;
    return nullptr;
}

std::string checkValue(const RenderOption& option, double value) {
    const bool integer = std::isfinite(value) && value == std::floor(value);
    switch (option.bound) {
        case B::Range:
            if (integer && value >= static_cast<double>(option.min) &&
                value <= static_cast<double>(option.max))
                return {};
            return problem(value, ("is not an integer in [" + std::to_string(option.min) + ", " +
                                   std::to_string(option.max) + "]")
                                      .c_str());
        case B::Finite:
            return std::isfinite(value) ? std::string() : problem(value, "is not a finite number");
        case B::Positive:
            return std::isfinite(value) && value > 0 ? std::string()
                                                     : problem(value, "is not a finite number > 0");
        case B::OpenUnit:
            return value > 0 && value < 1 ? std::string()
                                          : problem(value, "is not a number in (0, 1)");
        case B::NonNegative:
            return integer && value >= 0 ? std::string() : problem(value, "is not an integer >= 0");
        case B::ByteSize:
            return integer && value >= 1 ? std::string()
                                         : problem(value, "is not a byte count >= 1");
        case B::Choice:
        case B::None:
            break;
    }
    return {};
}

std::string checkChoice(const RenderOption& option, std::string_view value) {
    if (std::find(option.choices.begin(), option.choices.end(), value) != option.choices.end())
        return {};
    std::string names = "is not one of";
    for (size_t i = 0; i < option.choices.size(); ++i)
        names.append(i == 0 ? " " : ", ").append(option.choices[i]);
    return problem(std::string(value).c_str(), names.c_str());
}

void applyOverrides(const RenderOverrides& o, SceneDescription& desc) {
    RenderSettings& r = desc.render;
    if (o.width) desc.camera.width = *o.width;
    if (o.height) desc.camera.height = *o.height;
    if (o.spp) r.spp = *o.spp;
    if (o.photons) r.photons = *o.photons;
    if (o.causticPhotons) r.causticPhotons = *o.causticPhotons;
    if (o.k) r.k = *o.k;
    if (o.maxRadius) r.maxRadius = *o.maxRadius;
    if (o.gatherRays) r.gatherRays = *o.gatherRays;
    if (o.gatherBounces) r.gatherBounces = *o.gatherBounces;
    if (o.maxDepth) r.maxDepth = *o.maxDepth;
    if (o.integrator) {
        r.integrator = static_cast<Integrator>(
            std::find(kIntegrators.begin(), kIntegrators.end(), *o.integrator) -
            kIntegrators.begin());
    } else if (r.integrator == Integrator::Sppm) {
        // An option SPPM would ignore asks for the photon mapper (scene-format.md, "render").
        for (const RenderOption& option : kOptions)
            if (option.isGiven(o) && !option.readBy(Integrator::Sppm) &&
                option.readBy(Integrator::PhotonMap))
                r.integrator = Integrator::PhotonMap;
    }
    if (o.mode) r.mode = *o.mode == "photons" ? RenderMode::Photons : RenderMode::Full;
    if (o.noProjectionMaps) r.projectionMaps = false;
    if (o.causticK) r.causticK = *o.causticK;
    if (o.causticMaxRadius) r.causticMaxRadius = *o.causticMaxRadius;
    if (o.causticFilter)
        r.causticFilter = *o.causticFilter == "box"    ? EstimateFilter::Box
                          : *o.causticFilter == "cone" ? EstimateFilter::Cone
                                                       : EstimateFilter::Gaussian;
    if (o.filter) r.filter = PixelFilterDesc::defaults(*pixelFilterType(*o.filter));
    if (o.noPrecompute) r.precomputeIrradiance = false;
    if (o.noDiscCoverage) r.discCoverage = false;
    if (o.gatherImportance) r.gatherImportance = true;
    if (o.volumeEstimate)
        r.volumeEstimate =
            *o.volumeEstimate == "beam" ? VolumeEstimate::Beam : VolumeEstimate::Collision;
    if (o.guideEmission) r.guideEmission = true;
    if (o.noGuideEmission) r.guideEmission = false;
    if (o.seed) r.seed = *o.seed;
    if (o.maxMemory) r.maxMemoryBytes = *o.maxMemory;
    if (o.exposure) r.exposure = *o.exposure;
    if (o.passes) r.passes = *o.passes;
    if (o.photonsPerPass) r.photonsPerPass = *o.photonsPerPass;
    if (o.initialRadius) r.initialRadius = *o.initialRadius;
    if (o.alpha) r.alpha = *o.alpha;
}

int passTarget(const RenderOverrides& o, const RenderSettings& settings) {
    return o.passes    ? *o.passes
           : o.seconds ? std::numeric_limits<int>::max()
                       : settings.passCount();
}

std::string conflictingOverrides(const RenderOverrides& o) {
    return o.guideEmission && o.noGuideEmission
               ? "--guide-emission and --no-guide-emission contradict each other"
               : "";
}

std::vector<const RenderOption*> optionsNotReadBy(const RenderOverrides& o, Integrator integrator) {
    std::vector<const RenderOption*> unread;
    for (const RenderOption& option : kOptions)
        if (option.isGiven(o) && !option.readBy(integrator)) unread.push_back(&option);
    return unread;
}

}  // namespace pm
