#include "io/pbrt/media.h"

#include <cmath>
#include <filesystem>
#include <vector>

#include "core/error.h"
#include "io/nanovdb_grid.h"

namespace pm::pbrt {
namespace {

struct Preset {
    const char* name;
    RGB sigmaPrimeS, sigmaA;  // per mm
};

// Measured by Jensen, Marschner, Levoy and Hanrahan, "A Practical Model for Subsurface Light
// Transport" (SIGGRAPH 2001), table of fig. 5: the first entries of pbrt-v4's table.
constexpr Preset kPresets[] = {
    {"Apple", {2.29f, 2.39f, 1.97f}, {0.0030f, 0.0034f, 0.046f}},
    {"Chicken1", {0.15f, 0.21f, 0.38f}, {0.015f, 0.077f, 0.19f}},
    {"Chicken2", {0.19f, 0.25f, 0.32f}, {0.018f, 0.088f, 0.20f}},
    {"Cream", {7.38f, 5.47f, 3.15f}, {0.0002f, 0.0028f, 0.0163f}},
    {"Ketchup", {0.18f, 0.07f, 0.03f}, {0.061f, 0.97f, 1.45f}},
    {"Marble", {2.19f, 2.62f, 3.00f}, {0.0021f, 0.0041f, 0.0071f}},
    {"Potato", {0.68f, 0.70f, 0.55f}, {0.0024f, 0.0090f, 0.12f}},
    {"Skimmilk", {0.70f, 1.22f, 1.90f}, {0.0014f, 0.0025f, 0.0142f}},
    {"Skin1", {0.74f, 0.88f, 1.01f}, {0.032f, 0.17f, 0.48f}},
    {"Skin2", {1.09f, 1.59f, 1.79f}, {0.013f, 0.070f, 0.145f}},
    {"Spectralon", {11.6f, 20.4f, 14.9f}, {0.00f, 0.00f, 0.00f}},
    {"Wholemilk", {2.55f, 3.21f, 3.77f}, {0.0011f, 0.0024f, 0.014f}},
};

std::string presetNames() {
    std::string out;
    for (const Preset& p : kPresets) out += (out.empty() ? "" : ", ") + std::string(p.name);
    return out;
}

/// A coefficient spectrum: RGB or a constant; named spectra (pbrt's measured tables) are
/// refused rather than guessed.
RGB coefficient(const ParameterDictionary& d, const std::string& name, RGB def) {
    const Parameter* p = d.find(name);
    if (!p) return def;
    if (p->type == "spectrum" && !p->strings.empty())
        throw Error(p->loc, "named spectrum \"" + p->strings[0] + "\" for '" + name +
                                "' is not known: give \"rgb " + name + "\"");
    std::optional<RGB> c = d.getSpectrum(name, SpectrumUse::Unbounded);
    if (!c) throw Error(p->loc, "'" + name + "' cannot be a texture in a medium");
    for (int i = 0; i < 3; ++i)
        if (!((*c)[i] >= 0))
            throw Error(p->loc,
                        "'" + name + "' must be >= 0 per channel, got " + std::to_string((*c)[i]));
    return *c;
}

float nonNegative(const ParameterDictionary& d, const std::string& name, float def) {
    float v = d.getFloat(name, def);
    if (!(v >= 0) || !std::isfinite(v))
        throw Error(d.find(name)->loc, "'" + name + "' must be a finite number >= 0");
    return v;
}

float asymmetry(const ParameterDictionary& d) {
    float g = d.getFloat("g", 0);
    if (!(g > -1 && g < 1))
        throw Error(
            d.find("g")->loc,
            "g must be in (-1, 1) (the Henyey-Greenstein asymmetry), got " + std::to_string(g));
    return g;
}

/// The box [p0, p1] of a grid medium and its resolution, checked against `count` values.
Bounds3 gridBox(const ParameterDictionary& d, const FileLoc& loc) {
    Bounds3 box;
    box.lo = d.getPoint3("p0").value_or(Vec3(0, 0, 0));
    box.hi = d.getPoint3("p1").value_or(Vec3(1, 1, 1));
    for (int a = 0; a < 3; ++a)
        if (!(box.lo[a] < box.hi[a]))
            throw Error(d.has("p1") ? d.find("p1")->loc : loc,
                        "the grid's box needs p0 < p1 on every axis");
    return box;
}

void gridSize(const ParameterDictionary& d, int& nx, int& ny, int& nz) {
    nx = d.getInt("nx", 1);
    ny = d.getInt("ny", 1);
    nz = d.getInt("nz", 1);
    for (auto [v, n] : {std::pair{nx, "nx"}, {ny, "ny"}, {nz, "nz"}})
        if (v < 1 || v > 4096)
            throw Error(d.find(n)->loc, std::string(n) + " must be in 1 ... 4096");
}

/// Refuses emission in a grid: photonmap renders emitting homogeneous media only.
void refuseGridEmission(const ParameterDictionary& d, const std::string& type) {
    for (const char* key :
         {"Le", "Lescale", "temperature", "temperaturecutoff", "temperaturescale"})
        if (d.has(key))
            throw Error(d.find(key)->loc, std::string("'") + key + "': emission in a \"" + type +
                                              "\" medium is not supported (only homogeneous "
                                              "media emit)");
}

}  // namespace

bool mediumPreset(const std::string& name, RGB& sigmaA, RGB& sigmaS) {
    for (const Preset& p : kPresets)
        if (name == p.name) {
            sigmaA = p.sigmaA;
            sigmaS = p.sigmaPrimeS;
            return true;
        }
    return false;
}

Medium convertMedium(const std::string& name, const ParameterDictionary& d, const Affine3& toMedium,
                     const FileLoc& loc, const PathResolver& resolve) {
    const std::string type = d.getString("type", "");
    if (!d.has("type")) throw Error(loc, "MakeNamedMedium \"" + name + "\" needs \"string type\"");
    const float scale = nonNegative(d, "scale", 1);
    const float g = asymmetry(d);
    Medium m = [&] {
        if (type == "homogeneous") {
            RGB sigmaA(1.0f), sigmaS(1.0f);  // pbrt-v4's defaults
            if (d.has("preset")) {
                const std::string preset = d.getString("preset", "");
                if (!mediumPreset(preset, sigmaA, sigmaS))
                    throw Error(d.find("preset")->loc,
                                "medium preset \"" + preset + "\" is not known (known: " +
                                    presetNames() + "); give sigma_a and sigma_s");
            }
            sigmaA = coefficient(d, "sigma_a", sigmaA);
            sigmaS = coefficient(d, "sigma_s", sigmaS);
            const RGB Le = coefficient(d, "Le", RGB(0.0f)) * nonNegative(d, "Lescale", 1);
            return Medium::homogeneous(sigmaA * scale, sigmaS * scale, g, Le);
        }
        if (type == "uniformgrid") {
            refuseGridEmission(d, type);
            int nx, ny, nz;
            gridSize(d, nx, ny, nz);
            const Parameter* density = d.find("density");
            if (!density) throw Error(loc, "uniformgrid \"" + name + "\" needs \"float density\"");
            std::vector<float> values = d.getFloats("density");
            const size_t n = size_t(nx) * size_t(ny) * size_t(nz);
            if (values.size() != n)
                throw Error(density->loc, "density has " + std::to_string(values.size()) +
                                              " values; nx · ny · nz = " + std::to_string(n));
            for (float v : values)
                if (!(v >= 0) || !std::isfinite(v))
                    throw Error(density->loc, "density values must be finite and >= 0");
            const RGB sigmaA = coefficient(d, "sigma_a", RGB(1.0f)) * scale;
            const RGB sigmaS = coefficient(d, "sigma_s", RGB(1.0f)) * scale;
            return Medium::densityGrid(VoxelGrid<float>(nx, ny, nz, std::move(values)), sigmaA,
                                       sigmaS, g, gridBox(d, loc), toMedium);
        }
        if (type == "rgbgrid") {
            refuseGridEmission(d, type);
            int nx, ny, nz;
            gridSize(d, nx, ny, nz);
            const size_t n = size_t(nx) * size_t(ny) * size_t(nz);
            auto grid = [&](const char* key) {
                const Parameter* p = d.find(key);
                std::vector<RGB> values(n, RGB(0.0f));
                if (!p) return VoxelGrid<RGB>(nx, ny, nz, std::move(values));
                p->used = true;
                if (p->type != "rgb")
                    throw Error(p->loc, std::string("'") + key + "' must be \"rgb\" values");
                if (p->numbers.size() != 3 * n)
                    throw Error(p->loc, std::string("'") + key + "' has " +
                                            std::to_string(p->numbers.size() / 3) +
                                            " RGB values; nx · ny · nz = " + std::to_string(n));
                for (size_t i = 0; i < n; ++i) {
                    RGB c(float(p->numbers[3 * i]), float(p->numbers[3 * i + 1]),
                          float(p->numbers[3 * i + 2]));
                    for (int k = 0; k < 3; ++k)
                        if (!(c[k] >= 0) || !std::isfinite(c[k]))
                            throw Error(p->loc, std::string("'") + key +
                                                    "' values must be finite and >= 0");
                    values[i] = c * scale;
                }
                return VoxelGrid<RGB>(nx, ny, nz, std::move(values));
            };
            if (!d.has("sigma_a") && !d.has("sigma_s"))
                throw Error(loc,
                            "rgbgrid \"" + name + "\" needs \"rgb sigma_a\" or \"rgb sigma_s\"");
            VoxelGrid<RGB> sa = grid("sigma_a"), ss = grid("sigma_s");
            return Medium::rgbGrid(std::move(sa), std::move(ss), g, gridBox(d, loc), toMedium);
        }
        if (type == "nanovdb") {
            refuseGridEmission(d, type);
            if (!d.has("filename"))
                throw Error(loc, "nanovdb medium \"" + name + "\" needs \"string filename\"");
            const std::string file = d.getString("filename", "");
            const FileLoc& at = d.find("filename")->loc;
            const std::filesystem::path path = resolve(file);
            NanoVdbDensity grid;
            try {
                grid = readNanoVdbGrid(path, d.getString("gridname", "density"));
            } catch (const Error& e) {
                throw Error(at, "nanovdb medium \"" + name + "\": " + e.what());
            }
            // pbrt-v4 also reads a "temperature" grid when the file has one, for blackbody
            // emission; grid media do not emit here.
            const std::string temperature = d.getString("temperaturename", "temperature");
            if (nanoVdbHasGrid(path, temperature))
                d.diagnostics().approximated(at, "nanovdb medium \"" + name + "\": its \"" +
                                                     temperature +
                                                     "\" grid is ignored (grid media do not emit)");
            const RGB sigmaA = coefficient(d, "sigma_a", RGB(1.0f)) * scale;
            const RGB sigmaS = coefficient(d, "sigma_s", RGB(1.0f)) * scale;
            return std::visit(
                [&](auto& values) {
                    return Medium::densityGrid(std::move(values), sigmaA, sigmaS, g, grid.box,
                                               toMedium);
                },
                grid.values);
        }
        throw Error(d.find("type")->loc, "medium type \"" + type +
                                             "\" is not supported (known: "
                                             "homogeneous, uniformgrid, rgbgrid, nanovdb)");
    }();
    m.name = name;
    return m;
}

}  // namespace pm::pbrt
