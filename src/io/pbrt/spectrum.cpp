#include "io/pbrt/spectrum.h"

#include <cmath>
#include <string_view>

namespace pm::pbrt {
namespace {

/// One piecewise Gaussian lobe of the Wyman-Sloan-Shirley fit.
double lobe(double lambda, double mu, double sigmaBelow, double sigmaAbove) {
    double t = (lambda - mu) / (lambda < mu ? sigmaBelow : sigmaAbove);
    return std::exp(-0.5 * t * t);
}

}  // namespace

RGB blackbodyRgb(double kelvin) {
    constexpr double h = 6.62606957e-34, c = 299792458.0, kB = 1.3806488e-23;
    double X = 0, Y = 0, Z = 0;
    for (int wavelength = 360; wavelength <= 830; ++wavelength) {
        const double nm = wavelength, l = nm * 1e-9;
        double planck =
            2 * h * c * c / (std::pow(l, 5) * (std::exp(h * c / (l * kB * kelvin)) - 1));
        double x = 1.056 * lobe(nm, 599.8, 37.9, 31.0) + 0.362 * lobe(nm, 442.0, 16.0, 26.7) -
                   0.065 * lobe(nm, 501.1, 20.4, 26.2);
        double y = 0.821 * lobe(nm, 568.8, 46.9, 40.5) + 0.286 * lobe(nm, 530.9, 16.3, 31.1);
        double z = 1.217 * lobe(nm, 437.0, 11.8, 36.0) + 0.681 * lobe(nm, 459.0, 26.0, 13.8);
        X += planck * x;
        Y += planck * y;
        Z += planck * z;
    }
    X /= Y;
    Z /= Y;
    Y = 1;
    return {float(3.2404542 * X - 1.5371385 * Y - 0.4985314 * Z),
            float(-0.9692660 * X + 1.8760108 * Y + 0.0415560 * Z),
            float(0.0556434 * X - 0.2040259 * Y + 1.0572252 * Z)};
}

namespace {

struct NamedMetal {
    std::string_view name;
    RGB eta, k;
};
// pbrt-v4's named metals in linear sRGB: per channel the (η, k) whose Fresnel reflectance best
// fits (least squares over the disc's pixels, cos θ from 1 to 0.24) pbrt-v4's own spectral
// render of a smooth sphere of that metal under a uniform white `infinite` light, seen by an
// orthographic camera (400², 64 spp): scripts/fit_named_metals.py renders and fits them.
// The fits are within 0.002 of pbrt's mean at every angle, but for gold's red, which pbrt
// renders at 1.02 (out of gamut for a reflectance) and this fit at 1 − 10⁻⁵.
const NamedMetal kMetals[] = {
    {"Ag", {0.1295f, 0.1263f, 0.1513f}, {4.1142f, 3.3657f, 2.4130f}},
    {"Al", {1.4471f, 0.9316f, 0.5946f}, {7.7898f, 6.6137f, 5.3801f}},
    {"Au", {0.0010f, 0.4035f, 1.5802f}, {20.0000f, 2.3370f, 1.7224f}},
    {"Cu", {0.2008f, 0.9765f, 1.2130f}, {4.0165f, 2.6212f, 2.3680f}},
    {"CuZn", {0.5312f, 0.5244f, 1.1291f}, {4.5782f, 2.6705f, 1.8137f}},
    {"MgO", {1.7327f, 1.7399f, 1.7526f}, {0.0326f, 0.0337f, 0.0333f}},
    {"TiO2", {2.8588f, 2.9554f, 3.1842f}, {0.0623f, 0.0615f, 0.0667f}},
};

/// pbrt-v4's glass spectra (refractiveindex.info's Sellmeier fits) at 550 nm.
const std::pair<std::string_view, float> kGlasses[] = {
    {"glass-BK7", 1.5185f},   {"glass-BAF10", 1.6731f}, {"glass-FK51A", 1.4878f},
    {"glass-LASF9", 1.8558f}, {"glass-F5", 1.6771f},    {"glass-F10", 1.7336f},
    {"glass-F11", 1.7911f},
};

}  // namespace

std::optional<RGB> namedSpectrumRgb(const std::string& spectrumName) {
    std::string_view name = spectrumName;
    if (!name.starts_with("metal-")) return std::nullopt;
    name.remove_prefix(6);
    const bool eta = name.ends_with("-eta"), k = name.ends_with("-k");
    if (!eta && !k) return std::nullopt;
    name.remove_suffix(eta ? 4 : 2);
    for (const NamedMetal& m : kMetals)
        if (name == m.name) return eta ? m.eta : m.k;
    return std::nullopt;
}

std::string namedMetalList(const std::string& which) {
    std::string out;
    for (const NamedMetal& m : kMetals)
        out += (out.empty() ? "metal-" : ", metal-") + std::string(m.name) + "-" + which;
    return out;
}

std::optional<float> namedGlassIndex(const std::string& name) {
    for (const auto& [glass, eta] : kGlasses)
        if (name == glass) return eta;
    return std::nullopt;
}

std::string namedGlassList() {
    std::string out;
    for (const auto& [glass, eta] : kGlasses) out += (out.empty() ? "" : ", ") + std::string(glass);
    return out;
}

}  // namespace pm::pbrt
