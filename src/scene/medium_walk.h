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

/// Follows `ray` (d unit), which starts in `medium`, across medium boundaries (material "none";
/// `medium` becomes the one on their far side) to the first surface or real collision. In a
/// medium that scatters or emits, collisions are sampled by Medium::sampleCollision with
/// mis.hero, whose ratios multiply both beta and mis.r; a medium that does neither multiplies
/// beta by its transmittance instead (exact when homogeneous: a slab of ink costs no noise).
/// Without media, Scene::intersect alone. hit.t is measured from the last boundary crossed:
/// use hit.p.
MediumStep nextEvent(const Scene& scene, const Ray& ray, int& medium, Rng& rng, SpectralMis& mis,
                     RGB& beta);

/// A fresh SpectralMis with a hero drawn from rng in a scene with media (none drawn without:
/// scenes without media keep their random sequences).
SpectralMis startPath(const Scene& scene, Rng& rng);

}  // namespace pm
