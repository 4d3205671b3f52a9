// Final gathering (Jensen): the indirect diffuse light at a point, from rays that look up the
// global photon map where they land.
#pragma once

#include "core/ray.h"
#include "core/rgb.h"
#include "core/rng.h"
#include "core/vec3.h"
#include "photon/radiance_estimate.h"

namespace pm {

class Scene;

/// The global map's radiance leaving the first diffuse surface along `ray`, following mirrors
/// and glass (one branch chosen by Russian roulette) up to `maxDepth` bounces. Light sources
/// seen directly count nothing: direct light and caustics are computed apart.
RGB gatherRadiance(const Scene& scene, const PhotonMap& global, const EstimateOptions& options,
                   Ray ray, int maxDepth, Rng& rng, EstimateScratch& scratch);

/// Mean incident radiance over the hemisphere around n weighted by cos θ / π, from `rays`
/// stratified cosine-distributed gather rays leaving p (offset along ng). Multiplied by the
/// diffuse albedo d it is the reflected indirect radiance (f = d/π, pdf = cos θ / π).
RGB finalGather(const Scene& scene, const PhotonMap& global, const EstimateOptions& options, Vec3 p,
                Vec3 ng, Vec3 n, int rays, int maxDepth, Rng& rng, EstimateScratch& scratch);

}  // namespace pm
