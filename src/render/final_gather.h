// Final gathering (Jensen): the indirect diffuse light at a point, from rays that look up the
// global photon map (or the precomputed irradiance, Christensen 1999) where they land.
#pragma once

#include "core/ray.h"
#include "core/rgb.h"
#include "core/rng.h"
#include "core/vec3.h"
#include "photon/irradiance_map.h"
#include "photon/radiance_estimate.h"

namespace pm {

class Scene;
class ShadingPoint;

class FinalGather {
  public:
    /// `irradiance` may be empty: gather rays then estimate from the global map itself.
    /// `importance`: rays follow the directions the nearby photons came from (GatherGuide).
    /// `volume`: the volume photon map for rays that collide in a medium (may be null).
    /// `bounces`: diffuse or glossy vertices a gather ray path-traces (direct light, the
    /// caustic map, one continuation ray) before it looks the global map up; 0 is Jensen's
    /// final gather, which looks it up at the first.
    FinalGather(const Scene& scene, const PhotonMap& global, const PhotonMap& caustic,
                const IrradianceMap& irradiance, const EstimateOptions& options,
                const EstimateOptions& causticOptions, int maxDepth, bool importance, int bounces,
                const PhotonMap* volume = nullptr);

    /// Indirect light reflected toward sp.wo by the diffuse lobes of sp's BSDF, from `rays`
    /// stratified rays sampled from those lobes, each weighted f |cos θ| / pdf. A lone
    /// Lambertian lobe R is R times the mean incident radiance over the hemisphere weighted by
    /// cos θ / π: its rays are cosine-distributed, or importance-sampled from the photons and
    /// weighted back to that mean. `events`: the scattering events of the camera path up to
    /// sp's included; the gathered paths keep within max_depth events in all.
    RGB gather(const ShadingPoint& sp, int events, int rays, Rng& rng,
               EstimateScratch& scratch) const;

    /// Radiance leaving the first diffuse or glossy surface along `ray` toward its origin,
    /// following mirrors and glass (one branch chosen by Russian roulette), or scattered toward
    /// it at a collision in a medium (`medium`: the ray's at its origin), attenuated by the
    /// media on the way. Light sources seen directly count nothing: direct light and caustics
    /// are computed apart. The surface's light is the global map's estimate, or, for the
    /// first `bounces` surfaces, path traced. `events`: scattering events on the path before
    /// the ray's next one (the camera path's, up to the ray's origin); with the photons' own,
    /// no path has more than max_depth.
    RGB radiance(const Ray& ray, int medium, int events, Rng& rng, EstimateScratch& scratch) const {
        return radiance(ray, medium, events, bounces_, rng, scratch);
    }

  private:
    RGB radiance(Ray ray, int medium, int events, int bounces, Rng& rng,
                 EstimateScratch& scratch) const;
    /// Light leaving sp by a path-traced vertex, the path's `events`-th event: direct light
    /// (MIS), the caustic map, and one continuation ray whose radiance() has `bounces`
    /// path-traced vertices left.
    RGB pathVertex(const ShadingPoint& sp, int events, int bounces, Rng& rng,
                   EstimateScratch& scratch) const;
    /// The mean incident radiance over the hemisphere weighted by cos θ / π, by rays
    /// importance-sampled from the photons and weighted back (see gather()).
    RGB gatherGuided(const ShadingPoint& sp, int events, int rays, Rng& rng,
                     EstimateScratch& scratch) const;

    const Scene& scene_;
    const PhotonMap& global_;
    const PhotonMap& caustic_;
    const IrradianceMap& irradiance_;
    const PhotonMap* volume_;
    EstimateOptions options_;
    EstimateOptions causticOptions_;
    int maxDepth_;
    bool importance_;
    int bounces_;
};

}  // namespace pm
