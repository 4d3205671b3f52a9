// The stored photon record: where it landed, where it came from, and what it carries.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/rgb.h"
#include "core/vec3.h"

namespace pm {

/// Octahedral encoding of a unit vector (Cigolle et al. 2014) into two snorms of `Bits` bits.
template <int Bits>
struct Octahedral {
    static constexpr float kScale = static_cast<float>((1 << (Bits - 1)) - 1);

    /// `d` need not be normalised; the zero vector encodes +z. Returns the two snorms as
    /// two's-complement integers.
    static void encode(Vec3 d, int32_t& u, int32_t& v) {
        float l1 = std::abs(d.x) + std::abs(d.y) + std::abs(d.z);
        float x = l1 > 0 ? d.x / l1 : 0.0f, y = l1 > 0 ? d.y / l1 : 0.0f;
        if (l1 > 0 && d.z < 0) {
            float fx = x;
            x = (1.0f - std::abs(y)) * signNotZero(fx);
            y = (1.0f - std::abs(fx)) * signNotZero(y);
        }
        u = snorm(x);
        v = snorm(y);
    }
    /// The direction on the octahedron |x|+|y|+|z| = 1: the unit vector up to its length.
    static Vec3 decode(int32_t u, int32_t v) {
        float x = static_cast<float>(u) / kScale, y = static_cast<float>(v) / kScale;
        float z = 1.0f - std::abs(x) - std::abs(y);
        if (z < 0) {
            float fx = x;
            x = (1.0f - std::abs(y)) * signNotZero(fx);
            y = (1.0f - std::abs(fx)) * signNotZero(y);
        }
        return {x, y, z};
    }

  private:
    static float signNotZero(float v) { return v < 0 ? -1.0f : 1.0f; }
    static int32_t snorm(float v) {
        // std::lround(std::fmin(std::fmax(v, −1), 1) · kScale), inline (a photon stores four of
        // these): NaN goes to −1 as fmax sends it; in double, s ± ½ is exact, so truncating it
        // rounds half away from zero as lround does.
        const float c = v > -1.0f ? (v < 1.0f ? v : 1.0f) : -1.0f;
        const double s = c * kScale;
        return static_cast<int32_t>(s < 0 ? s - 0.5 : s + 0.5);
    }
};

/// A unit vector in 4 bytes: two 16-bit snorms, error below 0.01°, enough for a BRDF lobe of
/// exponent 10⁴.
class OctahedralVector {
  public:
    OctahedralVector() = default;
    /// `d` need not be normalised; the zero vector encodes +z.
    explicit OctahedralVector(Vec3 d) {
        int32_t u, v;
        Octahedral<16>::encode(d, u, v);
        u_ = static_cast<int16_t>(u);
        v_ = static_cast<int16_t>(v);
    }
    /// The direction on the octahedron |x|+|y|+|z| = 1: the unit vector up to its length.
    Vec3 unnormalised() const { return Octahedral<16>::decode(u_, v_); }
    Vec3 unit() const { return normalize(unnormalised()); }

  private:
    int16_t u_ = 0, v_ = 0;
};

/// A unit normal in 12-bit snorms (error below 0.2°: the estimates only compare normals against
/// cosines of 25° and 60°) beside the 8-bit count of scattering events on a photon's path.
class NormalAndDepth {
  public:
    NormalAndDepth() = default;
    /// `depth` saturates at 255 (a path that long has long met any max_depth it is held to).
    NormalAndDepth(Vec3 n, int depth) {
        int32_t u, v;
        Octahedral<12>::encode(n, u, v);
        bits_ = (static_cast<uint32_t>(u) & 0xfffu) | (static_cast<uint32_t>(v) & 0xfffu) << 12 |
                static_cast<uint32_t>(std::clamp(depth, 0, 255)) << 24;
    }
    Vec3 unnormalised() const { return Octahedral<12>::decode(field(0), field(12)); }
    Vec3 unit() const { return normalize(unnormalised()); }
    int depth() const { return static_cast<int>(bits_ >> 24); }

  private:
    /// The 12-bit two's-complement field at `shift`, sign-extended.
    int32_t field(int shift) const {
        const auto f = static_cast<int32_t>((bits_ >> shift) & 0xfffu);
        return f >= 0x800 ? f - 0x1000 : f;
    }
    uint32_t bits_ = 0;
};

/// One photon as stored in a PhotonMap: 32 bytes (two per cache line). Jensen's three fields,
/// with the power kept as three exact floats instead of RGBE, the surface normal beside them
/// so that an estimate can refuse photons of another surface (no light leaks at corners), and
/// the scattering events of its path, so that an estimate can keep a path within max_depth:
///   position  3 x float   12 B
///   power     3 x float   12 B  (W per channel)
///   direction 2 x int16    4 B  (octahedral)
///   normal    2 x 12 bits       (octahedral; the side the photon arrived on)
///   depth     8 bits       4 B  (with the normal)
/// The kd-tree keeps its split planes in a separate node array, so no per-photon flag is needed.
struct Photon {
    Vec3 position;  ///< world-space point on the surface where the photon was stored
    RGB power;      ///< flux Delta Phi_p carried by the photon, W per channel

    Photon() = default;
    /// `directionToSource` points from the surface toward where the photon came from (the
    /// opposite of its travel direction), like w_i; `surfaceNormal` is the shading normal there.
    /// Neither need be normalised. `depth`: scattering events on the photon's path, this one
    /// included (1: straight from the light).
    Photon(Vec3 position_, Vec3 directionToSource, RGB power_, Vec3 surfaceNormal, int depth = 1)
        : position(position_),
          power(power_),
          direction_(directionToSource),
          normal_(surfaceNormal, depth) {}

    /// Unit vector from the surface back toward where the photon came from (w_p in eq. 6).
    Vec3 direction() const { return direction_.unit(); }
    /// dot(direction(), n) > 0 without the normalisation: the photon arrived on n's side.
    bool arrivedFromSideOf(Vec3 n) const { return dot(direction_.unnormalised(), n) > 0; }
    /// Unit normal of the surface the photon was stored on.
    Vec3 normal() const { return normal_.unit(); }
    /// Scattering events on the photon's path, the one it was stored at included (at most 255).
    int depth() const { return normal_.depth(); }
    /// dot(normal(), n) >= minCosine for a unit n, without the square root and division of
    /// normal(): the estimate asks this of every candidate photon.
    bool normalWithin(Vec3 n, float minCosine) const {
        const Vec3 v = normal_.unnormalised();
        const float d = dot(v, n), c2 = minCosine * minCosine * lengthSquared(v);
        return minCosine >= 0 ? d >= 0 && d * d >= c2 : d >= 0 || d * d <= c2;
    }

  private:
    OctahedralVector direction_;
    NormalAndDepth normal_;
};

static_assert(sizeof(Photon) == 32, "Photon is 32 bytes: two per cache line");

}  // namespace pm
