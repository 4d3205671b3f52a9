// Emissive media as sources of photons. A homogeneous medium with emission Le radiates
// σa Le per unit length into every direction (pbrt-v4's medium emission), so a region of it of
// volume V sends Φ = 4π σa Le V. Photons leave from points drawn uniformly in a box around the
// shapes that hold the medium inside; a point the medium does not fill there is a photon that
// carries nothing (counted among the n_e of Jensen's eq. 1, as a projection map's empty cells
// are), so no volume needs to be known.
#pragma once

#include <string>
#include <vector>

#include "core/bounds.h"
#include "core/rgb.h"
#include "scene/scene_description.h"

namespace pm {

struct EmissiveRegion {
    int medium;   ///< SceneDescription::media index
    Bounds3 box;  ///< around every shape that has the medium inside
    RGB power;    ///< 4π σa Le · volume(box): the box's power, were the medium to fill it
    /// The share of the box the medium fills, on a grid of 8³ points (Scene's constructor):
    /// only the photon budget's split between emitters uses it, the photons' power does not.
    double share = 1;
};

/// The region of each emissive medium (only homogeneous media emit) that is the inside of some
/// shape (a mesh or sphere of the world, not of an instance): the box around those shapes. A
/// medium that emits and is no shape's inside (the camera's, a light's, or only the outside of
/// shapes) may fill unbounded space and has none; what a medium fills beyond the shapes it is
/// the inside of sends no photons either.
std::vector<EmissiveRegion> emissiveRegions(const SceneDescription& desc);

/// A warning for each medium that emits but has no region, naming it: it sends no photons,
/// and its light reaches the camera only along the rays that cross it.
std::vector<std::string> emissionWarnings(const SceneDescription& desc);

}  // namespace pm
