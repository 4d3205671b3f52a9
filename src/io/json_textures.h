// The top-level "textures" of a JSON scene (docs/scene-format.md), made into the scene's
// TextureSet on demand: a material colour, exponent, displacement or a shape's alpha may name
// a texture instead of giving a value. A texture whose values are numbers is a float
// texture, one whose values are [r, g, b] a colour texture; images and constant-free
// procedurals serve as either. Each is built once per type it is used as; images come
// through the scene's ImageCache.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "io/image_cache.h"
#include "io/json_reader.h"
#include "texture/texture.h"

namespace pm {

class JsonTextures {
  public:
    /// `textures`: the "textures" object, or nullopt when the scene has none. Image files
    /// are relative to baseDir and recorded in `inputs` when read.
    JsonTextures(std::optional<JsonObject> textures, std::filesystem::path baseDir, TextureSet& set,
                 ImageCache& images, std::vector<std::filesystem::path>& inputs);

    /// A colour: [r, g, b], each in [0, max], or the name of a colour texture.
    RGBParam colour(const JsonValue& v, float max = 1);
    /// A number in [lo, hi], or the name of a float texture.
    FloatParam number(const JsonValue& v, float lo, float hi);
    /// The image file `fileValue` names, for a normal map (linear, three channels): its index
    /// in the TextureSet.
    int normalMap(const JsonValue& fileValue);
    /// The same for an image file an OBJ's material names (throws pm::Error naming it).
    int normalMap(const std::filesystem::path& file);
    /// An image file for a texture of the OBJ loader's materials: the texture reading it
    /// (its path relative to `dir`, the MTL's directory), with u, v scaled and shifted.
    RGBParam imageColour(const std::filesystem::path& file, const ColorEncoding& encoding,
                         WrapMode wrap, Vec2 scale, Vec2 offset);
    FloatParam imageNumber(const std::filesystem::path& file, const ColorEncoding& encoding,
                           WrapMode wrap, Vec2 scale, Vec2 offset, float factor);

    /// Warns about the textures no material or shape used.
    void warnUnused() const;

  private:
    enum class Kind { Float, Colour, Either };
    /// The type of texture `name` by its values (the name's place `use` for errors).
    Kind kindOf(const std::string& name, const JsonValue& use);
    Kind kindOfDefinition(const std::string& name, const JsonValue& use);
    template <class T>
    TextureParam<T> named(const JsonValue& use);
    template <class T>
    TextureParam<T> build(const std::string& name);
    template <class T>
    TextureParam<T> value(const JsonValue& v);
    std::shared_ptr<const MipMap> image(const JsonValue& fileValue, const ColorEncoding& e);

    std::optional<JsonObject> textures_;
    std::filesystem::path baseDir_;
    TextureSet& set_;
    ImageCache& images_;
    std::vector<std::filesystem::path>& inputs_;
    std::map<std::string, Kind> kinds_;
    std::map<std::pair<std::string, bool>, int> built_;  ///< (name, is float) -> index
    std::vector<std::string> inProgress_;                ///< the chain being built
    std::set<std::string> used_;
    std::set<std::string> checked_;  ///< definitions whose unknown keys were reported
};

}  // namespace pm
