#include "io/pbrt/image_texture.h"

#include <stb/stb_image.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <vector>

#include "io/image_io.h"

namespace pm::pbrt {
namespace {

namespace fs = std::filesystem;

std::string lowerExtension(const fs::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

/// The texels of a file stb_image reads: 8- or 16-bit codes, or floats for Radiance HDR.
TexelImage readStbTexels(const fs::path& file) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
        throw Error(FileLoc{file.string()},
                    fs::exists(file, ec) ? "not a regular file" : "no such file");
    const std::string name = file.string();
    int w = 0, h = 0, inFile = 0;
    if (!stbi_info(name.c_str(), &w, &h, &inFile))
        throw Error(FileLoc{name}, std::string("cannot read the image: ") + stbi_failure_reason());
    TexelImage image;
    image.channels = inFile <= 2 ? 1 : 3;  // grey (+ alpha) or RGB (+ alpha)
    // Freed by stbi_image_free whatever happens to the copy.
    auto release = [](void* p) { stbi_image_free(p); };
    auto copy = [&](const auto* data, auto& out) {
        if (!data)
            throw Error(FileLoc{name},
                        std::string("cannot read the image: ") + stbi_failure_reason());
        image.width = w;
        image.height = h;
        out.assign(data, data + size_t(w) * size_t(h) * size_t(image.channels));
    };
    if (stbi_is_hdr(name.c_str())) {
        image.format = TexelImage::Format::F32;
        std::unique_ptr<float, decltype(release)> data(
            stbi_loadf(name.c_str(), &w, &h, &inFile, image.channels), release);
        copy(data.get(), image.f32);
    } else if (stbi_is_16_bit(name.c_str())) {
        image.format = TexelImage::Format::U16;
        std::unique_ptr<stbi_us, decltype(release)> data(
            stbi_load_16(name.c_str(), &w, &h, &inFile, image.channels), release);
        copy(data.get(), image.u16);
    } else {
        image.format = TexelImage::Format::U8;
        std::unique_ptr<stbi_uc, decltype(release)> data(
            stbi_load(name.c_str(), &w, &h, &inFile, image.channels), release);
        copy(data.get(), image.u8);
    }
    return image;
}

}  // namespace

ColorEncoding parseEncoding(const std::string& text, const FileLoc& loc) {
    ColorEncoding e;
    if (text == "linear") {
        e.kind = ColorEncoding::Kind::Linear;
    } else if (text == "sRGB") {
        e.kind = ColorEncoding::Kind::Srgb;
    } else if (text.rfind("gamma ", 0) == 0) {
        char* end = nullptr;
        const char* value = text.c_str() + 6;
        e.gamma = std::strtof(value, &end);
        if (end == value || *end != '\0' || !(e.gamma > 0) || !std::isfinite(e.gamma))
            throw Error(loc, "encoding \"" + text + "\": the gamma must be a number > 0");
        e.kind = ColorEncoding::Kind::Gamma;
    } else {
        throw Error(loc, "unknown encoding \"" + text +
                             "\" (expected \"linear\", \"sRGB\" or \"gamma <value>\")");
    }
    return e;
}

ColorEncoding defaultEncoding(const fs::path& file) {
    ColorEncoding e;
    e.kind =
        lowerExtension(file) == ".png" ? ColorEncoding::Kind::Srgb : ColorEncoding::Kind::Linear;
    return e;
}

ColorEncoding fileEncoding(const fs::path& file, const ColorEncoding& requested) {
    const std::string ext = lowerExtension(file);
    const bool floats = ext == ".exr" || ext == ".pfm" || ext == ".hdr";  // no codes to decode
    return ext == ".png" || floats ? requested : ColorEncoding{};
}

TexelImage readTexelImage(const fs::path& file) {
    const std::string ext = lowerExtension(file);
    if (ext != ".exr" && ext != ".pfm") return readStbTexels(file);
    Image decoded = readImage(file);
    TexelImage image;
    image.format = TexelImage::Format::F32;
    image.width = decoded.width;
    image.height = decoded.height;
    image.channels = 3;
    image.f32.reserve(decoded.pixels.size() * 3);
    for (const RGB& p : decoded.pixels) image.f32.insert(image.f32.end(), {p.r, p.g, p.b});
    return image;
}

Image readImageFile(const fs::path& file, const ColorEncoding& encoding) {
    const TexelImage texels = readTexelImage(file);
    Image image;
    image.width = texels.width;
    image.height = texels.height;
    const size_t n = size_t(texels.width) * size_t(texels.height);
    auto linear = [&](size_t i) {
        switch (texels.format) {
            case TexelImage::Format::U8:
                return encoding.toLinear(texels.u8[i] / 255.0f);
            case TexelImage::Format::U16:
                return encoding.toLinear(texels.u16[i] / 65535.0f);
            case TexelImage::Format::F32:
                break;
        }
        return texels.f32[i];
    };
    image.pixels.resize(n);
    for (size_t t = 0; t < n; ++t)
        for (int c = 0; c < 3; ++c)
            image.pixels[t][c] =
                linear(t * size_t(texels.channels) + size_t(texels.channels == 1 ? 0 : c));
    return image;
}

}  // namespace pm::pbrt
