// The walk of one photon path, shared by the photon maps' storage (photon/photon_tracer.cpp)
// and the light tracer's splatting (render/light_tracer.cpp): emission through the projection
// map, then at every hit Russian roulette on RGB (seed) and the sampled scatter.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "core/frame.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "photon/emission_guide.h"
#include "photon/projection_map.h"
#include "scene/light.h"
#include "scene/medium_walk.h"
#include "scene/scene.h"
#include "scene/shading_point.h"

namespace pm {

enum class PhotonPass {
    Global,   ///< photons toward all geometry; paths continue through diffuse bounces
    Caustic,  ///< photons toward specular objects; a path ends at its first diffuse bounce
};

/// One light's share of a pass, or an emissive medium's (`region`; then `light` is null and
/// `map` the one cell of ProjectionMap::all()).
struct PhotonEmitter {
    const Light* light;
    const ProjectionMap* map;
    int64_t count;  ///< n_e
    RGB power;      ///< per-photon power: P_light / n_e · cells_objects / cells_total
    uint64_t stream;
    /// Importance-driven emission (photon/emission_pilot.h): the cells' probabilities, each
    /// photon's power times its weight; nullptr: uniform over the map's cells.
    const EmissionGuide* guide = nullptr;
    int medium = -1;  ///< the medium its photons start in (Scene::lightMedium)
    const EmissiveRegion* region = nullptr;

    /// Its light arriving straight at a point is the camera pass's to take, by sampling the
    /// light (next-event estimation): a light's is, an emissive medium's is not (nothing
    /// samples a medium's emission toward a point), so its photons count from the first event.
    bool directByLightSampling() const { return region == nullptr; }
};

/// A run of photons [begin, end) of one emitter: the unit of parallel work. Blocks are joined
/// in their order, so results depend on the seed only, not on the number of threads.
struct PhotonBlock {
    size_t emitter;
    int64_t begin, end;
};

/// The emitters' photons cut into blocks of 4096, emitter by emitter.
inline std::vector<PhotonBlock> photonBlocks(const std::vector<PhotonEmitter>& emitters) {
    constexpr int64_t kBlock = 4096;
    std::vector<PhotonBlock> blocks;
    for (size_t e = 0; e < emitters.size(); ++e)
        for (int64_t b = 0; b < emitters[e].count; b += kBlock)
            blocks.push_back({e, b, std::min(emitters[e].count, b + kBlock)});
    return blocks;
}

/// A photon leaving a light: its ray, power and the emission cell it left through (0 when
/// the emitter has no guide).
struct PhotonStart {
    Ray ray;
    RGB power;
    size_t cell = 0;
    int medium = -1;  ///< the medium the ray starts in
};

/// Emits one photon of `em`, drawing from rng: a cell of the emitter's guide, or of its
/// projection map, then the light's emission within it.
inline PhotonStart emitPhoton(const Scene& scene, const PhotonEmitter& em, Rng& rng) {
    // Declarations are sequenced: the random numbers are drawn in this order on any compiler.
    float u0 = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
    float v1 = rng.uniform(), v2 = rng.uniform();
    float s1, s2;
    PhotonStart start;
    start.power = em.power;
    if (em.region) {
        // A point uniform in the region's box, a direction uniform on the sphere (isotropic
        // emission); where the medium does not fill the box the photon carries nothing.
        const Bounds3& box = em.region->box;
        const Vec3 d = box.diagonal();
        const Vec3 p = box.lo + Vec3(d.x * u0, d.y * u1, d.z * u2);
        start.ray = Ray{p, sampleUniformSphere(v1, v2), 0.0f};
        start.medium = em.medium;
        if (scene.enclosingMedium(p) != em.medium) start.power = RGB(0.0f);
        return start;
    }
    if (em.guide) {
        const EmissionGuide::Sample g = em.guide->sample(u0, u1, u2, v1, v2);
        s1 = g.s1, s2 = g.s2, v1 = g.v1, v2 = g.v2;
        start.power *= g.weight;
        start.cell = g.cell;
    } else {
        em.map->sample(u0, u1, u2, s1, s2);
    }
    EmittedPhoton e = em.light->emit(s1, s2, v1, v2);
    start.power *= e.weight;  // an image light's photon carries its own share
    // tnear: an area light's photons start on its own (absorbing) quad.
    start.ray = Ray{e.origin, e.direction, scene.epsilon()};
    start.medium = em.medium;
    return start;
}

/// Follows a photon from `start` through the scene, drawing from rng. At every hit on a diffuse
/// or glossy surface it calls onHit(const SurfaceHit&, const ShadingPoint&, const RGB& power,
/// bool specularPath, int depth) with the power arriving there, whether the path so far is L S+
/// (light, then specular bounces only) and the bounces before this hit (0: straight from the
/// light, which SPPM leaves to light sampling). At every real collision in a medium it calls
/// onScatter(const MediumEvent&, Vec3 wo, int medium, const RGB& power, bool specularPath,
/// int depth), wo pointing back where the photon came from, `medium` the one it is in; there the
/// seed's roulette runs on the albedo σs/σt (mediumRoulette) and the phase function turns it.
/// Returns true if the depth guard ended the path.
template <typename OnHit, typename OnScatter>
bool walkPhotonFrom(const Scene& scene, const PhotonStart& start, PhotonPass pass, int maxDepth,
                    Rng& rng, OnHit&& onHit, OnScatter&& onScatter) {
    if (start.power.isBlack()) return false;  // e.g. an emissive region's, outside its medium
    Ray ray = start.ray;
    RGB power = start.power;
    bool specularPath = false;  // light followed by specular bounces only (L S+)
    int medium = start.medium;
    SpectralMis mis = startPath(scene, rng);
    for (int depth = 0;; ++depth) {
        if (depth >= maxDepth) return true;
        // Delta tracking's weights go into the power, and its spectral MIS weight into what is
        // stored (both 1 in grey media).
        MediumStep step = nextEvent(scene, ray, medium, rng, mis, power);
        if (step.kind == MediumStep::Kind::Escaped || step.kind == MediumStep::Kind::Absorbed)
            return false;
        if (step.kind == MediumStep::Kind::Medium) {
            onScatter(step.event, -ray.d, medium, power * mis.weight(), specularPath, depth);
            // A caustic path ends at its first scattering, as at a diffuse bounce (L S+ V).
            if (pass == PhotonPass::Caustic) return false;
            if (!mediumRoulette(step.event.at, rng.uniform(), power)) return false;
            const float p1 = rng.uniform(), p2 = rng.uniform();
            const PhaseSample s =
                scene.media()[static_cast<size_t>(medium)].phase().sample(-ray.d, p1, p2);
            specularPath = false;
            ray = Ray{step.event.p, s.wi, 0.0f};
            continue;
        }
        const SurfaceHit& hit = step.hit;
        // Two-sided surfaces: the shading point turns its normals toward the arriving photon.
        ShadingPoint sp(scene, hit, -ray.d, TransportMode::Importance, medium);
        if (sp.scattersDiffusely()) onHit(hit, sp, power * mis.weight(), specularPath, depth);
        // The seed's Russian roulette over the BSDF's lobes (Bsdf::scatter).
        float xi = rng.uniform(), d1 = rng.uniform(), d2 = rng.uniform();
        std::optional<LobeSample> s = sp.bsdf().scatter(xi, Vec2(d1, d2), power);
        if (!s) return false;
        if (isSpecular(s->flags)) {
            specularPath = depth == 0 || specularPath;
        } else {
            // A caustic path ends at its first diffuse or glossy bounce (the D of L S+ D).
            if (pass == PhotonPass::Caustic) return false;
            specularPath = false;
        }
        ray = sp.spawn(s->wi);
        medium = sp.mediumToward(s->wi);
    }
}

/// walkPhotonFrom for callers that keep nothing in media.
template <typename OnHit>
bool walkPhotonFrom(const Scene& scene, const PhotonStart& start, PhotonPass pass, int maxDepth,
                    Rng& rng, OnHit&& onHit) {
    return walkPhotonFrom(scene, start, pass, maxDepth, rng, std::forward<OnHit>(onHit),
                          [](const MediumEvent&, Vec3, int, const RGB&, bool, int) {});
}

/// Emits one photon of `em` and follows it (emitPhoton, then walkPhotonFrom).
template <typename OnHit, typename OnScatter>
bool walkPhoton(const Scene& scene, const PhotonEmitter& em, PhotonPass pass, int maxDepth,
                Rng& rng, OnHit&& onHit, OnScatter&& onScatter) {
    const PhotonStart start = emitPhoton(scene, em, rng);
    return walkPhotonFrom(scene, start, pass, maxDepth, rng, std::forward<OnHit>(onHit),
                          std::forward<OnScatter>(onScatter));
}

/// walkPhoton for callers that keep nothing in media.
template <typename OnHit>
bool walkPhoton(const Scene& scene, const PhotonEmitter& em, PhotonPass pass, int maxDepth,
                Rng& rng, OnHit&& onHit) {
    const PhotonStart start = emitPhoton(scene, em, rng);
    return walkPhotonFrom(scene, start, pass, maxDepth, rng, std::forward<OnHit>(onHit));
}

}  // namespace pm
