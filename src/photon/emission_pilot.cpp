#include "photon/emission_pilot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

#include "core/parallel.h"
#include "core/rng.h"
#include "scene/scene.h"
#include "scene/shading_point.h"

namespace pm {
namespace {

/// Bounces a camera path may take before its last vertex (specular chains included).
constexpr int kImportanceDepth = 16;
/// Share of a guided pass's photons emitted uniformly over the cells: every cell keeps at
/// least this over n of the probability, so a photon's importance weight stays below 1 / it.
constexpr double kUniformShare = 0.25;
/// Random streams of the camera paths and the pilot's photons, apart from the render's.
constexpr uint64_t kCameraStream = 0x494D'504F'5254ULL, kPilotStream = 0x5049'4C4FULL;
/// Photons per block of the pilot (the unit of parallel work, joined in order).
constexpr int64_t kPilotBlock = 4096;

}  // namespace

std::vector<EmissionGuide> uniformGuides(const std::vector<PhotonEmitter>& emitters) {
    std::vector<EmissionGuide> guides;
    guides.reserve(emitters.size());
    for (const PhotonEmitter& em : emitters) {
        // The environment's photons start on a disc facing their direction, and where on it
        // decides what they reach: 16 × 16 cells of position per direction cell.
        const bool environment = em.light && em.light->type() == LightType::Environment;
        guides.emplace_back(*em.map, environment ? 16 : 1);
    }
    return guides;
}

ImportanceIndex::ImportanceIndex(const Scene& scene, int paths, float radius, uint64_t seed,
                                 bool nextHits)
    : radius_(radius) {
    const Camera& camera = scene.camera();
    // A grid of about `paths` cells over the image, of its aspect.
    const double aspect = static_cast<double>(camera.width()) / camera.height();
    const int rows = std::max(1, static_cast<int>(std::lround(std::sqrt(paths / aspect))));
    const int columns =
        std::max(1, static_cast<int>(std::lround(paths / static_cast<double>(rows))));
    std::vector<std::vector<Photon>> visible(static_cast<size_t>(rows)), next(visible.size());
    const int vertices = nextHits ? 2 : 1;
    parallelFor(visible.size(), [&](size_t row) {
        for (int column = 0; column < columns; ++column) {
            Rng rng(seed, streamId(streamId(kCameraStream, row), static_cast<uint64_t>(column)));
            const float jx = rng.uniform(), jy = rng.uniform();
            const float lu = rng.uniform(), lv = rng.uniform();
            Ray ray = camera.generateRay(
                (static_cast<float>(column) + jx) * static_cast<float>(camera.width()) /
                    static_cast<float>(columns),
                (static_cast<float>(row) + jy) * static_cast<float>(camera.height()) /
                    static_cast<float>(rows),
                lu, lv);
            int found = 0;
            for (int depth = 0; depth < kImportanceDepth && found < vertices; ++depth) {
                SurfaceHit hit;
                if (!scene.intersect(ray, hit)) break;
                ShadingPoint sp(scene, hit, -ray.d, TransportMode::Radiance);
                if (sp.scattersDiffusely()) {
                    (found == 0 ? visible : next)[row].emplace_back(hit.p, sp.wo, RGB(1.0f), sp.ns);
                    ++found;
                }
                const float ul = rng.uniform(), uc = rng.uniform();
                const float u1 = rng.uniform(), u2 = rng.uniform();
                std::optional<LobeSample> s =
                    sp.bsdf().sample(LobeFlags::All, ul, uc, Vec2(u1, u2));
                if (!s || s->weight.isBlack()) break;
                ray = sp.spawn(s->wi);
            }
        }
    });
    for (size_t r = 0; r < visible.size(); ++r) {
        visible_.append(std::move(visible[r]));
        next_.append(std::move(next[r]));
    }
    visible_.build();
    next_.build();
}

bool ImportanceIndex::nearVisible(Vec3 p) const {
    if (visible_.empty()) return false;
    std::array<PhotonNeighbor, 1> nearest;
    return !visible_.kNearest(p, 1, radius_, nearest).empty();
}

PilotResult guideEmission(const Scene& scene, std::vector<PhotonEmitter>& emitters,
                          std::vector<EmissionGuide>& guides, PhotonPass pass,
                          const ImportanceIndex& index, int64_t pilotPhotons, int maxDepth,
                          uint64_t seed) {
    guides = uniformGuides(emitters);
    int64_t total = 0;
    for (const PhotonEmitter& em : emitters) total += em.count;
    PilotResult result;
    if (total == 0 || pilotPhotons <= 0) return result;
    // The pilot's photon paths and the points each reaches (once per path), per block.
    struct Reach {
        uint32_t emitter, cell, point;
    };
    struct Block {
        size_t emitter;
        int64_t begin, end;
        std::vector<Reach> reached;
        PilotResult counts;
    };
    std::vector<Block> blocks;
    std::vector<PhotonEmitter> pilots = emitters;
    for (size_t e = 0; e < emitters.size(); ++e) {
        // The pilot shares its photons among the lights as the pass does.
        const int64_t n = std::max<int64_t>(
            1, static_cast<int64_t>(std::llround(static_cast<double>(pilotPhotons) *
                                                 static_cast<double>(emitters[e].count) /
                                                 static_cast<double>(total))));
        pilots[e].guide = &guides[e];  // uniform over the cells
        for (int64_t b = 0; b < n; b += kPilotBlock)
            blocks.push_back({e, b, std::min(n, b + kPilotBlock), {}, {}});
    }
    parallelFor(blocks.size(), [&](size_t bi) {
        Block& b = blocks[bi];
        const PhotonEmitter& em = pilots[b.emitter];
        std::vector<uint32_t> points;
        for (int64_t i = b.begin; i < b.end; ++i) {
            Rng rng(seed, streamId(streamId(kPilotStream, em.stream), static_cast<uint64_t>(i)));
            const PhotonStart start = emitPhoton(scene, em, rng);
            points.clear();
            walkPhotonFrom(scene, start, pass, maxDepth, rng,
                           [&](const SurfaceHit& hit, const ShadingPoint&, const RGB&,
                               bool specularPath, int) {
                               if (pass == PhotonPass::Caustic && !specularPath) return;
                               ++b.counts.stored;
                               const size_t before = points.size();
                               index.forEachNear(hit.p, [&](uint32_t p) { points.push_back(p); });
                               if (points.size() > before) ++b.counts.near;
                           });
            std::sort(points.begin(), points.end());
            points.erase(std::unique(points.begin(), points.end()), points.end());
            for (uint32_t p : points)
                b.reached.push_back(
                    {static_cast<uint32_t>(b.emitter), static_cast<uint32_t>(start.cell), p});
        }
    });
    // Every point the pilot reached shares a credit of 1 among the paths that reached it, so
    // that the cells which alone light a point get photons, not those that light well-lit
    // surfaces again (Hachisuka and Jensen 2011 count a path's visibility; this also spreads
    // it over the points).
    std::vector<uint32_t> paths(index.points(), 0);
    for (const Block& b : blocks)
        for (const Reach& r : b.reached) ++paths[r.point];
    std::vector<std::vector<double>> credit(emitters.size());
    for (size_t e = 0; e < emitters.size(); ++e) credit[e].assign(guides[e].cells(), 0.0);
    for (const Block& b : blocks) {
        for (const Reach& r : b.reached)
            guides[r.emitter].addCredit(credit[r.emitter], r.cell, 1.0 / paths[r.point]);
        result.near += b.counts.near;
        result.stored += b.counts.stored;
    }
    for (size_t e = 0; e < emitters.size(); ++e) {
        guides[e].setImportance(credit[e], kUniformShare);
        emitters[e].guide = &guides[e];
    }
    return result;
}

}  // namespace pm
