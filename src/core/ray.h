// A ray segment o + t d, t in [tnear, tfar].
#pragma once

#include <limits>

#include "core/vec3.h"

namespace pm {

struct Ray {
    Vec3 o;
    Vec3 d;
    float tnear = 0.0f;
    float tfar = std::numeric_limits<float>::infinity();
};

}  // namespace pm
