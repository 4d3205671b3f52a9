#include "texture/mipmap.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace pm {
namespace {

/// One level's texels as linear floats, channel-interleaved.
using Floats = std::vector<float>;

/// Box-filters `n` samples (stride `stride`, `count` of them side by side) down to `m`:
/// output i averages the input interval [i·n/m, (i+1)·n/m) weighted by overlap, so odd sizes
/// lose nothing at the edge.
void boxResample(const float* src, float* dst, int n, int m, size_t stride) {
    const double scale = double(n) / m;
    for (int i = 0; i < m; ++i) {
        const double a = i * scale, b = (i + 1) * scale;
        double sum = 0;
        for (int j = int(a); j < n && j < b; ++j) {
            const double w = std::min(b, j + 1.0) - std::max(a, double(j));
            sum += w * src[size_t(j) * stride];
        }
        dst[size_t(i) * stride] = float(sum / scale);
    }
}

/// The (w/2) × (h/2) box-filtered image (sizes rounded down, at least 1).
Floats halve(const Floats& src, int w, int h, int c, int w2, int h2) {
    Floats rows(size_t(w2) * h * c), out(size_t(w2) * h2 * c);
    for (int y = 0; y < h; ++y)
        for (int k = 0; k < c; ++k)
            boxResample(&src[(size_t(y) * w) * c + k], &rows[(size_t(y) * w2) * c + k], w, w2,
                        size_t(c));
    for (int x = 0; x < w2; ++x)
        for (int k = 0; k < c; ++k)
            boxResample(&rows[size_t(x) * c + k], &out[size_t(x) * c + k], h, h2, size_t(w2) * c);
    return out;
}

/// Texel coordinates outside the image moved in, as pbrt-v4's RemapPixelCoords; false when
/// the texel is black (WrapMode::Black).
bool remap(int& x, int& y, int w, int h, WrapMode wrap) {
    switch (wrap) {
        case WrapMode::Repeat:
            x = ((x % w) + w) % w;
            y = ((y % h) + h) % h;
            return true;
        case WrapMode::Clamp:
            x = std::clamp(x, 0, w - 1);
            y = std::clamp(y, 0, h - 1);
            return true;
        case WrapMode::Black:
            return x >= 0 && x < w && y >= 0 && y < h;
        case WrapMode::OctahedralSphere:
            // Across an edge of the octahedral map the image continues mirrored.
            if (x < 0) {
                x = -x;
                y = h - 1 - y;
            } else if (x >= w) {
                x = 2 * w - 1 - x;
                y = h - 1 - y;
            }
            if (y < 0) {
                x = w - 1 - x;
                y = -y;
            } else if (y >= h) {
                x = w - 1 - x;
                y = 2 * h - 1 - y;
            }
            x = std::clamp(x, 0, w - 1);
            y = std::clamp(y, 0, h - 1);
            return true;
    }
    return false;
}

/// st kept where texel indices fit an int: repeat folds it into [0, 1), the other modes
/// give the same values anywhere beyond the image's edges.
Vec2 safeSt(Vec2 st, WrapMode wrap) {
    auto fold = [&](float s) {
        if (!std::isfinite(s)) return 0.0f;
        return wrap == WrapMode::Repeat ? s - std::floor(s) : std::clamp(s, -1.0f, 2.0f);
    };
    return Vec2(fold(st.x), fold(st.y));
}

template <class T>
T lerp(float t, T a, T b) {
    return a * (1 - t) + b * t;
}

/// pbrt-v4's EWA weights: exp(−2 r²) − exp(−2) at r² = i / (size − 1).
const std::array<float, 128>& ewaWeights() {
    static const std::array<float, 128> table = [] {
        std::array<float, 128> t{};
        for (size_t i = 0; i < t.size(); ++i) {
            const float r2 = float(i) / float(t.size() - 1);
            t[i] = std::exp(-2 * r2) - std::exp(-2.0f);
        }
        return t;
    }();
    return table;
}

}  // namespace

MipMap::MipMap(TexelImage image, ColorEncoding encoding)
    : format_(image.format), channels_(image.channels) {
    if (format_ == TexelImage::Format::U8 || format_ == TexelImage::Format::U16) {
        const size_t codes = format_ == TexelImage::Format::U8 ? 256 : 65536;
        decode_.resize(codes);
        for (size_t i = 0; i < codes; ++i)
            decode_[i] = encoding.toLinear(float(i) / float(codes - 1));
    }
    Level base;
    base.width = image.width;
    base.height = image.height;
    base.u8 = std::move(image.u8);
    base.u16 = std::move(image.u16);
    base.f32 = std::move(image.f32);
    levels_.push_back(std::move(base));
    // Each level from the one above, filtered in linear values and stored back as codes.
    const int c = channels_;
    while (levels_.back().width > 1 && levels_.back().height > 1) {
        const Level& top = levels_.back();
        const int w = top.width, h = top.height;
        Floats linear(size_t(w) * h * c);
        for (size_t i = 0; i < linear.size(); ++i) linear[i] = channel(top, i / c, int(i % c));
        Level next;
        next.width = std::max(1, w / 2);
        next.height = std::max(1, h / 2);
        Floats half = halve(linear, w, h, c, next.width, next.height);
        switch (format_) {
            case TexelImage::Format::U8:
                next.u8.resize(half.size());
                for (size_t i = 0; i < half.size(); ++i)
                    next.u8[i] = uint8_t(std::lround(encoding.fromLinear(half[i]) * 255));
                break;
            case TexelImage::Format::U16:
                next.u16.resize(half.size());
                for (size_t i = 0; i < half.size(); ++i)
                    next.u16[i] = uint16_t(std::lround(encoding.fromLinear(half[i]) * 65535));
                break;
            case TexelImage::Format::F32:
                next.f32 = std::move(half);
                break;
        }
        levels_.push_back(std::move(next));
    }
}

size_t MipMap::bytes() const {
    size_t n = decode_.size() * sizeof(float);
    for (const Level& l : levels_)
        n += l.u8.size() + l.u16.size() * sizeof(uint16_t) + l.f32.size() * sizeof(float);
    return n;
}

float MipMap::channel(const Level& l, size_t texel, int c) const {
    const size_t i = texel * size_t(channels_) + size_t(c);
    switch (format_) {
        case TexelImage::Format::U8:
            return decode_[l.u8[i]];
        case TexelImage::Format::U16:
            return decode_[l.u16[i]];
        case TexelImage::Format::F32:
            return l.f32[i];
    }
    return 0;
}

template <>
float MipMap::value<float>(const Level& l, size_t texel) const {
    return channel(l, texel, 0);
}

template <>
RGB MipMap::value<RGB>(const Level& l, size_t texel) const {
    if (channels_ == 1) return RGB(channel(l, texel, 0));
    return RGB(channel(l, texel, 0), channel(l, texel, 1), channel(l, texel, 2));
}

template <class T>
T MipMap::texel(int level, int x, int y, WrapMode wrap) const {
    const Level& l = levels_[size_t(level)];
    if (!remap(x, y, l.width, l.height, wrap)) return T(0);
    return value<T>(l, size_t(y) * size_t(l.width) + size_t(x));
}

template <class T>
T MipMap::bilerp(int level, Vec2 st, WrapMode wrap) const {
    st = safeSt(st, wrap);
    const Level& l = levels_[size_t(level)];
    const float x = st.x * float(l.width) - 0.5f, y = st.y * float(l.height) - 0.5f;
    const float fx = std::floor(x), fy = std::floor(y);
    const int xi = int(fx), yi = int(fy);
    const float dx = x - fx, dy = y - fy;
    return texel<T>(level, xi, yi, wrap) * ((1 - dx) * (1 - dy)) +
           texel<T>(level, xi + 1, yi, wrap) * (dx * (1 - dy)) +
           texel<T>(level, xi, yi + 1, wrap) * ((1 - dx) * dy) +
           texel<T>(level, xi + 1, yi + 1, wrap) * (dx * dy);
}

template <class T>
T MipMap::filter(Vec2 st, Vec2 dst0, Vec2 dst1, const MipFilterOptions& options,
                 WrapMode wrap) const {
    // The level whose texels are as wide as the footprint: level 0's texel is 1 / size wide,
    // level l's about 2^l times that (pbrt-v4: nLevels − 1 + log2 width for 2^(n−1) texels).
    const float size = float(std::max(levels_[0].width, levels_[0].height));
    const int last = levels() - 1;
    auto coarsest = [&] {
        const Level& l = levels_[size_t(last)];
        return l.width == 1 && l.height == 1 ? texel<T>(last, 0, 0, wrap)
                                             : bilerp<T>(last, st, wrap);
    };
    if (options.filter != FilterFunction::Ewa) {
        const float width =
            2 * std::max({std::abs(dst0.x), std::abs(dst0.y), std::abs(dst1.x), std::abs(dst1.y)});
        float level = std::log2(std::max(width * size, 1e-8f));
        if (!(level < float(last))) return coarsest();
        const int i = std::max(0, int(std::floor(level)));
        switch (options.filter) {
            case FilterFunction::Point: {
                const Level& l = levels_[size_t(i)];
                const Vec2 s = safeSt(st, wrap);
                return texel<T>(i, int(std::lround(s.x * float(l.width) - 0.5f)),
                                int(std::lround(s.y * float(l.height) - 0.5f)), wrap);
            }
            case FilterFunction::Bilinear:
                return bilerp<T>(i, st, wrap);
            default:
                // Between the two levels the width falls between (pbrt-v4 keeps level 0 alone
                // up to level 1; this blends there too, so the value is continuous).
                if (level <= 0) return bilerp<T>(0, st, wrap);
                return lerp(level - float(i), bilerp<T>(i, st, wrap), bilerp<T>(i + 1, st, wrap));
        }
    }
    // EWA: the ellipse of the footprint, its eccentricity at most maxAnisotropy, on the level
    // its minor axis selects.
    if (dst0.x * dst0.x + dst0.y * dst0.y < dst1.x * dst1.x + dst1.y * dst1.y)
        std::swap(dst0, dst1);
    const float longer = std::sqrt(dst0.x * dst0.x + dst0.y * dst0.y);
    float shorter = std::sqrt(dst1.x * dst1.x + dst1.y * dst1.y);
    if (!std::isfinite(longer)) return coarsest();
    if (shorter * options.maxAnisotropy < longer && shorter > 0) {
        const float scale = longer / (shorter * options.maxAnisotropy);
        dst1 = dst1 * scale;
        shorter *= scale;
    }
    if (!(shorter > 0)) return bilerp<T>(0, st, wrap);
    const float lod = std::max(0.0f, std::log2(shorter * size));
    if (!(lod < float(last))) return coarsest();
    const int i = int(std::floor(lod));
    return lerp(lod - float(i), ewa<T>(i, st, dst0, dst1, wrap),
                ewa<T>(i + 1, st, dst0, dst1, wrap));
}

template <class T>
T MipMap::ewa(int level, Vec2 st, Vec2 dst0, Vec2 dst1, WrapMode wrap) const {
    st = safeSt(st, wrap);
    const Level& l = levels_[size_t(level)];
    const float w = float(l.width), h = float(l.height);
    // In texel units of this level.
    const float s = st.x * w - 0.5f, t = st.y * h - 0.5f;
    dst0 = Vec2(dst0.x * w, dst0.y * h);
    dst1 = Vec2(dst1.x * w, dst1.y * h);
    // The implicit ellipse A s² + B s t + C t² < 1 around the footprint's axes (Heckbert),
    // widened by a texel so that it covers at least one.
    float A = dst0.y * dst0.y + dst1.y * dst1.y + 1;
    float B = -2 * (dst0.x * dst0.y + dst1.x * dst1.y);
    float C = dst0.x * dst0.x + dst1.x * dst1.x + 1;
    const float invF = 1 / (A * C - B * B * 0.25f);
    A *= invF;
    B *= invF;
    C *= invF;
    const float det = -B * B + 4 * A * C, invDet = 1 / det;
    const float uSqrt = std::sqrt(std::max(0.0f, det * C)),
                vSqrt = std::sqrt(std::max(0.0f, A * det));
    const int s0 = int(std::ceil(s - 2 * invDet * uSqrt)),
              s1 = int(std::floor(s + 2 * invDet * uSqrt));
    const int t0 = int(std::ceil(t - 2 * invDet * vSqrt)),
              t1 = int(std::floor(t + 2 * invDet * vSqrt));
    const std::array<float, 128>& weights = ewaWeights();
    T sum(0);
    float total = 0;
    for (int it = t0; it <= t1; ++it) {
        const float tt = float(it) - t;
        for (int is = s0; is <= s1; ++is) {
            const float ss = float(is) - s;
            const float r2 = A * ss * ss + B * ss * tt + C * tt * tt;
            if (!(r2 < 1)) continue;
            const float wgt = weights[std::min(size_t(r2 * 128), size_t(127))];
            sum = sum + texel<T>(level, is, it, wrap) * wgt;
            total += wgt;
        }
    }
    return total > 0 ? sum / total : bilerp<T>(level, st, wrap);
}

template float MipMap::texel<float>(int, int, int, WrapMode) const;
template RGB MipMap::texel<RGB>(int, int, int, WrapMode) const;
template float MipMap::bilerp<float>(int, Vec2, WrapMode) const;
template RGB MipMap::bilerp<RGB>(int, Vec2, WrapMode) const;
template float MipMap::filter<float>(Vec2, Vec2, Vec2, const MipFilterOptions&, WrapMode) const;
template RGB MipMap::filter<RGB>(Vec2, Vec2, Vec2, const MipFilterOptions&, WrapMode) const;

}  // namespace pm
