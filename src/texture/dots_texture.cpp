#include "texture/dots_texture.h"

#include <cmath>

#include "texture/noise.h"

namespace pm {

bool insidePolkaDot(Vec2 st) {
    // The cell whose centre is nearest; noise at its centre decides whether it has a dot,
    // noise elsewhere shifts the dot within it.
    const float sCell = std::floor(st.x + 0.5f), tCell = std::floor(st.y + 0.5f);
    if (!(perlinNoise(sCell + 0.5f, tCell + 0.5f) > 0)) return false;
    constexpr float kRadius = 0.35f, kMaxShift = 0.5f - kRadius;
    const float sCenter = sCell + kMaxShift * perlinNoise(sCell + 1.5f, tCell + 2.8f);
    const float tCenter = tCell + kMaxShift * perlinNoise(sCell + 4.5f, tCell + 9.8f);
    const float ds = st.x - sCenter, dt = st.y - tCenter;
    return ds * ds + dt * dt < kRadius * kRadius;
}

}  // namespace pm
