// Loading the shipped scenes/ files in tests, so the tests render what users can render.
#pragma once

#include <string>

#include "core/image.h"
#include "io/scene_json.h"
#include "scene/scene_description.h"

namespace pm::test {

/// Jensen's coefficients of a material (throws std::bad_variant_access, a test failure, for
/// another model).
inline const JensenModel& jensen(const Material& m) { return std::get<JensenModel>(m.model); }
inline JensenModel& jensen(Material& m) { return std::get<JensenModel>(m.model); }

inline SceneDescription shippedScene(const std::string& name) {
    return loadScene(std::string(PM_SOURCE_DIR) + "/scenes/" + name, nullptr);
}

/// Mean of all pixels' channel averages.
inline double imageMean(const Image& image) {
    double sum = 0;
    for (const RGB& p : image.pixels) sum += p.average();
    return sum / static_cast<double>(image.pixels.size());
}

/// Mean of the channel averages of the 16×16 block whose top-left pixel is (bx·16, by·16).
inline double blockMean(const Image& image, int bx, int by) {
    double sum = 0;
    for (int y = by * 16; y < by * 16 + 16; ++y)
        for (int x = bx * 16; x < bx * 16 + 16; ++x) sum += image.at(x, y).average();
    return sum / 256.0;
}

}  // namespace pm::test
