// Direct light scattered at a point inside a medium (next-event estimation through media), for
// the path tracer and the photon mapper's camera pass.
#pragma once

#include "core/rgb.h"
#include "core/rng.h"
#include "core/vec3.h"
#include "medium/phase_function.h"
#include "photon/photon_map.h"
#include "photon/radiance_estimate.h"
#include "photon/volume_beam.h"
#include "render/path_integrator.h"

namespace pm {

class Scene;
struct MediumEvent;

/// Light arriving at medium point p (in medium `medium`) and scattered toward wo (unit, toward
/// the viewer) by the phase function: per light the scene's light sampler picks, one shadow
/// ray, L T p(wo, wi) / (pdf pmf), T the transmittance of the media on the way. Under
/// DirectLighting::Mis area lights are weighted by the power heuristic against phase sampling,
/// which finds them with pdf p(wo, wi); under BsdfSampling they are left to phase sampling.
/// The caller multiplies by the albedo σs/σt of its collision estimator.
RGB mediumDirectLight(const Scene& scene, Vec3 p, Vec3 wo, int medium,
                      const HenyeyGreenstein& phase, Rng& rng, DirectLighting direct);

/// The phase-function half of mediumDirectLight under DirectLighting::Mis, for a caller that
/// does not follow the scattered ray itself (the photon mapper's camera pass): one direction
/// drawn from the phase function; the area or environment light it finds through the media,
/// L T weighted by the power heuristic against that light's own sampling (p / pdf = 1). Light
/// sampling alone has infinite variance next to an area light (its solid-angle pdf goes as
/// d², a 1/d² weight at distance d from the emitter), which this half takes away.
RGB mediumDirectLightByPhase(const Scene& scene, Vec3 p, Vec3 wo, int medium,
                             const HenyeyGreenstein& phase, Rng& rng);

/// At a real collision e in `medium`, toward wo (unit, toward the viewer): the emitted and
/// in-scattered radiance over σt, (σa Le + σs L_s) / σt, for a collision estimator whose weight
/// is T σt / pdf. L_s is single scattering of direct light (light and phase sampling, MIS) plus
/// the volume photon map's estimate of the rest (`volume` may be null: single scattering only).
/// The photon mapper's camera rays and final-gather rays take this.
RGB mediumInScattered(const Scene& scene, const MediumEvent& e, Vec3 wo, int medium,
                      const PhotonMap* volume, const EstimateOptions& volumeOptions, Rng& rng,
                      EstimateScratch& scratch);

/// The beam radiance estimate (Jarosz, Zwicker and Jensen 2008): the light the media along
/// `ray` (d unit, starting in `medium`) scatter toward its origin, up to its first surface,
/// from the volume photons whose spheres it passes:
///     Σ_i T(t_i) (σs/σt)(x_i) p(−d, ω_i) ΔΦ_i / (π r_i²),
/// T the media's transmittance from the origin to the photon's projection t_i. The volume map
/// holds every real collision but single scattering (density σt times the fluence), so this
/// estimates ∫ T σs L_s dt for the light scattered more than once; single scattering is the
/// caller's (next-event estimation at a collision). Photons of more than maxPhotonDepth
/// scattering events are left out (the camera path's events and theirs within max_depth).
RGB beamRadiance(const Scene& scene, const Ray& ray, int medium, const PhotonMap& volume,
                 const VolumeBeamMap& beams, int maxPhotonDepth, Rng& rng,
                 std::vector<BeamPhoton>& scratch);

}  // namespace pm
