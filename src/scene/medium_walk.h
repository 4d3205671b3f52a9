// A ray's way through participating media to what it meets next: a surface, a real collision in
// a medium (delta tracking), or nothing. The one loop over medium boundaries that the path
// tracer, the photon walk and the photon mapper's camera pass share.
#pragma once

#include "core/ray.h"
#include "core/rgb.h"
#include "core/rng.h"
#include "medium/medium.h"
#include "scene/scene.h"

namespace pm {

struct MediumStep {
    enum class Kind {
        Escaped,   ///< nothing along the ray (an environment light may be seen)
        Absorbed,  ///< the weight fell to 0 in a medium that only attenuates
        Surface,   ///< `hit` is a surface (material >= 0)
        Medium,    ///< `event` is a real collision in the medium `medium` ends in
    } kind;
    SurfaceHit hit;
    MediumEvent event;
};

/// nextEvent in a scene with media, into `step` (default-constructed).
void nextEventInMedia(const Scene& scene, const Ray& ray, int& medium, Rng& rng, SpectralMis& mis,
                      RGB& beta, MediumStep& step);

/// Follows `ray` (d unit), which starts in `medium`, across medium boundaries (material "none";
/// `medium` becomes the one on their far side) to the first surface or real collision. In a
/// medium that scatters or emits, collisions are sampled by Medium::sampleCollision with
/// mis.hero, whose ratios multiply both beta and mis.r; a medium that does neither multiplies
/// beta by its transmittance instead (exact when homogeneous: a slab of ink costs no noise).
/// Without media, Scene::intersect alone. hit.t is measured from the last boundary crossed:
/// use hit.p. (Inline: without media a step is one intersection, at every bounce of every path.)
inline MediumStep nextEvent(const Scene& scene, const Ray& ray, int& medium, Rng& rng,
                            SpectralMis& mis, RGB& beta) {
    // One named object on every path: built in the caller's slot (NRVO), the hit not copied.
    MediumStep step;
    if (scene.hasMedia())
        nextEventInMedia(scene, ray, medium, rng, mis, beta, step);
    else
        step.kind =
            scene.intersect(ray, step.hit) ? MediumStep::Kind::Surface : MediumStep::Kind::Escaped;
    return step;
}

/// How walkMedia ended.
enum class WalkEnd {
    Escaped,  ///< nothing more along the ray
    Surface,  ///< `hit` is a surface (material >= 0)
    Stopped,  ///< the callback stopped the walk
    Lost,     ///< too many boundary crossings (degenerate geometry)
};

/// Boundary crossings after which a walk gives up (as Scene::intersect with media).
constexpr int kMaxMediumCrossings = 256;

/// Follows `ray` (d unit) from `medium` across medium boundaries (material "none") to the first
/// surface: f(const Ray& unit, float end, int medium) for each stretch inside a medium, the
/// stretch being unit.o + t unit.d for t in [0, end) (end infinite past the last surface);
/// f returns false to stop the walk there. `medium` ends as the medium of the stretch last
/// entered and `hit` as the last intersection found.
template <typename F>
WalkEnd walkMedia(const Scene& scene, const Ray& ray, int& medium, SurfaceHit& hit, F&& f) {
    Ray r = ray;
    for (int crossing = 0; crossing < kMaxMediumCrossings; ++crossing) {
        const bool found = scene.intersect(r, hit, Hits::SurfacesAndBoundaries);
        const float end = found ? hit.t : r.tfar;
        if (medium >= 0 && !f(Ray{r.o, r.d, 0.0f}, end, medium)) return WalkEnd::Stopped;
        if (!found) return WalkEnd::Escaped;
        if (hit.material >= 0) return WalkEnd::Surface;
        // A boundary: into the medium on its far side, on from just past it.
        medium = hit.media.toward(r.d, hit.ng, medium);
        const float tfar = r.tfar - hit.t;
        r = spawnRay(hit.p, hit.ng, r.d, scene.epsilon());
        r.tfar = tfar;
    }
    return WalkEnd::Lost;
}

/// A fresh SpectralMis with a hero drawn from rng in a scene with media (none drawn without:
/// scenes without media keep their random sequences).
SpectralMis startPath(const Scene& scene, Rng& rng);

}  // namespace pm
