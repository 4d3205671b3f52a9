// pbrt-v4 materials and textures -> our material models (src/material/material.h): pbrt-v4's
// conductor, dielectric, thindielectric, diffusetransmission as themselves, pbrt-v3's where
// they map exactly; what has no counterpart is approximated with a warning
// (docs/pbrt-support.md lists each case).
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "io/pbrt/parameters.h"
#include "material/material.h"

namespace pm::pbrt {

/// Textures reduced to one value each: our materials are uniform over a surface.
struct Textures {
    std::map<std::string, RGB> spectrum;
    std::map<std::string, float> floats;
};

/// Texture "name" "spectrum"|"float" "class" params: evaluates the texture to a constant
/// (constant: its value; imagemap: the image's average, io/pbrt/image_texture.h; scale and
/// mix of constants) and records it under `name`. Throws pm::Error at loc for an image that
/// cannot be read.
void addTexture(Textures& textures, const std::string& name, const std::string& kind,
                const std::string& cls, const ParameterDictionary& d, const FileLoc& loc,
                const PathResolver& resolve);

/// A colour parameter of a material: its value, or today a texture's constant or average
/// (addTexture); `def` if absent.
RGBParam colourParam(const ParameterDictionary& d, const std::string& name, RGB def,
                     const Textures& tex);
/// A float parameter of a material, likewise.
FloatParam floatParam(const ParameterDictionary& d, const std::string& name, float def,
                      const Textures& tex);

/// The material of pbrt type `type`, or nullopt for "interface" (no surface: a medium
/// boundary). Unknown types become a grey diffuse with an "ignored" diagnostic; "mix" is the
/// caller's (its components are named materials).
std::optional<Material> convertMaterial(const std::string& type, const ParameterDictionary& d,
                                        const Textures& tex, const FileLoc& loc);

/// Phong exponent matching a microfacet roughness α (Walter et al. 2007: n = 2/α² − 2).
float phongExponentFromAlpha(float alpha);

}  // namespace pm::pbrt
