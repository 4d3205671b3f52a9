#include "io/image_io.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/file_bytes.h"
#include "io/pbrt/image_texture.h"
#include "texture/color_encoding.h"

namespace pm {

namespace fs = std::filesystem;

namespace {

enum class Format { Png, Exr, Pfm };

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
    throw Error(FileLoc{path.string()}, what);
}

// ".png, .exr or .pfm", for the messages.
std::string extensionList() {
    const auto& exts = supportedImageExtensions();
    std::string list;
    for (size_t i = 0; i < exts.size(); ++i) {
        if (i > 0) list += i + 1 == exts.size() ? " or " : ", ";
        list += exts[i];
    }
    return list;
}

Format formatOf(const fs::path& path) {
    const std::string ext = path.extension().string();
    std::string lower = ext;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (lower == ".png") return Format::Png;
    if (lower == ".exr") return Format::Exr;
    if (lower == ".pfm") return Format::Pfm;
    if (ext.empty()) fail(path, "missing image extension (use " + extensionList() + ")");
    fail(path, "unknown image extension '" + ext + "' (use " + extensionList() + ")");
}

void checkSize(const fs::path& path, const Image& image) {
    if (image.width <= 0 || image.height <= 0)
        fail(path, "cannot write an empty image (" + std::to_string(image.width) + "x" +
                       std::to_string(image.height) + ")");
    if (image.pixels.size() != static_cast<size_t>(image.width) * image.height)
        fail(path, "image has " + std::to_string(image.pixels.size()) + " pixels, expected " +
                       std::to_string(image.width) + "x" + std::to_string(image.height));
}

// ---- PNG -------------------------------------------------------------------------------------

void appendBytes(void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                               static_cast<size_t>(size));
}

void writePng(const fs::path& path, const Image& image, float exposure) {
    const float scale = std::exp2(exposure);
    std::vector<unsigned char> codes(image.pixels.size() * 3);
    for (size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) codes[3 * i + c] = linearToSrgb8(image.pixels[i][c] * scale);
    // Encode in memory first: stb reports only success or failure, and the bytes then go
    // through the same atomic writer as every other file.
    std::string png;
    if (stbi_write_png_to_func(appendBytes, &png, image.width, image.height, 3, codes.data(),
                               image.width * 3) == 0)
        fail(path, "PNG encoding failed");
    writeFileAtomically(path, png);
}

// ---- OpenEXR ---------------------------------------------------------------------------------

constexpr const char* kChannelNames[3] = {"R", "G", "B"};
constexpr size_t kChannelOffsets[3] = {offsetof(RGB, r), offsetof(RGB, g), offsetof(RGB, b)};

void writeExr(const fs::path& path, const Image& image) {
    writeFileAtomically(path, [&](const fs::path& tmp) {
        // 32-bit float (not half) so that values read back exactly.
        Imf::Header header(image.width, image.height);
        for (const char* name : kChannelNames) header.channels().insert(name, Imf::FLOAT);
        Imf::OutputFile file(tmp.c_str(), header);
        const char* base = reinterpret_cast<const char*>(image.pixels.data());
        Imf::FrameBuffer frame;
        for (int c = 0; c < 3; ++c)
            frame.insert(kChannelNames[c], Imf::Slice::Make(Imf::FLOAT, base + kChannelOffsets[c],
                                                            header.dataWindow(), sizeof(RGB),
                                                            sizeof(RGB) * image.width));
        file.setFrameBuffer(frame);
        file.writePixels(image.height);
    });
}

Image readExr(const fs::path& path) {
    try {
        Imf::InputFile file(path.c_str());
        const Imath::Box2i window = file.header().dataWindow();
        const Imf::ChannelList& channels = file.header().channels();
        const bool rgb =
            channels.findChannel("R") && channels.findChannel("G") && channels.findChannel("B");
        if (!rgb && !channels.findChannel("Y"))
            fail(path, "OpenEXR file has no R, G, B or Y channels");
        Image image(window.max.x - window.min.x + 1, window.max.y - window.min.y + 1);
        char* base = reinterpret_cast<char*>(image.pixels.data());
        Imf::FrameBuffer frame;
        for (int c = 0; c < (rgb ? 3 : 1); ++c)
            frame.insert(rgb ? kChannelNames[c] : "Y",
                         Imf::Slice::Make(Imf::FLOAT, base + kChannelOffsets[c], window,
                                          sizeof(RGB), sizeof(RGB) * image.width));
        file.setFrameBuffer(frame);
        file.readPixels(window.min.y, window.max.y);
        if (!rgb)
            for (RGB& p : image.pixels) p = RGB(p.r);
        return image;
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        fail(path, std::string("cannot read OpenEXR file: ") + e.what());
    }
}

// ---- PFM -------------------------------------------------------------------------------------

void appendFloatLE(std::string& out, float v) {
    uint32_t bits;
    std::memcpy(&bits, &v, 4);
    for (int shift = 0; shift < 32; shift += 8) out.push_back(static_cast<char>(bits >> shift));
}

float floatFromBytes(const unsigned char* p, bool littleEndian) {
    uint32_t bits = 0;
    for (int i = 0; i < 4; ++i) bits |= uint32_t(p[littleEndian ? i : 3 - i]) << (8 * i);
    float v;
    std::memcpy(&v, &bits, 4);
    return v;
}

void writePfm(const fs::path& path, const Image& image) {
    // A negative scale marks little-endian data; rows run bottom to top (the PFM definition).
    std::string out =
        "PF\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n-1.0\n";
    out.reserve(out.size() + image.pixels.size() * 12);
    for (int y = image.height - 1; y >= 0; --y)
        for (int x = 0; x < image.width; ++x)
            for (int c = 0; c < 3; ++c) appendFloatLE(out, image.at(x, y)[c]);
    writeFileAtomically(path, out);
}

// Header: magic, width, height, scale, separated by white space, then exactly one white space
// character before the binary data.
class PfmHeaderParser {
  public:
    PfmHeaderParser(const fs::path& path, const std::string& bytes) : path_(path), bytes_(bytes) {}

    std::string token(const char* what) {
        while (pos_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[pos_])))
            ++pos_;
        const size_t start = pos_;
        while (pos_ < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[pos_])))
            ++pos_;
        if (start == pos_) fail(path_, std::string("malformed PFM header: missing ") + what);
        return bytes_.substr(start, pos_ - start);
    }

    template <typename T>
    T number(const char* what) {
        const std::string text = token(what);
        T value{};
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (ec != std::errc() || end != text.data() + text.size())
            fail(path_, std::string("malformed PFM header: bad ") + what + " '" + text + "'");
        return value;
    }

    /// Offset of the pixel data, past the single white space that ends the header.
    size_t dataStart() {
        if (pos_ >= bytes_.size()) fail(path_, "truncated PFM: no pixel data");
        return pos_ + 1;
    }

  private:
    const fs::path& path_;
    const std::string& bytes_;
    size_t pos_ = 0;
};

Image readPfm(const fs::path& path) {
    const std::string bytes = readFileBytes(path);
    PfmHeaderParser header(path, bytes);
    const std::string magic = header.token("'PF' or 'Pf'");
    if (magic != "PF" && magic != "Pf")
        fail(path,
             "not a PFM file (starts with '" + magic.substr(0, 8) + "', expected 'PF' or 'Pf')");
    const int channels = magic == "PF" ? 3 : 1;
    const int width = header.number<int>("width");
    const int height = header.number<int>("height");
    if (width <= 0 || height <= 0 || uint64_t(width) * uint64_t(height) > (uint64_t(1) << 32))
        fail(path, "malformed PFM header: bad size " + std::to_string(width) + "x" +
                       std::to_string(height));
    const double scale = header.number<double>("scale");
    if (scale == 0 || !std::isfinite(scale))
        fail(path, "malformed PFM header: scale must be finite and non-zero");
    // The scale's sign gives the byte order; its magnitude is not applied (radiance is stored
    // as is by every writer we know, including ours).
    const bool littleEndian = scale < 0;

    const size_t start = header.dataStart();
    const size_t expected = size_t(width) * size_t(height) * size_t(channels) * 4;
    const size_t found = bytes.size() - std::min(start, bytes.size());
    if (found < expected)
        fail(path, "truncated PFM: expected " + std::to_string(expected) +
                       " bytes of pixel data, found " + std::to_string(found));

    Image image(width, height);
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data()) + start;
    for (int row = 0; row < height; ++row)
        for (int x = 0; x < width; ++x) {
            RGB& pixel = image.at(x, height - 1 - row);
            for (int c = 0; c < channels; ++c, p += 4) pixel[c] = floatFromBytes(p, littleEndian);
            if (channels == 1) pixel = RGB(pixel.r);
        }
    return image;
}

}  // namespace

const std::vector<std::string>& supportedImageExtensions() {
    static const std::vector<std::string> extensions = {".png", ".exr", ".pfm"};
    return extensions;
}

unsigned char linearToSrgb8(float v) {
    if (!(v > 0)) return 0;  // also NaN
    if (v >= 1) return 255;
    // IEC 61966-2-1: linear segment near black, power 1/2.4 above.
    const float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
    return static_cast<unsigned char>(std::lround(s * 255));
}

void writeImage(const fs::path& path, const Image& image, float exposure) {
    const Format format = formatOf(path);
    checkSize(path, image);
    switch (format) {
        case Format::Png:
            return writePng(path, image, exposure);
        case Format::Exr:
            return writeExr(path, image);
        case Format::Pfm:
            return writePfm(path, image);
    }
}

Image readImage(const fs::path& path) {
    switch (formatOf(path)) {
        case Format::Exr:
            return readExr(path);
        case Format::Pfm:
            return readPfm(path);
        case Format::Png:
            // 8-bit sRGB, as writeImage stores it: decoded to linear by the texture reader's
            // decoder (stb_image), the one the project has.
            return pbrt::readImageFile(path, ColorEncoding{});
    }
    fail(path, "unknown image format");
}

void checkImageWritable(const fs::path& path) {
    formatOf(path);
    checkWritable(path);
}

}  // namespace pm
