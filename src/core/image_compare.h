// Error metrics between an image A and a reference B of the same size: what `photonmap compare`
// prints and what the accuracy tests and docs/accuracy.md quote (docs/compare.md).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "core/image.h"

namespace pm {

/// Side of the square blocks of the block error, in pixels.
constexpr int kCompareBlockSize = 16;

/// The per-pixel relative error |A - B| / (|B| + eps) takes eps = this fraction of B's mean
/// absolute value over all pixels and channels, so that the metric does not depend on the
/// images' scale and black reference pixels do not divide by zero.
constexpr double kRelativeEpsilonFraction = 0.01;

/// One full block of kCompareBlockSize^2 pixels, its means taken over pixels and channels
/// (the channel average (r + g + b) / 3, not luminance).
struct BlockError {
    int x = 0, y = 0;     ///< top-left pixel of the block
    double meanA = 0;     ///< A's channel-average mean over the block
    double meanB = 0;     ///< B's channel-average mean over the block
    double relative = 0;  ///< |meanA - meanB| / |meanB|; 0 if both are 0, +inf if only meanB is
};

/// A compared with B as the reference; per-channel arrays are in the order R, G, B.
struct ImageComparison {
    int width = 0, height = 0;
    /// sqrt(mean (A - B)^2) over all pixels and channels, and per channel.
    double rmse = 0;
    std::array<double, 3> rmsePerChannel{};
    /// The RMSE of the values clamped to [0, clampMax]: what a display shows, so that a few
    /// fireflies do not decide the comparison.
    double clampMax = 1;
    double clampedRmse = 0;
    /// Image means per channel.
    std::array<double, 3> meanA{}, meanB{};
    /// (meanA_c - meanB_c) / |meanB_c|, signed: the relative difference of the image means
    /// (0 if both means are 0, +-inf if only meanB_c is).
    std::array<double, 3> meanRelativeError{};
    /// eps of the per-pixel relative error (see kRelativeEpsilonFraction).
    double epsilon = 0;
    /// mean over pixels of |A_c - B_c| / (|B_c| + eps), per channel.
    std::array<double, 3> meanAbsRelativeError{};
    /// Largest per-pixel relative error, averaged over the three channels (the scale of the
    /// false-colour error image).
    double maxPixelRelativeError = 0;
    /// Number of full blocks: floor(width / 16) * floor(height / 16).
    int blocks = 0;
    /// The block with the largest relative error (the first in row-major order on a tie);
    /// empty when the image has no full block.
    std::optional<BlockError> worstBlock;
};

/// Every metric of A against the reference B, the clamped RMSE with values clamped to
/// [0, clampMax] (> 0). Throws pm::Error if the sizes differ.
ImageComparison compareImages(const Image& a, const Image& b, double clampMax = 1);

/// The errors of every full, non-overlapping block, row by row from the top left, for callers
/// that need to leave some blocks out (e.g. those on a light's edge). Throws pm::Error if the
/// sizes differ.
std::vector<BlockError> blockErrors(const Image& a, const Image& b);

/// Per-pixel relative error of A against B, the channel average of |A_c - B_c| / (|B_c| + eps)
/// with eps = ImageComparison::epsilon, in all three channels. Throws pm::Error if the sizes
/// differ.
Image relativeErrorImage(const Image& a, const Image& b);

/// False colour for an error image: each pixel's first channel mapped from [0, maxValue] onto
/// the viridis ramp (dark violet at 0, blue, green, yellow at maxValue; values above maxValue
/// and NaN are yellow). The result is linear RGB, so writing it as .png shows viridis' sRGB
/// colours. maxValue <= 0 maps every value > 0 to yellow.
Image falseColour(const Image& error, double maxValue);

}  // namespace pm
