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

std::optional<RGB> namedMetalReflectance(const std::string& spectrumName) {
    // Linear sRGB reflectance at normal incidence (Hoffman, "Physics and Math of Shading",
    // SIGGRAPH 2015 course: the measured n, k integrated against the sRGB primaries).
    static const std::pair<std::string_view, RGB> kMetals[] = {
        {"Ag", {0.972f, 0.960f, 0.915f}}, {"Al", {0.913f, 0.922f, 0.924f}},
        {"Au", {1.000f, 0.766f, 0.336f}}, {"Cu", {0.955f, 0.638f, 0.538f}},
        {"Cr", {0.550f, 0.556f, 0.554f}}, {"Ni", {0.660f, 0.609f, 0.526f}},
        {"Ti", {0.542f, 0.497f, 0.449f}}, {"Fe", {0.562f, 0.565f, 0.578f}},
        {"Pt", {0.673f, 0.637f, 0.585f}}, {"Zn", {0.664f, 0.824f, 0.850f}},
    };
    std::string_view name = spectrumName;
    if (!name.starts_with("metal-")) return std::nullopt;
    name.remove_prefix(6);
    size_t dash = name.find('-');
    if (dash == std::string_view::npos) return std::nullopt;
    name = name.substr(0, dash);
    for (const auto& [metal, f0] : kMetals)
        if (name == metal) return f0;
    return std::nullopt;
}

RGB conductorReflectance(RGB eta, RGB k) {
    RGB r;
    for (int c = 0; c < 3; ++c) {
        float n = eta[c], kk = k[c];
        r[c] = ((n - 1) * (n - 1) + kk * kk) / ((n + 1) * (n + 1) + kk * kk);
    }
    return r;
}

}  // namespace pm::pbrt
