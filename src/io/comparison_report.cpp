#include "io/comparison_report.h"

#include <cstdarg>
#include <cstdio>

namespace pm {

namespace {

nlohmann::json triple(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }

/// Appends printf-style text to out.
[[gnu::format(printf, 2, 3)]] void append(std::string& out, const char* format, ...) {
    char buffer[512];
    va_list args;
    va_start(args, format);
    std::vsnprintf(buffer, sizeof buffer, format, args);
    va_end(args);
    out += buffer;
}

/// "R +1.234%, G -0.5%, B +0%": fractions as percentages, with their sign if signed.
std::string percentages(const std::array<double, 3>& v, bool signed_) {
    std::string s;
    if (signed_)
        append(s, "R %+.4g%%, G %+.4g%%, B %+.4g%%", 100 * v[0], 100 * v[1], 100 * v[2]);
    else
        append(s, "R %.4g%%, G %.4g%%, B %.4g%%", 100 * v[0], 100 * v[1], 100 * v[2]);
    return s;
}

}  // namespace

nlohmann::json comparisonToJson(const ImageComparison& c, const std::string& pathA,
                                const std::string& pathB) {
    nlohmann::json worst = nullptr;
    if (c.worstBlock)
        worst = {{"x", c.worstBlock->x},
                 {"y", c.worstBlock->y},
                 {"mean_a", c.worstBlock->meanA},
                 {"mean_b", c.worstBlock->meanB},
                 {"relative_error", c.worstBlock->relative}};
    return {
        {"a", pathA},
        {"b", pathB},
        {"width", c.width},
        {"height", c.height},
        {"rmse", c.rmse},
        {"rmse_per_channel", triple(c.rmsePerChannel)},
        {"clamped_rmse", c.clampedRmse},
        {"clamp_max", c.clampMax},
        {"mean_a", triple(c.meanA)},
        {"mean_b", triple(c.meanB)},
        {"mean_relative_error", triple(c.meanRelativeError)},
        {"epsilon", c.epsilon},
        {"mean_abs_relative_error", triple(c.meanAbsRelativeError)},
        {"max_pixel_relative_error", c.maxPixelRelativeError},
        {"block_size", kCompareBlockSize},
        {"blocks", c.blocks},
        {"worst_block", std::move(worst)},
    };
}

std::string comparisonText(const ImageComparison& c, const std::string& pathA,
                           const std::string& pathB) {
    std::string s;
    append(s, "A: %s\nB (reference): %s\nsize: %dx%d\n", pathA.c_str(), pathB.c_str(), c.width,
           c.height);
    append(s, "RMSE: %.6g (R %.6g, G %.6g, B %.6g)\n", c.rmse, c.rmsePerChannel[0],
           c.rmsePerChannel[1], c.rmsePerChannel[2]);
    append(s, "clamped RMSE (values clamped to [0, %g]): %.6g\n", c.clampMax, c.clampedRmse);
    append(s, "mean A: R %.6g, G %.6g, B %.6g\n", c.meanA[0], c.meanA[1], c.meanA[2]);
    append(s, "mean B: R %.6g, G %.6g, B %.6g\n", c.meanB[0], c.meanB[1], c.meanB[2]);
    s += "relative error of the means (mean A - mean B) / mean B: " +
         percentages(c.meanRelativeError, true) + "\n";
    append(s, "mean per-pixel relative error |A - B| / (|B| + eps), eps = %g * mean |B| = %.6g: ",
           kRelativeEpsilonFraction, c.epsilon);
    s += percentages(c.meanAbsRelativeError, false) + "\n";
    append(s, "largest per-pixel relative error (channel average): %.6g\n",
           c.maxPixelRelativeError);
    if (c.worstBlock) {
        const BlockError& w = *c.worstBlock;
        append(s,
               "largest %dx%d block error |mean A - mean B| / mean B (channel average): %.4g%% "
               "at x %d..%d, y %d..%d (mean A %.6g, mean B %.6g; %d blocks)\n",
               kCompareBlockSize, kCompareBlockSize, 100 * w.relative, w.x,
               w.x + kCompareBlockSize - 1, w.y, w.y + kCompareBlockSize - 1, w.meanA, w.meanB,
               c.blocks);
    } else {
        append(s, "largest %dx%d block error: none (the image has no full block)\n",
               kCompareBlockSize, kCompareBlockSize);
    }
    return s;
}

}  // namespace pm
