// A linear RGB image as the camera's film sees it: row-major, top row first.
#pragma once

#include <cassert>
#include <cstddef>
#include <vector>

#include "core/rgb.h"

namespace pm {

struct Image {
    int width = 0;
    int height = 0;
    /// width * height linear values (radiance, W sr^-1 m^-2 per channel); pixel (0, 0) is the
    /// top-left corner, so row y starts at index y * width.
    std::vector<RGB> pixels;

    Image() = default;
    Image(int w, int h) : width(w), height(h), pixels(static_cast<size_t>(w) * h) {}

    RGB& at(int x, int y) {
        assert(x >= 0 && x < width && y >= 0 && y < height);
        return pixels[static_cast<size_t>(y) * width + x];
    }
    const RGB& at(int x, int y) const {
        assert(x >= 0 && x < width && y >= 0 && y < height);
        return pixels[static_cast<size_t>(y) * width + x];
    }
};

}  // namespace pm
