// The light tracer: photons shot from the lights exactly as the photon tracer shoots the global
// pass (photon/photon_walk.h), each diffuse or glossy hit connected to the pinhole camera by a
// shadow ray and splatted into the pixel it projects to. Unbiased for the paths L (S|D)* D E,
// which include caustics from delta lights that the path tracer cannot find; the reference for
// caustics.
#pragma once

#include "core/image.h"
#include "core/stats.h"
#include "render/progress.h"
#include "scene/render_settings.h"

namespace pm {

class Scene;

/// Traces scene.settings().photons photons (shared among the lights by power, as the global
/// pass) and returns the image they splat. Not found: emitters seen directly and any path that
/// reaches the camera through a specular bounce (L … S E: glass or a mirror seen from the
/// camera), since a pinhole cannot be hit by a connection through a delta BSDF. Fills the
/// lights' global emission part of `stats`. The image depends on the seed only, not on the
/// number of threads.
Image traceLightImage(const Scene& scene, Progress::Style progress, Stats& stats);
/// The same with `settings` (a progressive pass's seed) instead of scene.settings().
Image traceLightImage(const Scene& scene, const RenderSettings& settings, Progress::Style progress,
                      Stats& stats);

}  // namespace pm
