// The stored photon record: where it landed, where it came from, and what it carries.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/rgb.h"
#include "core/vec3.h"

namespace pm {

/// One photon as stored in a PhotonMap: 28 bytes, like Jensen's layout, but with the power kept
/// as three exact floats instead of RGBE:
///   position  3 x float   12 B
///   power     3 x float   12 B  (W per channel)
///   direction 2 x uint16   4 B  (octahedral encoding, Cigolle et al. 2014)
/// The kd-tree keeps its split planes in a separate node array, so no per-photon flag is needed.
struct Photon {
    Vec3 position;  ///< world-space point on the surface where the photon was stored
    RGB power;      ///< flux Delta Phi_p carried by the photon, W per channel

    Photon() = default;
    /// `directionToSource` need not be normalised; it points from the surface toward where the
    /// photon came from (the opposite of its travel direction), like w_i.
    Photon(Vec3 position_, Vec3 directionToSource, RGB power_)
        : position(position_), power(power_) {
        encodeDirection(directionToSource);
    }

    /// Unit vector from the surface back toward where the photon came from (w_p in eq. 6).
    Vec3 direction() const { return normalize(octahedralDirection()); }
    /// dot(direction(), n) > 0 without the normalisation: the photon arrived on n's side.
    bool arrivedFromSideOf(Vec3 n) const { return dot(octahedralDirection(), n) > 0; }

  private:
    /// The direction on the octahedron |x|+|y|+|z| = 1: direction() up to its length.
    Vec3 octahedralDirection() const {
        float x = decodeSnorm(dirU_), y = decodeSnorm(dirV_);
        float z = 1.0f - std::abs(x) - std::abs(y);
        if (z < 0) {
            float fx = x;
            x = (1.0f - std::abs(y)) * signNotZero(fx);
            y = (1.0f - std::abs(fx)) * signNotZero(y);
        }
        return {x, y, z};
    }
    static float signNotZero(float v) { return v < 0 ? -1.0f : 1.0f; }
    static uint16_t encodeSnorm(float v) {
        float c = std::fmin(std::fmax(v, -1.0f), 1.0f);
        return static_cast<uint16_t>(static_cast<int16_t>(std::lround(c * 32767.0f)));
    }
    static float decodeSnorm(uint16_t u) {
        return static_cast<float>(static_cast<int16_t>(u)) * (1.0f / 32767.0f);
    }
    /// Projects the unit sphere onto the octahedron |x|+|y|+|z| = 1 and unfolds its lower half
    /// over the corners of the [-1, 1]^2 square.
    void encodeDirection(Vec3 d) {
        float l1 = std::abs(d.x) + std::abs(d.y) + std::abs(d.z);
        float x = l1 > 0 ? d.x / l1 : 0.0f, y = l1 > 0 ? d.y / l1 : 0.0f;
        if (l1 > 0 && d.z < 0) {
            float fx = x;
            x = (1.0f - std::abs(y)) * signNotZero(fx);
            y = (1.0f - std::abs(fx)) * signNotZero(y);
        }
        dirU_ = encodeSnorm(x);
        dirV_ = encodeSnorm(y);
    }

    uint16_t dirU_ = 0, dirV_ = 0;
};

static_assert(sizeof(Photon) == 28, "Photon must stay at Jensen's 28 bytes");

}  // namespace pm
