// Image files as textures read them: .exr and .pfm through io/image_io.h, PNG, TGA, JPEG, BMP,
// HDR (whatever stb_image reads) through stb_image, into the texels the file stores (8- or
// 16-bit codes, or floats) for a MipMap (texture/mipmap.h), which decodes the codes by the
// texture's encoding as pbrt-v4's ColorEncoding; float images are linear already. Light images
// (environment maps, area-light images) are read through the same decoder into linear RGB.
#pragma once

#include <filesystem>
#include <string>

#include "core/error.h"
#include "core/image.h"
#include "core/rgb.h"
#include "texture/color_encoding.h"
#include "texture/mipmap.h"

namespace pm::pbrt {

using pm::ColorEncoding;

/// "linear", "sRGB" or "gamma <value>" (pbrt-v4's ColorEncoding::Get); Error at loc otherwise.
ColorEncoding parseEncoding(const std::string& text, const FileLoc& loc);
/// pbrt-v4's default "encoding" of an image texture (ImageTexture::Create): sRGB for .png
/// files, linear for any other. Only PNG files are decoded by it: see fileEncoding.
ColorEncoding defaultEncoding(const std::filesystem::path& file);
/// The encoding pbrt-v4's Image::Read decodes a file's codes with when asked for `requested`:
/// `requested` for PNG and float images (which are linear whatever it says); sRGB for every
/// other format (TGA, JPEG, BMP: stb_image's reader, to which pbrt-v4 passes no encoding).
ColorEncoding fileEncoding(const std::filesystem::path& file, const ColorEncoding& requested);
/// The encoding of light images (environment maps, area light images): pbrt-v4's Image::Read
/// decodes their 8- and 16-bit files from sRGB (they take no "encoding"); float images are
/// linear whatever it says.
inline const ColorEncoding kLightImageEncoding{};

/// The texels of an image file as it stores them: one channel for a grey image (with or
/// without alpha), three for a colour one; alpha is dropped (pbrt-v4's textures read only
/// R, G, B or the grey channel). Throws pm::Error naming the file if it is missing,
/// truncated or not an image.
TexelImage readTexelImage(const std::filesystem::path& file);

/// The image's pixels in linear RGB, top row first: .exr and .pfm as they are, other formats
/// decoded by `encoding` (alpha dropped, grey copied to all three channels). Throws pm::Error
/// naming the file if it is missing, truncated or not an image.
Image readImageFile(const std::filesystem::path& file, const ColorEncoding& encoding);

}  // namespace pm::pbrt
