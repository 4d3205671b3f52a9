// The render options: every setting a render takes besides its scene, with its name, help
// text, type and valid values, in one table that the command line (src/app/main.cpp) and the
// Python module (python/) both read, so that neither can drift from the other.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "scene/scene_description.h"

namespace pm {

/// Values given for the render options. Unset ones leave the scene's "render" block and camera
/// size as they are (their defaults: docs/scene-format.md); the flags only ever turn a feature
/// on or off against its default.
struct RenderOverrides {
    std::optional<int> width, height, spp, k, gatherRays, gatherBounces, causticK, passes, threads,
        maxDepth;
    std::optional<int64_t> photons, causticPhotons, photonsPerPass;
    std::optional<float> maxRadius, causticMaxRadius, exposure, initialRadius, alpha;
    std::optional<double> seconds;
    std::optional<uint64_t> seed, maxMemory;
    std::optional<std::string> integrator, mode, causticFilter, filter, volumeEstimate;
    bool noProjectionMaps = false;
    bool noPrecompute = false;
    bool noDiscCoverage = false;
    bool gatherImportance = false;
    bool guideEmission = false;
    bool noGuideEmission = false;
};

/// What values an option takes beyond its type.
enum class OptionBound {
    None,
    Range,        ///< an integer in [min, max]
    Finite,       ///< a finite number
    Positive,     ///< a finite number > 0
    OpenUnit,     ///< a number in (0, 1)
    NonNegative,  ///< an integer >= 0
    Choice,       ///< one of `choices`
    ByteSize,     ///< a byte count >= 1 (the command line also reads "8GB", "512MiB")
};

/// Where an option's value goes in RenderOverrides, which also gives its type.
using OptionField =
    std::variant<bool RenderOverrides::*, std::optional<int> RenderOverrides::*,
                 std::optional<int64_t> RenderOverrides::*,
                 std::optional<uint64_t> RenderOverrides::*,
                 std::optional<float> RenderOverrides::*, std::optional<double> RenderOverrides::*,
                 std::optional<std::string> RenderOverrides::*>;

/// The bit of `integrator` in RenderOption::readers.
constexpr unsigned integratorBit(Integrator integrator) {
    return 1u << static_cast<unsigned>(integrator);
}
constexpr unsigned kEveryIntegrator = 0xfu;

struct RenderOption {
    std::string_view name;  ///< the command line's --name; Python's keyword with _ for -
    std::string_view help;
    OptionField field;
    OptionBound bound = OptionBound::None;
    int64_t min = 0, max = 0;                   ///< OptionBound::Range
    std::span<const std::string_view> choices;  ///< OptionBound::Choice
    unsigned readers = kEveryIntegrator;        ///< integratorBit of each integrator reading it

    bool isFlag() const { return std::holds_alternative<bool RenderOverrides::*>(field); }
    bool readBy(Integrator integrator) const { return readers & integratorBit(integrator); }
    /// Whether `overrides` gives this option (a flag: sets it).
    bool isGiven(const RenderOverrides& overrides) const;
    /// `name` with underscores: a Python identifier.
    std::string keyword() const;
};

/// Every render option, in the order --help lists them.
std::span<const RenderOption> renderOptions();

/// The option named `name` (either spelling: max-radius or max_radius), or null.
const RenderOption* findRenderOption(std::string_view name);

/// Empty if `value` is valid for `option`, else what is wrong with it, e.g. "0 is not in [1,
/// 65536]" (numeric bounds; a Choice option takes checkChoice).
std::string checkValue(const RenderOption& option, double value);
/// Empty if `value` is one of option.choices, else "'x' is not one of a, b, c".
std::string checkChoice(const RenderOption& option, std::string_view value);

/// Empty, or the message for flags that contradict each other (--guide-emission with
/// --no-guide-emission).
std::string conflictingOverrides(const RenderOverrides& overrides);

/// The integrator's name for --integrator and JSON: "photonmap", "path", "light", "sppm".
std::string_view integratorName(Integrator integrator);

/// Sets the overridden values on the scene's settings and camera size. Without --integrator,
/// options that the photon mapper reads and SPPM does not (--mode, --k, --gather-rays, ...)
/// move a scene that SPPM would render, the default, to the photon mapper.
void applyOverrides(const RenderOverrides& overrides, SceneDescription& desc);

/// The options `overrides` gives that `integrator` does not read (--initial-radius for the
/// photon mapper, --k for SPPM), in table order.
std::vector<const RenderOption*> optionsNotReadBy(const RenderOverrides& overrides,
                                                  Integrator integrator);

/// The passes a render of `settings` runs: --passes, else unbounded with --time alone (the
/// budget decides), else settings.passCount().
int passTarget(const RenderOverrides& overrides, const RenderSettings& settings);

}  // namespace pm
