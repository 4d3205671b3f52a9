// pbrt-v4 Texture directives -> the scene's TextureSet (texture/texture.h): constant, scale,
// mix, directionmix, checkerboard (2-D and 3-D), dots, bilerp, imagemap, fbm, wrinkled and
// windy, with pbrt's texture mappings; and the texture-or-value parameters materials read.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "core/affine.h"
#include "io/image_cache.h"
#include "io/pbrt/parameters.h"
#include "texture/texture.h"

namespace pm::pbrt {

/// The named textures of a pbrt file so far: each a constant or an index into `set`.
struct Textures {
    std::map<std::string, RGBParam> spectrum;
    std::map<std::string, FloatParam> floats;
    TextureSet* set = nullptr;     ///< where the textures go (the scene's)
    ImageCache* images = nullptr;  ///< the image files read so far
};

/// Texture "name" "spectrum"|"float" "class" params. `worldFromTexture` is the transform in
/// force (pbrt's renderFromTexture, into our world): the space of the spherical, cylindrical,
/// planar and 3-D mappings and of directionmix's `dir`. Throws pm::Error at the parameter's
/// place (or loc) for an image that cannot be read, a texture name that is not defined or
/// of the other type, and values out of range; unsupported classes become grey 0.5 with an
/// "ignored" diagnostic.
void addTexture(Textures& textures, const std::string& name, const std::string& kind,
                const std::string& cls, const ParameterDictionary& d, const FileLoc& loc,
                const PathResolver& resolve, const Affine3& worldFromTexture);

/// A spectrum parameter that may name a spectrum texture; `def` if absent. A float
/// texture's name is an error (pbrt-v4 keeps the two apart).
RGBParam colourParam(const ParameterDictionary& d, const std::string& name, RGB def,
                     const Textures& textures, SpectrumUse use = SpectrumUse::Reflectance);
/// A float parameter that may name a float texture; `def` if absent.
FloatParam floatParam(const ParameterDictionary& d, const std::string& name, float def,
                      const Textures& textures);
/// The value of p over the whole surface (its texture looked up with an unbounded
/// footprint: an image's mean, a checkerboard's average), where a constant is needed.
float wholeSurfaceValue(const FloatParam& p, const TextureSet& set);
RGB wholeSurfaceValue(const RGBParam& p, const TextureSet& set);

}  // namespace pm::pbrt
