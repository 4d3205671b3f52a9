#include "core/image_compare.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace pm {

namespace {

void checkSameSize(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height)
        throw Error("cannot compare images of different sizes: " + std::to_string(a.width) + "x" +
                    std::to_string(a.height) + " against " + std::to_string(b.width) + "x" +
                    std::to_string(b.height));
}

/// (x - ref) / |ref|, defined as 0 when both are 0 (two black images agree) and +-inf when only
/// the reference is 0.
double relativeDifference(double x, double ref) {
    if (x == ref) return 0;
    if (ref == 0)
        return x > ref ? std::numeric_limits<double>::infinity()
                       : -std::numeric_limits<double>::infinity();
    return (x - ref) / std::abs(ref);
}

/// eps = kRelativeEpsilonFraction * mean |B| over all pixels and channels; the smallest
/// positive double for an all-black B, so that the ratio stays finite and 0/0 cannot occur.
double relativeEpsilon(const Image& b) {
    double sum = 0;
    for (const RGB& p : b.pixels) sum += std::abs(p.r) + std::abs(p.g) + std::abs(p.b);
    const double mean = b.pixels.empty() ? 0 : sum / (3.0 * b.pixels.size());
    return std::max(kRelativeEpsilonFraction * mean, std::numeric_limits<double>::min());
}

double pixelRelativeError(float a, float b, double eps) {
    return std::abs(double(a) - b) / (std::abs(double(b)) + eps);
}

}  // namespace

std::vector<BlockError> blockErrors(const Image& a, const Image& b) {
    checkSameSize(a, b);
    constexpr int n = kCompareBlockSize;
    std::vector<BlockError> blocks;
    for (int y0 = 0; y0 + n <= a.height; y0 += n) {
        for (int x0 = 0; x0 + n <= a.width; x0 += n) {
            double sumA = 0, sumB = 0;
            for (int y = y0; y < y0 + n; ++y) {
                for (int x = x0; x < x0 + n; ++x) {
                    sumA += a.at(x, y).sum();
                    sumB += b.at(x, y).sum();
                }
            }
            BlockError e;
            e.x = x0;
            e.y = y0;
            e.meanA = sumA / (3.0 * n * n);
            e.meanB = sumB / (3.0 * n * n);
            e.relative = std::abs(relativeDifference(e.meanA, e.meanB));
            blocks.push_back(e);
        }
    }
    return blocks;
}

ImageComparison compareImages(const Image& a, const Image& b, double clampMax) {
    checkSameSize(a, b);
    ImageComparison c;
    c.clampMax = clampMax;
    c.width = a.width;
    c.height = a.height;
    c.epsilon = relativeEpsilon(b);

    // Sums per channel in double: a 4k image has 10^7 values, beyond float's 24-bit mantissa.
    std::array<double, 3> squared{}, sumA{}, sumB{}, sumRelative{};
    double clampedSquared = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        double pixelRelative = 0;
        for (int ch = 0; ch < 3; ++ch) {
            const double va = a.pixels[i][ch], vb = b.pixels[i][ch];
            squared[ch] += (va - vb) * (va - vb);
            // NaN clamps to 0 (std::clamp would keep it).
            const double ca = va > 0 ? std::min(va, clampMax) : 0.0;
            const double cb = vb > 0 ? std::min(vb, clampMax) : 0.0;
            clampedSquared += (ca - cb) * (ca - cb);
            sumA[ch] += va;
            sumB[ch] += vb;
            const double rel = pixelRelativeError(a.pixels[i][ch], b.pixels[i][ch], c.epsilon);
            sumRelative[ch] += rel;
            pixelRelative += rel / 3;
        }
        c.maxPixelRelativeError = std::max(c.maxPixelRelativeError, pixelRelative);
    }

    const double count = std::max<double>(1.0, a.pixels.size());
    double squaredTotal = 0;
    for (int ch = 0; ch < 3; ++ch) {
        c.rmsePerChannel[ch] = std::sqrt(squared[ch] / count);
        squaredTotal += squared[ch];
        c.meanA[ch] = sumA[ch] / count;
        c.meanB[ch] = sumB[ch] / count;
        c.meanRelativeError[ch] = relativeDifference(c.meanA[ch], c.meanB[ch]);
        c.meanAbsRelativeError[ch] = sumRelative[ch] / count;
    }
    c.rmse = std::sqrt(squaredTotal / (3 * count));
    c.clampedRmse = std::sqrt(clampedSquared / (3 * count));

    const std::vector<BlockError> blocks = blockErrors(a, b);
    c.blocks = static_cast<int>(blocks.size());
    for (const BlockError& e : blocks)
        if (!c.worstBlock || e.relative > c.worstBlock->relative) c.worstBlock = e;
    return c;
}

Image relativeErrorImage(const Image& a, const Image& b) {
    checkSameSize(a, b);
    const double eps = relativeEpsilon(b);
    Image error(a.width, a.height);
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        double rel = 0;
        for (int ch = 0; ch < 3; ++ch)
            rel += pixelRelativeError(a.pixels[i][ch], b.pixels[i][ch], eps) / 3;
        error.pixels[i] = RGB(static_cast<float>(rel));
    }
    return error;
}

Image falseColour(const Image& error, double maxValue) {
    // Viridis (matplotlib) at t = 0, 1/8, ..., 1 as 8-bit sRGB codes; interpolated linearly
    // between codes, then decoded to linear light so that a .png shows these very codes.
    static constexpr unsigned char kViridis[9][3] = {
        {68, 1, 84},    {71, 45, 123}, {59, 82, 139},  {44, 114, 142}, {33, 145, 140},
        {39, 173, 129}, {92, 200, 99}, {170, 220, 50}, {253, 231, 37}};
    auto srgbToLinear = [](double v) {
        return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
    };
    Image out(error.width, error.height);
    for (size_t i = 0; i < error.pixels.size(); ++i) {
        const double v = error.pixels[i].r;
        double t = maxValue > 0 ? v / maxValue : (v <= 0 ? 0.0 : 1.0);
        // NaN (also inf / inf) lands on the top of the ramp, like an overflow.
        t = std::isnan(t) ? 1.0 : std::clamp(t, 0.0, 1.0);
        const double pos = t * 8;
        const int lo = std::min(7, static_cast<int>(pos));
        const double f = pos - lo;
        RGB colour;
        for (int ch = 0; ch < 3; ++ch) {
            const double code = kViridis[lo][ch] + f * (kViridis[lo + 1][ch] - kViridis[lo][ch]);
            colour[ch] = static_cast<float>(srgbToLinear(code / 255.0));
        }
        out.pixels[i] = colour;
    }
    return out;
}

}  // namespace pm
