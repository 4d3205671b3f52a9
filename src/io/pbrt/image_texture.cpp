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

/// Linear RGB of every pixel, read by stb_image; codes decoded by `encoding`.
Image readStbPixels(const fs::path& file, const ColorEncoding& encoding) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
        throw Error(FileLoc{file.string()},
                    fs::exists(file, ec) ? "not a regular file" : "no such file");
    const std::string name = file.string();
    int w = 0, h = 0, channels = 0;
    Image image;
    std::vector<RGB>& pixels = image.pixels;
    auto fill = [&](const auto* data, float toUnit, bool decode) {
        if (!data)
            throw Error(FileLoc{name},
                        std::string("cannot read the image: ") + stbi_failure_reason());
        pixels.resize(size_t(w) * size_t(h));
        for (size_t i = 0; i < pixels.size(); ++i)
            for (int c = 0; c < 3; ++c) {
                float v = float(data[3 * i + size_t(c)]) * toUnit;
                pixels[i][c] = decode ? encoding.toLinear(v) : v;
            }
    };
    // Freed by stbi_image_free whatever happens to the decoding loop.
    auto release = [](void* p) { stbi_image_free(p); };
    if (stbi_is_hdr(name.c_str())) {
        std::unique_ptr<float, decltype(release)> data(
            stbi_loadf(name.c_str(), &w, &h, &channels, 3), release);
        fill(data.get(), 1.0f, false);  // Radiance HDR: linear floats
    } else if (stbi_is_16_bit(name.c_str())) {
        std::unique_ptr<stbi_us, decltype(release)> data(
            stbi_load_16(name.c_str(), &w, &h, &channels, 3), release);
        fill(data.get(), 1.0f / 65535, true);
    } else {
        std::unique_ptr<stbi_uc, decltype(release)> data(
            stbi_load(name.c_str(), &w, &h, &channels, 3), release);
        fill(data.get(), 1.0f / 255, true);
    }
    image.width = w;
    image.height = h;
    return image;
}

}  // namespace

float ColorEncoding::toLinear(float c) const {
    switch (kind) {
        case Kind::Linear:
            return c;
        case Kind::Srgb:  // IEC 61966-2-1
            return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
        case Kind::Gamma:
            return std::pow(c, gamma);
    }
    return c;
}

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

Image readImageFile(const fs::path& file, const ColorEncoding& encoding) {
    const std::string ext = lowerExtension(file);
    return ext == ".exr" || ext == ".pfm" ? readImage(file) : readStbPixels(file, encoding);
}

RGB averageImageTexture(const fs::path& file, const ImageTextureOptions& options) {
    const std::vector<RGB> pixels = readImageFile(file, options.encoding).pixels;
    double sum[3] = {0, 0, 0};
    for (const RGB& p : pixels)
        for (int c = 0; c < 3; ++c) {
            float v = options.scale * p[c];
            sum[c] += std::max(0.0f, options.invert ? 1 - v : v);
        }
    const double n = double(std::max<size_t>(1, pixels.size()));
    return RGB(float(sum[0] / n), float(sum[1] / n), float(sum[2] / n));
}

}  // namespace pm::pbrt
