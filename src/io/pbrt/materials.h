// pbrt-v4 materials -> our material models (src/material/material.h): pbrt-v4's conductor,
// dielectric, thindielectric, diffusetransmission, coateddiffuse and coatedconductor as
// themselves, pbrt-v3's where they map exactly, textured where the file gives textures; what
// has no counterpart is approximated with a warning (docs/pbrt-support.md lists each case).
#pragma once

#include <optional>
#include <string>

#include "io/pbrt/parameters.h"
#include "io/pbrt/textures.h"
#include "material/material.h"

namespace pm::pbrt {

/// The material of pbrt type `type`, or nullopt for "interface" (no surface: a medium
/// boundary). Unknown types become a grey diffuse with an "ignored" diagnostic; "mix" is the
/// caller's (its components are named materials).
std::optional<Material> convertMaterial(const std::string& type, const ParameterDictionary& d,
                                        const Textures& tex, const FileLoc& loc);

/// Phong exponent matching a microfacet roughness α (Walter et al. 2007: n = 2/α² − 2).
float phongExponentFromAlpha(float alpha);

}  // namespace pm::pbrt
