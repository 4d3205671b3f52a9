// The whole pipeline, as the CLI, tests and benchmarks run it:
// scene → photon tracing → photon maps → camera pass → image.
#pragma once

#include <atomic>

#include "core/image.h"
#include "core/stats.h"
#include "photon/irradiance_map.h"
#include "photon/photon_map.h"
#include "photon/photon_tracer.h"
#include "render/progress.h"
#include "scene/render_settings.h"

namespace pm {

class Cluster;
class Scene;

struct PhotonMaps {
    PhotonMap global;
    PhotonMap caustic;
    PhotonMap volume;          ///< scattering events in media (Jensen and Christensen 1998)
    IrradianceMap irradiance;  ///< empty unless final gathering uses precomputed irradiance
};

/// Traces the photons of scene.settings() and builds both maps; fills the tracing and map
/// parts of `stats`. With a `cluster`, the ranks share the tracing and every rank builds the
/// same maps (photon/photon_tracer.h).
PhotonMaps buildPhotonMaps(const Scene& scene, Stats& stats, const Cluster* cluster = nullptr);
/// The same with `settings` (a progressive pass's) instead of scene.settings(); with a `plan`,
/// the emission planned at the first call (projection maps, guides) serves every later one.
PhotonMaps buildPhotonMaps(const Scene& scene, const RenderSettings& settings, Stats& stats,
                           const Cluster* cluster = nullptr, EmissionPlan* plan = nullptr);

/// The camera pass over built maps: `spp` jittered samples per pixel, tiles in parallel. The
/// image depends on the seed only, not on the number of threads. With Integrator::Path the
/// path tracer renders and the maps are not read; with Integrator::Light the light tracer
/// traces its own photons instead of a camera pass, and with Integrator::Sppm SPPM runs its
/// passes (render/sppm.h). Camera samples that came out NaN or infinite are dropped and counted
/// in stats.invalidSamples; the light tracer and SPPM fill their own parts of `stats`.
/// With `cancel` set (e.g. by SIGINT), camera tiles not yet started are left black and counted in
/// stats.pixelsSkipped; finished tiles are kept. (The light tracer and SPPM, which have no
/// tiles, do not read it here: SPPM takes its own cancellation, render/sppm.h.)
/// With a `cluster` of several ranks, each rank renders every size-th diagonal of tiles and
/// the image is summed on rank 0 (the other ranks' images are unspecified), SPPM shares each pass's
/// photons (render/sppm.h); the light tracer runs whole on every rank.
Image renderImage(const Scene& scene, const PhotonMaps& maps, Progress::Style progress,
                  Stats& stats, const std::atomic<bool>* cancel = nullptr,
                  const Cluster* cluster = nullptr);
/// The same with `settings` (a progressive pass's) instead of scene.settings().
Image renderImage(const Scene& scene, const RenderSettings& settings, const PhotonMaps& maps,
                  Progress::Style progress, Stats& stats, const std::atomic<bool>* cancel = nullptr,
                  const Cluster* cluster = nullptr);

struct RenderResult {
    Image image;
    Stats stats;
};

/// Everything: photon maps, then the camera pass, with timings and peak memory in the stats.
/// Throws pm::Error before allocating anything when the render's estimated memory exceeds
/// settings.maxMemoryBytes or the machine's available memory (render/memory_estimate.h).
/// With a `cluster`, every rank calls it; rank 0 alone shows progress and gets the image, and
/// the stats' counts are the whole cluster's (its timings rank 0's).
RenderResult render(const Scene& scene, Progress::Style progress,
                    const std::atomic<bool>* cancel = nullptr, const Cluster* cluster = nullptr);

}  // namespace pm
