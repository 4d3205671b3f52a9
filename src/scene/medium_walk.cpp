#include "scene/medium_walk.h"

#include <algorithm>

namespace pm {
namespace {

/// Boundary crossings after which the walk gives up (as Scene::intersect with media).
constexpr int kMaxCrossings = 256;

}  // namespace

SpectralMis startPath(const Scene& scene, Rng& rng) {
    SpectralMis mis;
    if (scene.hasMedia()) mis.hero = std::min(2, static_cast<int>(rng.uniform() * 3));
    return mis;
}

MediumStep nextEvent(const Scene& scene, const Ray& ray, int& medium, Rng& rng, SpectralMis& mis,
                     RGB& beta) {
    MediumStep step{MediumStep::Kind::Escaped, {}, {}};
    if (!scene.hasMedia()) {
        if (scene.intersect(ray, step.hit)) step.kind = MediumStep::Kind::Surface;
        return step;
    }
    Ray r = ray;
    for (int crossing = 0; crossing < kMaxCrossings; ++crossing) {
        const bool found = scene.intersect(r, step.hit, Hits::SurfacesAndBoundaries);
        const float end = found ? step.hit.t : r.tfar;
        if (medium >= 0) {
            const Medium& m = scene.media()[static_cast<size_t>(medium)];
            const Ray unit{r.o, r.d, 0.0f};
            if (m.scatters() || m.emits()) {
                RGB ratio(1.0f);
                std::optional<MediumEvent> e = m.sampleCollision(unit, end, rng, mis.hero, ratio);
                beta *= ratio;
                mis.r *= ratio;
                if (e) {
                    step.kind = MediumStep::Kind::Medium;
                    step.event = *e;
                    return step;
                }
            } else {
                beta *= m.transmittance(unit, end, rng);
            }
            if (beta.isBlack()) {
                step.kind = MediumStep::Kind::Absorbed;
                return step;
            }
        }
        if (!found) return step;
        if (step.hit.material >= 0) {
            step.kind = MediumStep::Kind::Surface;
            return step;
        }
        // A boundary: into the medium on its far side, on from just past it.
        medium = step.hit.media.toward(r.d, step.hit.ng, medium);
        const float tfar = r.tfar - step.hit.t;
        r = spawnRay(step.hit.p, step.hit.ng, r.d, scene.epsilon());
        r.tfar = tfar;
    }
    step.kind = MediumStep::Kind::Absorbed;
    return step;
}

}  // namespace pm
