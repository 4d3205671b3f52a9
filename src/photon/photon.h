// The stored photon record: where it landed, where it came from, and what it carries.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/rgb.h"
#include "core/vec3.h"

namespace pm {

/// A unit vector in 4 bytes: the octahedral encoding (Cigolle et al. 2014), two 16-bit snorms.
/// Error below 0.01°, enough for a BRDF lobe of exponent 10⁴.
class OctahedralVector {
  public:
    OctahedralVector() = default;
    /// `d` need not be normalised; the zero vector encodes +z.
    explicit OctahedralVector(Vec3 d) {
        float l1 = std::abs(d.x) + std::abs(d.y) + std::abs(d.z);
        float x = l1 > 0 ? d.x / l1 : 0.0f, y = l1 > 0 ? d.y / l1 : 0.0f;
        if (l1 > 0 && d.z < 0) {
            float fx = x;
            x = (1.0f - std::abs(y)) * signNotZero(fx);
            y = (1.0f - std::abs(fx)) * signNotZero(y);
        }
        u_ = encodeSnorm(x);
        v_ = encodeSnorm(y);
    }
    /// The direction on the octahedron |x|+|y|+|z| = 1: the unit vector up to its length.
    Vec3 unnormalised() const {
        float x = decodeSnorm(u_), y = decodeSnorm(v_);
        float z = 1.0f - std::abs(x) - std::abs(y);
        if (z < 0) {
            float fx = x;
            x = (1.0f - std::abs(y)) * signNotZero(fx);
            y = (1.0f - std::abs(fx)) * signNotZero(y);
        }
        return {x, y, z};
    }
    Vec3 unit() const { return normalize(unnormalised()); }

  private:
    static float signNotZero(float v) { return v < 0 ? -1.0f : 1.0f; }
    static uint16_t encodeSnorm(float v) {
        float c = std::fmin(std::fmax(v, -1.0f), 1.0f);
        return static_cast<uint16_t>(static_cast<int16_t>(std::lround(c * 32767.0f)));
    }
    static float decodeSnorm(uint16_t u) {
        return static_cast<float>(static_cast<int16_t>(u)) * (1.0f / 32767.0f);
    }

    uint16_t u_ = 0, v_ = 0;
};

/// One photon as stored in a PhotonMap: 32 bytes (two per cache line). Jensen's three fields,
/// with the power kept as three exact floats instead of RGBE, and the surface normal beside them
/// so that an estimate can refuse photons of another surface (no light leaks at corners):
///   position  3 x float   12 B
///   power     3 x float   12 B  (W per channel)
///   direction 2 x uint16   4 B  (octahedral)
///   normal    2 x uint16   4 B  (octahedral; the side the photon arrived on)
/// The kd-tree keeps its split planes in a separate node array, so no per-photon flag is needed.
struct Photon {
    Vec3 position;  ///< world-space point on the surface where the photon was stored
    RGB power;      ///< flux Delta Phi_p carried by the photon, W per channel

    Photon() = default;
    /// `directionToSource` points from the surface toward where the photon came from (the
    /// opposite of its travel direction), like w_i; `surfaceNormal` is the shading normal there.
    /// Neither need be normalised.
    Photon(Vec3 position_, Vec3 directionToSource, RGB power_, Vec3 surfaceNormal)
        : position(position_),
          power(power_),
          direction_(directionToSource),
          normal_(surfaceNormal) {}

    /// Unit vector from the surface back toward where the photon came from (w_p in eq. 6).
    Vec3 direction() const { return direction_.unit(); }
    /// dot(direction(), n) > 0 without the normalisation: the photon arrived on n's side.
    bool arrivedFromSideOf(Vec3 n) const { return dot(direction_.unnormalised(), n) > 0; }
    /// Unit normal of the surface the photon was stored on.
    Vec3 normal() const { return normal_.unit(); }
    /// dot(normal(), n) >= minCosine for a unit n, without the square root and division of
    /// normal(): the estimate asks this of every candidate photon.
    bool normalWithin(Vec3 n, float minCosine) const {
        const Vec3 v = normal_.unnormalised();
        const float d = dot(v, n), c2 = minCosine * minCosine * lengthSquared(v);
        return minCosine >= 0 ? d >= 0 && d * d >= c2 : d >= 0 || d * d <= c2;
    }

  private:
    OctahedralVector direction_;
    OctahedralVector normal_;
};

static_assert(sizeof(Photon) == 32, "Photon is 32 bytes: two per cache line");

}  // namespace pm
