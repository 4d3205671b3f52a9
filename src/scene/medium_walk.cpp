#include "scene/medium_walk.h"

#include <algorithm>

namespace pm {

SpectralMis startPath(const Scene& scene, Rng& rng) {
    SpectralMis mis;
    if (scene.hasMedia()) mis.hero = std::min(2, static_cast<int>(rng.uniform() * 3));
    return mis;
}

void nextEventInMedia(const Scene& scene, const Ray& ray, int& medium, Rng& rng, SpectralMis& mis,
                      RGB& beta, MediumStep& step) {
    step.kind = MediumStep::Kind::Escaped;
    const WalkEnd end =
        walkMedia(scene, ray, medium, step.hit, [&](const Ray& unit, float tEnd, int inside) {
            const Medium& m = scene.media()[static_cast<size_t>(inside)];
            if (m.scatters() || m.emits()) {
                RGB ratio(1.0f);
                std::optional<MediumEvent> e = m.sampleCollision(unit, tEnd, rng, mis.hero, ratio);
                beta *= ratio;
                mis.r *= ratio;
                if (e) {
                    step.kind = MediumStep::Kind::Medium;
                    step.event = *e;
                    return false;
                }
            } else {
                beta *= m.transmittance(unit, tEnd, rng);
            }
            if (beta.isBlack()) {
                step.kind = MediumStep::Kind::Absorbed;
                return false;
            }
            return true;
        });
    if (end == WalkEnd::Surface) step.kind = MediumStep::Kind::Surface;
    if (end == WalkEnd::Lost) step.kind = MediumStep::Kind::Absorbed;
}

}  // namespace pm
