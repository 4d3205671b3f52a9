// Maps between the unit square and the sphere of directions, for environment images.
// Equal-area octahedral (Clarberg 2008, "Fast equal-area mapping of the (hemi)sphere using
// SIMD"; pbrt-v4's EqualAreaSquareToSphere): the square's centre is +z, its four corners −z, and
// equal areas of the square are equal solid angles (4π / N per texel of an N-texel image).
// Equirectangular (latitude-longitude): v = θ / π from +y (the top row) to −y, u turning about
// +y so that u = 0.5 looks along −z and u = 0.75 along +x: the panorama as seen from inside,
// looking along −z with +y up (right-handed, +x on the right).
#pragma once

#include "core/vec2.h"
#include "core/vec3.h"

namespace pm {

/// p ∈ [0, 1]² to a unit direction.
Vec3 equalAreaSquareToSphere(Vec2 p);
/// The inverse: a unit direction to [0, 1]².
Vec2 equalAreaSphereToSquare(Vec3 d);

/// p ∈ [0, 1]² to a unit direction (dω = 2π² sin θ du dv).
Vec3 equirectangularToSphere(Vec2 p);
/// The inverse: a unit direction to [0, 1]².
Vec2 sphereToEquirectangular(Vec3 d);

}  // namespace pm
