// Spectra the pbrt reader turns into linear sRGB: blackbody emitters and the few named
// spectra it knows (metals' reflectance at normal incidence).
#pragma once

#include <optional>
#include <string>

#include "core/rgb.h"

namespace pm::pbrt {

/// Linear sRGB of a blackbody at `kelvin`, normalised to luminance Y = 1: pbrt-v4 divides a
/// light's spectrum by its photometric luminance (SpectrumToPhotometric), so a blackbody light
/// of scale 1 has luminance 1. Planck's law against the CIE 1931 observer (the analytic fit
/// of Wyman, Sloan and Shirley 2013), XYZ to sRGB (D65).
RGB blackbodyRgb(double kelvin);

/// Reflectance at normal incidence of a conductor whose eta and k pbrt names by
/// "metal-<X>-eta" / "metal-<X>-k" (Cu, Au, Ag, Al, Cr, Ni, Ti...), from the named spectrum's
/// metal; nullopt for a name it does not know.
std::optional<RGB> namedMetalReflectance(const std::string& spectrumName);

/// Reflectance at normal incidence of a conductor of index eta + i k:
/// ((η−1)² + k²) / ((η+1)² + k²) per channel.
RGB conductorReflectance(RGB eta, RGB k);

}  // namespace pm::pbrt
