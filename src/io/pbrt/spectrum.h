// Spectra the scene readers turn into linear sRGB: blackbody emitters and pbrt-v4's named
// spectra of metals (complex index per channel) and glasses (one index).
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

/// The RGB mapping of one of pbrt-v4's named metal spectra, "metal-<X>-eta" or "metal-<X>-k"
/// (X: Ag, Al, Au, Cu, CuZn, MgO, TiO2): per channel, the η and k whose Fresnel reflectance
/// best fits pbrt-v4's own spectral rendering of that metal at every angle (spectrum.cpp says
/// how); nullopt for another name.
std::optional<RGB> namedSpectrumRgb(const std::string& name);
/// The names namedSpectrumRgb knows ending in "-eta" or "-k" (`which`), for messages.
std::string namedMetalList(const std::string& which);

/// The index of one of pbrt-v4's named glasses ("glass-BK7", ...) at 550 nm; nullopt for
/// another name. (pbrt-v4 renders their dispersion; one index per path cannot.)
std::optional<float> namedGlassIndex(const std::string& name);
std::string namedGlassList();

}  // namespace pm::pbrt
