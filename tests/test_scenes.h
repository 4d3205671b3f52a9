// Loading the shipped scenes/ files in tests, so the tests render what users can render.
#pragma once

#include <string>

#include "core/image.h"
#include "io/scene_json.h"
#include "scene/scene_description.h"

namespace pm::test {

/// A room of 4 × 4 × 3 with a window of 2 × 1.5 in its far wall, on a large ground, under a
/// uniform sky; the camera inside looks at the floor and the window
/// (tests/emission_guide_test.cpp, sppm_test.cpp: guided emission).
inline constexpr const char* kWindowRoom = R"({
  "camera": {"position": [2, 0.5, 1.5], "look_at": [2, 3, 0.3], "up": [0, 0, 1], "fov": 70,
             "width": 32, "height": 24},
  "render": {"photons": 200000, "caustic_photons": 0, "k": 50, "max_radius": 0.2},
  "materials": {"grey": {"diffuse": [0.5, 0.5, 0.5]}},
  "shapes": [
    {"type": "quad", "corner": [-4, -4, -0.01], "edge1": [12, 0, 0], "edge2": [0, 12, 0], "material": "grey"},
    {"type": "quad", "corner": [0, 0, 0], "edge1": [4, 0, 0], "edge2": [0, 4, 0], "material": "grey"},
    {"type": "quad", "corner": [0, 0, 3], "edge1": [4, 0, 0], "edge2": [0, 4, 0], "material": "grey"},
    {"type": "quad", "corner": [0, 0, 0], "edge1": [0, 4, 0], "edge2": [0, 0, 3], "material": "grey"},
    {"type": "quad", "corner": [4, 0, 0], "edge1": [0, 4, 0], "edge2": [0, 0, 3], "material": "grey"},
    {"type": "quad", "corner": [0, 0, 0], "edge1": [4, 0, 0], "edge2": [0, 0, 3], "material": "grey"},
    {"type": "quad", "corner": [0, 4, 0], "edge1": [4, 0, 0], "edge2": [0, 0, 0.75], "material": "grey"},
    {"type": "quad", "corner": [0, 4, 2.25], "edge1": [4, 0, 0], "edge2": [0, 0, 0.75], "material": "grey"},
    {"type": "quad", "corner": [0, 4, 0.75], "edge1": [1, 0, 0], "edge2": [0, 0, 1.5], "material": "grey"},
    {"type": "quad", "corner": [3, 4, 0.75], "edge1": [1, 0, 0], "edge2": [0, 0, 1.5], "material": "grey"}
  ],
  "lights": [{"type": "environment", "radiance": [1, 1, 1]}]
})";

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
