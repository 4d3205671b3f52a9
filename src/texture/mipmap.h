// An image texture's MIP map: the decoded image and its box-filtered halvings, looked up with
// pbrt-v4's filters (point, bilinear, trilinear, EWA) and wrap modes. Texels keep the file's
// precision (8-bit and 16-bit codes decoded through a table, floats as floats), so the whole
// pyramid takes at most 4/3 of the decoded image.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/rgb.h"
#include "core/vec2.h"
#include "texture/color_encoding.h"

namespace pm {

/// An image as its file stores it: 1 (grey) or 3 (RGB) channels of 8-bit or 16-bit codes or
/// floats, row by row from the top-left texel.
struct TexelImage {
    enum class Format { U8, U16, F32 };
    Format format = Format::F32;
    int width = 0, height = 0, channels = 3;
    std::vector<uint8_t> u8;
    std::vector<uint16_t> u16;
    std::vector<float> f32;
};

enum class WrapMode { Repeat, Black, Clamp, OctahedralSphere };
enum class FilterFunction { Point, Bilinear, Trilinear, Ewa };

struct MipFilterOptions {
    FilterFunction filter = FilterFunction::Bilinear;
    float maxAnisotropy = 8;  ///< EWA: the longest ratio of the footprint's axes
};

class MipMap {
  public:
    /// The pyramid of `image`, its codes decoded by `encoding` (floats are linear already).
    /// Each level halves the one above (box filter, exact for odd sizes), down to a side of 1.
    MipMap(TexelImage image, ColorEncoding encoding);

    int levels() const { return static_cast<int>(levels_.size()); }
    int width(int level) const { return levels_[static_cast<size_t>(level)].width; }
    int height(int level) const { return levels_[static_cast<size_t>(level)].height; }
    int channels() const { return channels_; }
    /// Bytes of every level's texels and the decoding table.
    size_t bytes() const;

    /// The linear value of texel (x, y) of `level`, coordinates outside the image remapped
    /// by `wrap` (black outside for WrapMode::Black). T = float reads the first channel;
    /// RGB repeats a grey one.
    template <class T>
    T texel(int level, int x, int y, WrapMode wrap) const;
    /// Bilinear interpolation of `level` at st ∈ [0, 1]² (texel centres at (i + ½) / size).
    template <class T>
    T bilerp(int level, Vec2 st, WrapMode wrap) const;
    /// The filtered value at st over the footprint spanned by dst0 = (∂s/∂x, ∂t/∂x) and
    /// dst1 = (∂s/∂y, ∂t/∂y) (pbrt-v4's MIPMap::Filter).
    template <class T>
    T filter(Vec2 st, Vec2 dst0, Vec2 dst1, const MipFilterOptions& options, WrapMode wrap) const;

  private:
    struct Level {
        int width = 0, height = 0;
        std::vector<uint8_t> u8;
        std::vector<uint16_t> u16;
        std::vector<float> f32;
    };
    float channel(const Level& l, size_t texel, int c) const;
    template <class T>
    T value(const Level& l, size_t texel) const;
    template <class T>
    T ewa(int level, Vec2 st, Vec2 dst0, Vec2 dst1, WrapMode wrap) const;

    TexelImage::Format format_;
    int channels_;
    std::vector<float> decode_;  ///< linear value of each 8- or 16-bit code
    std::vector<Level> levels_;
};

}  // namespace pm
