// The reference integrator: an unbiased path tracer on the photon mapper's scenes, materials and
// lights, with next-event estimation, multiple importance sampling for area lights and Russian
// roulette. It needs no photon maps; it is the oracle the photon mapper is measured against.
#pragma once

#include <optional>

#include "core/ray.h"
#include "core/rgb.h"
#include "core/rng.h"
#include "medium/medium.h"
#include "scene/render_settings.h"

namespace pm {

class Scene;
class ShadingPoint;

/// How direct light from area lights is estimated at diffuse hits. Delta lights (point, spot,
/// directional) can only be reached by light sampling, whatever the choice.
enum class DirectLighting {
    Mis,            ///< light and cosine sampling, combined by the power heuristic (default)
    LightSampling,  ///< one shadow ray per light; emitters hit after a diffuse bounce count 0
    BsdfSampling,   ///< no shadow rays to area lights; emitters found by cosine sampling count
};

class PathIntegrator {
  public:
    PathIntegrator(const Scene& scene, const RenderSettings& settings,
                   DirectLighting direct = DirectLighting::Mis);

    /// Radiance arriving along a camera ray, one path (NaN or infinite samples are the camera
    /// pass's to drop and count: render/renderer.h).
    RGB Li(const Ray& ray, Rng& rng) const;

  private:
    /// Next-event estimation at a diffuse or glossy hit: one shadow-ray sample per light,
    /// f_r cos θ L / p (f_r = d/π + glossy),
    /// area lights weighted by the power heuristic under DirectLighting::Mis.
    RGB directLight(const ShadingPoint& sp, Rng& rng) const;
    /// At a real collision e in medium `medium`, seen from wo: adds the medium's emission and
    /// its direct light to L, turns beta into the scattered throughput, and samples the phase
    /// function; nothing if the collision absorbs everything.
    std::optional<PhaseSample> scatterInMedium(const MediumEvent& e, Vec3 wo, int medium,
                                               const SpectralMis& mis, Rng& rng, RGB& beta,
                                               RGB& L) const;

    const Scene& scene_;
    int maxDepth_;
    DirectLighting direct_;
};

}  // namespace pm
