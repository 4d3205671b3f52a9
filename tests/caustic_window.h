// The caustic scene (scenes/caustic.json) through a small window around its caustic, and the
// caustic region the light tracer's, the photon mapper's and SPPM's tests compare on.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "core/sampling.h"
#include "scene/scene.h"
#include "scene/shading_point.h"
#include "test_scenes.h"

namespace pm::test {

/// The caustic scene through a 128×96 window onto the shipped 512×384 image around the caustic
/// (pixels 170..298 × 192..288): same camera position and pixel footprint, so the photon mapper
/// samples the caustic as densely as at full size (at 128×96 over the whole view the visible
/// caustic is a sliver of ~20 pixels and 4 camera samples each make its total noisy, ±25%).
inline SceneDescription causticScene() {
    SceneDescription desc = test::shippedScene("caustic.json");
    Camera full(desc.camera);
    Ray r = full.generateRay(234, 240);
    desc.camera.lookAt = r.o + r.d * (-r.o.z / r.d.z);
    const float tanHalf = std::tan(0.5f * desc.camera.fovDeg * kPi / 180.0f) * 96 / 384;
    desc.camera.fovDeg = 2 * std::atan(tanHalf) * 180 / kPi;
    desc.camera.width = 128;
    desc.camera.height = 96;
    return desc;
}

/// Pixels whose whole footprint (centre and corners) sees the floor directly: the light
/// tracer's image covers those, not the floor seen through the sphere (L … D S E).
inline std::vector<bool> directFloorPixels(const Scene& scene) {
    const Camera& camera = scene.camera();
    std::vector<bool> mask(static_cast<size_t>(camera.width()) * camera.height());
    for (int y = 0; y < camera.height(); ++y)
        for (int x = 0; x < camera.width(); ++x) {
            bool floor = true;
            for (auto [dx, dy] :
                 {std::pair{0.5f, 0.5f}, {0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 1.0f}, {1.0f, 1.0f}}) {
                SurfaceHit hit;
                Ray r = camera.generateRay(x + dx, y + dy);
                floor = floor && scene.intersect(r, hit) &&
                        ShadingPoint(scene, hit, -r.d, TransportMode::Radiance).scattersDiffusely();
            }
            mask[static_cast<size_t>(y) * camera.width() + x] = floor;
        }
    return mask;
}

/// The largest radiance the spot light gives any floor pixel directly (no shadow): ρ/π · E,
/// ρ = 0.7 (scenes/caustic.json).
inline double directLevel(const Scene& scene) {
    const Camera& camera = scene.camera();
    const Light& light = scene.lights().at(0);
    double level = 0;
    for (int y = 0; y < camera.height(); ++y)
        for (int x = 0; x < camera.width(); ++x) {
            Ray r = camera.generateRay(x + 0.5f, y + 0.5f);
            if (!(r.d.z < 0)) continue;
            Vec3 p = r.o + r.d * (-r.o.z / r.d.z);
            LightSample ls;
            if (light.sampleLi(p, 0.5f, 0.5f, ls) && ls.wi.z > 0)
                level = std::max(level, 0.7 / kPi * ls.radiance.average() * ls.wi.z);
        }
    return level;
}

}  // namespace pm::test
