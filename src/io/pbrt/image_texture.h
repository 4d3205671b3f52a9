// Image files as textures read them: .exr and .pfm through io/image_io.h, PNG, TGA, JPEG, BMP,
// HDR (whatever stb_image reads) through stb_image, into the texels the file stores (8- or
// 16-bit codes, or floats) for a MipMap (texture/mipmap.h), which decodes the codes by the
// texture's encoding as pbrt-v4's ColorEncoding; float images are linear already. Also the
// average of such an image, which the environment light still uses.
#pragma once

#include <filesystem>
#include <string>

#include "core/error.h"
#include "core/rgb.h"
#include "texture/color_encoding.h"
#include "texture/mipmap.h"

namespace pm::pbrt {

using pm::ColorEncoding;

/// "linear", "sRGB" or "gamma <value>" (pbrt-v4's ColorEncoding::Get); Error at loc otherwise.
ColorEncoding parseEncoding(const std::string& text, const FileLoc& loc);
/// pbrt-v4's default (ImageTexture::Create): sRGB for .png files, linear for any other.
ColorEncoding defaultEncoding(const std::filesystem::path& file);

/// The texels of an image file as it stores them: one channel for a grey image (with or
/// without alpha), three for a colour one; alpha is dropped (pbrt-v4's textures read only
/// R, G, B or the grey channel). Throws pm::Error naming the file if it is missing,
/// truncated or not an image.
TexelImage readTexelImage(const std::filesystem::path& file);

struct ImageTextureOptions {
    ColorEncoding encoding;
    float scale = 1;
    bool invert = false;
};

/// The mean over the image's pixels of each channel's texture value, as pbrt-v4 evaluates an
/// image texture per texel: v = scale · (linear value), or max(0, 1 − v) if invert; negative
/// values clamp to 0. (Per pixel, because of that clamp.) A grey image is grey in all three
/// channels. Throws as readTexelImage.
RGB averageImageTexture(const std::filesystem::path& file, const ImageTextureOptions& options);

}  // namespace pm::pbrt
