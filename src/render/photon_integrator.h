// The camera pass of the photon mapper: radiance along camera rays from the two photon maps.
#pragma once

#include "core/ray.h"
#include "core/rgb.h"
#include "core/rng.h"
#include "medium/medium.h"
#include "photon/photon_map.h"
#include "photon/radiance_estimate.h"
#include "photon/volume_beam.h"
#include "render/final_gather.h"
#include "scene/render_settings.h"

namespace pm {

class Scene;
class ShadingPoint;

/// The global map's estimate as the settings ask for it: k photons within max_radius.
EstimateOptions globalEstimateOptions(const RenderSettings& settings);
/// The caustic map's estimate: its own k and radius, and its filter.
EstimateOptions causticEstimateOptions(const RenderSettings& settings);

class PhotonIntegrator {
  public:
    /// The maps must be built and outlive the integrator. `volume`: the volume photon map
    /// (scattering events in media), or null; under VolumeEstimate::Beam the integrator
    /// indexes its photons as spheres for the beam radiance estimate.
    PhotonIntegrator(const Scene& scene, const PhotonMap& global, const PhotonMap& caustic,
                     const IrradianceMap& irradiance, const RenderSettings& settings,
                     const PhotonMap* volume = nullptr);

    /// Radiance arriving along a camera ray. `scratch` is the calling thread's own.
    RGB Li(const Ray& ray, Rng& rng, EstimateScratch& scratch) const;

  private:
    /// `emission`: count light sources hit (false after a glossy bounce: the direct term has
    /// them).
    /// `medium`: the one the ray starts in.
    RGB trace(const Ray& ray, int medium, int depth, bool emission, Rng& rng,
              EstimateScratch& scratch) const;
    /// trace() but for the beam radiance estimate along the ray: the next surface's light or
    /// a collision's.
    RGB traceEvent(const Ray& ray, int medium, int depth, bool emission, Rng& rng,
                   EstimateScratch& scratch) const;
    /// Diffuse and glossy reflection at a surface: the global map alone (mode photons), or direct
    /// light + caustic map + final gathering (diffuse) + traced glossy rays (mode full).
    RGB reflected(const ShadingPoint& sp, int depth, Rng& rng, EstimateScratch& scratch) const;
    /// Indirect light reflected by the glossy lobe, from one ray sampled from it.
    RGB glossyIndirect(const ShadingPoint& sp, int depth, Rng& rng, EstimateScratch& scratch) const;

    const Scene& scene_;
    const PhotonMap& global_;
    const PhotonMap& caustic_;
    const PhotonMap* volume_;
    RenderSettings settings_;
    EstimateOptions globalOptions_;
    EstimateOptions causticOptions_;
    EstimateOptions volumeOptions_;  ///< k and max_radius of the global map
    VolumeBeamMap beams_;            ///< empty unless the beam estimate is on
    FinalGather gather_;
};

}  // namespace pm
