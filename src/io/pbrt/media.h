// pbrt-v4 media (MakeNamedMedium) -> Medium (src/medium/medium.h): "homogeneous" (with pbrt's
// measured presets), "uniformgrid" and "rgbgrid"; what has no counterpart is refused with its
// place (docs/pbrt-support.md).
#pragma once

#include <string>

#include "io/pbrt/parameters.h"
#include "io/pbrt/tokenizer.h"
#include "io/pbrt/transform.h"
#include "medium/medium.h"

namespace pm::pbrt {

/// The medium of MakeNamedMedium `name` with parameters d; `toMedium` maps our world into the
/// medium's space (the inverse of the CTM at the directive, after the handedness mirror), and
/// `resolve` finds a nanovdb medium's file. Throws pm::Error at the parameter's place for bad
/// values (negative or NaN σ, g outside (−1, 1), a grid of the wrong size, an unreadable
/// .nvdb file) and for what it cannot render.
Medium convertMedium(const std::string& name, const ParameterDictionary& d, const Affine3& toMedium,
                     const FileLoc& loc, const PathResolver& resolve);

/// σa and σ′s (per mm) of pbrt's named measured media that we know (Jensen et al. 2001),
/// false for other names.
bool mediumPreset(const std::string& name, RGB& sigmaA, RGB& sigmaS);

}  // namespace pm::pbrt
