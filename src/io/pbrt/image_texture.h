// pbrt-v4 image textures reduced to their average colour (our materials are uniform over a
// surface): .exr and .pfm through io/image_io.h, PNG, TGA, JPEG, BMP, HDR (whatever stb_image
// reads) through stb_image. 8- and 16-bit codes are decoded to linear values by the texture's
// encoding, as pbrt-v4's ColorEncoding; float images are linear already.
#pragma once

#include <filesystem>
#include <string>

#include "core/error.h"
#include "core/image.h"
#include "core/rgb.h"

namespace pm::pbrt {

/// pbrt-v4's ColorEncoding: how an 8- or 16-bit code c ∈ [0, 1] becomes a linear value.
struct ColorEncoding {
    enum class Kind { Linear, Srgb, Gamma };
    Kind kind = Kind::Srgb;
    float gamma = 1;  ///< for Kind::Gamma: c^gamma
    float toLinear(float c) const;
};

/// "linear", "sRGB" or "gamma <value>" (pbrt-v4's ColorEncoding::Get); Error at loc otherwise.
ColorEncoding parseEncoding(const std::string& text, const FileLoc& loc);
/// pbrt-v4's default (ImageTexture::Create): sRGB for .png files, linear for any other.
ColorEncoding defaultEncoding(const std::filesystem::path& file);
/// The encoding of light images (environment maps, area light images): pbrt-v4's Image::Read
/// decodes their 8- and 16-bit files from sRGB (they take no "encoding"); float images are
/// linear whatever it says.
inline const ColorEncoding kLightImageEncoding{};

struct ImageTextureOptions {
    ColorEncoding encoding;
    float scale = 1;
    bool invert = false;
};

/// The image's pixels in linear RGB, top row first: .exr and .pfm as they are, other formats
/// decoded by `encoding` (alpha dropped, grey copied to all three channels). Throws pm::Error
/// naming the file if it is missing, truncated or not an image.
Image readImageFile(const std::filesystem::path& file, const ColorEncoding& encoding);

/// The mean over the image's pixels of each channel's texture value, as pbrt-v4 evaluates an
/// image texture per texel: v = scale · (linear value), or max(0, 1 − v) if invert; negative
/// values clamp to 0. (Per pixel, because of that clamp.) Alpha is dropped, a grey image is
/// grey in all three channels. Throws pm::Error naming the file if it is missing, truncated or
/// not an image.
RGB averageImageTexture(const std::filesystem::path& file, const ImageTextureOptions& options);

}  // namespace pm::pbrt
