// `photonmap compare` output: the ImageComparison as text for people and as JSON for scripts.
// Both formats are described in docs/compare.md.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/image_compare.h"

namespace pm {

/// The numbers as one JSON object; relative errors as fractions (0.01 = 1%), per-channel values
/// as [r, g, b]. An infinite relative error (black reference) is written as null.
nlohmann::json comparisonToJson(const ImageComparison& c, const std::string& pathA,
                                const std::string& pathB);

/// The numbers as lines of text, relative errors in percent, one metric per line.
std::string comparisonText(const ImageComparison& c, const std::string& pathA,
                           const std::string& pathB);

}  // namespace pm
