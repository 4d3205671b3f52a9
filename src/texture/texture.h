// The scene's textures (pbrt-v4's textures.h): float and RGB textures of each kind, each in
// its own small file, held in one variant per type and looked up through FloatParam and
// RGBParam (texture/texture_param.h). Read-only once the scene is built; image data is
// shared between the textures that read the same file.
#pragma once

#include <cstddef>
#include <memory>
#include <variant>
#include <vector>

#include "texture/bilerp_texture.h"
#include "texture/checkerboard_texture.h"
#include "texture/direction_mix_texture.h"
#include "texture/dots_texture.h"
#include "texture/fbm_texture.h"
#include "texture/image_texture.h"
#include "texture/mix_texture.h"
#include "texture/scale_texture.h"
#include "texture/texture_param.h"

namespace pm {

using FloatTexture =
    std::variant<ScaleTexture<float>, MixTexture<float>, DirectionMixTexture<float>,
                 CheckerboardTexture<float>, DotsTexture<float>, BilerpTexture<float>,
                 ImageTexture<float>, FbmTexture, WrinkledTexture, WindyTexture>;
using RGBTexture =
    std::variant<ScaleTexture<RGB>, MixTexture<RGB>, DirectionMixTexture<RGB>,
                 CheckerboardTexture<RGB>, DotsTexture<RGB>, BilerpTexture<RGB>, ImageTexture<RGB>>;

class TextureSet {
  public:
    /// Adds a texture; its parameters may refer only to textures added before it. Returns
    /// the index a FloatParam or RGBParam names it by.
    int add(FloatTexture texture);
    int add(RGBTexture texture);
    /// Adds an image looked up directly (a normal map); returns its index for image().
    int addImage(std::shared_ptr<const MipMap> image);

    float evaluate(const FloatParam& p, const TextureContext& ctx) const {
        return p.texture < 0 ? p.value : evaluateFloat(p.texture, ctx);
    }
    RGB evaluate(const RGBParam& p, const TextureContext& ctx) const {
        return p.texture < 0 ? p.value : evaluateRgb(p.texture, ctx);
    }
    const MipMap& image(int i) const { return *images_[static_cast<size_t>(i)]; }

    /// No textures at all: every parameter is a constant, no hit needs a footprint.
    bool empty() const { return empty_; }
    size_t floatCount() const { return floats_.size(); }
    size_t rgbCount() const { return rgbs_.size(); }
    /// Bytes of the distinct images the textures hold (each shared image once).
    size_t imageBytes() const;

  private:
    float evaluateFloat(int i, const TextureContext& ctx) const;
    RGB evaluateRgb(int i, const TextureContext& ctx) const;

    std::vector<FloatTexture> floats_;
    std::vector<RGBTexture> rgbs_;
    std::vector<std::shared_ptr<const MipMap>> images_;
    bool empty_ = true;  ///< asked at every hit: kept, not three vectors' sizes
};

}  // namespace pm
