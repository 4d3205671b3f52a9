#include "photon/photon_tracer.h"

#include <array>
#include <atomic>

#include "core/parallel.h"
#include "core/rng.h"
#include "distributed/cluster.h"
#include "photon/emission.h"
#include "photon/photon_walk.h"
#include "scene/scene.h"

namespace pm {
namespace {

/// The guide's cells over the environment's direction sample square, per side.
constexpr int kEnvironmentDirectionCells = 8;
/// A guided pass's pilot: this fraction of its photons (photon/emission_pilot.h).
constexpr int64_t kPilotFraction = 8;

/// Where one block of photons is stored.
struct PassOutput {
    std::vector<Photon> photons;
    std::vector<SurfacePoint> sites;
    std::vector<Photon> volume;  ///< scattering events in media
    int64_t invalid = 0;         ///< hits whose power was NaN or infinite, not stored
};

/// Follows one photon through the scene. Stores into `out` (and every `stride`-th stored photon
/// of the global pass into out.sites); returns true if the depth guard ended the path.
/// `causticVolume`: the caustic pass runs, and keeps the volume photons of L S+ V paths.
bool tracePhoton(const Scene& scene, const PhotonEmitter& em, PhotonPass pass, int maxDepth,
                 int stride, bool causticVolume, Rng& rng, PassOutput& out) {
    // Volume photons: every scattering event but those straight from a light (single
    // scattering is the camera pass's, by next-event estimation; an emissive medium's are
    // kept, as nothing samples it toward a point), L S+ V from the caustic pass
    // when it runs, else from the global one. The direction is not a surface's: the normal
    // slot holds +z and no estimate reads it.
    // A photon's depth counts its path's scattering events, this one included.
    auto onScatter = [&](const MediumEvent& e, Vec3 wo, int, const RGB& power, bool specularPath,
                         int depth) {
        const bool keep =
            pass == PhotonPass::Caustic
                ? specularPath
                : (depth > 0 || !em.directByLightSampling()) && !(specularPath && causticVolume);
        if (!keep) return;
        if (!power.isFinite()) {
            ++out.invalid;
            return;
        }
        out.volume.emplace_back(e.p, wo, power, Vec3(0, 0, 1), depth + 1);
    };
    return walkPhoton(
        scene, em, pass, maxDepth, rng,
        [&](const SurfaceHit& hit, const ShadingPoint& sp, const RGB& power, bool specularPath,
            int depth) {
            // Photons are stored at diffuse and glossy surfaces; the caustic map keeps L S+ D
            // paths with D diffuse or glossy (Jensen's path notation; the glossy lobe is not a
            // delta, so the camera pass cannot find those paths by tracing toward the light).
            if (pass == PhotonPass::Caustic && !specularPath) return;
            if (!power.isFinite()) {
                ++out.invalid;
                return;
            }
            if (pass == PhotonPass::Global && stride > 0 && out.photons.size() % stride == 0)
                out.sites.push_back({hit.p, sp.ns});
            out.photons.emplace_back(hit.p, sp.wo, power, sp.ns, depth + 1);
        },
        onScatter);
}

/// Joins the blocks' outputs in block order, freeing each as it goes.
PassOutput concatenate(std::vector<PassOutput>& blocks) {
    size_t photons = 0, sites = 0, volume = 0;
    for (const PassOutput& b : blocks) {
        photons += b.photons.size();
        sites += b.sites.size();
        volume += b.volume.size();
    }
    PassOutput all;
    all.photons.reserve(photons);
    all.sites.reserve(sites);
    all.volume.reserve(volume);
    for (PassOutput& b : blocks) {
        all.photons.insert(all.photons.end(), b.photons.begin(), b.photons.end());
        all.sites.insert(all.sites.end(), b.sites.begin(), b.sites.end());
        all.volume.insert(all.volume.end(), b.volume.begin(), b.volume.end());
        all.invalid += b.invalid;
        b = PassOutput();
    }
    return all;
}

/// Traces this rank's share of a pass's photons, in parallel blocks joined in a fixed order.
/// Whole blocks are shared out: a block's irradiance sites (every stride-th photon it stores)
/// are then the same on any number of ranks.
PassOutput tracePass(const Scene& scene, const std::vector<PhotonEmitter>& lights, PhotonPass pass,
                     const PhotonTracingOptions& opt, const Cluster& cluster,
                     std::atomic<int64_t>& depthLimited) {
    const std::vector<PhotonBlock> all = photonBlocks(lights);
    const Share share = shareOf(all.size(), cluster.rank(), cluster.size());
    const std::vector<PhotonBlock> blocks(all.begin() + static_cast<ptrdiff_t>(share.begin),
                                          all.begin() + static_cast<ptrdiff_t>(share.end));

    std::vector<PassOutput> stored(blocks.size());
    parallelFor(blocks.size(), [&](size_t bi) {
        const PhotonBlock& b = blocks[bi];
        const PhotonEmitter& lp = lights[b.emitter];
        PassOutput& out = stored[bi];
        out.photons.reserve(static_cast<size_t>(b.end - b.begin));
        int64_t limited = 0;
        for (int64_t i = b.begin; i < b.end; ++i) {
            Rng rng(opt.seed, streamId(lp.stream, static_cast<uint64_t>(i)));
            limited += tracePhoton(scene, lp, pass, opt.maxDepth, opt.irradianceStride,
                                   opt.causticPhotons > 0, rng, out);
        }
        depthLimited += limited;
    });

    return concatenate(stored);
}

/// Photons within the importance radius of a point where the camera looks.
int64_t countNear(const std::vector<Photon>& photons, const ImportanceIndex& index) {
    std::atomic<int64_t> near{0};
    parallelForRanges(photons.size(), 4096, [&](size_t begin, size_t end) {
        int64_t n = 0;
        for (size_t i = begin; i < end; ++i) n += index.nearVisible(photons[i].position) ? 1 : 0;
        near += n;
    });
    return near.load();
}

}  // namespace

size_t emitterStatsSlots(const Scene& scene) {
    return scene.lights().size() + scene.emissiveRegions().size();
}

void setEmissionStats(const Scene& scene, const std::vector<LightStats>& figures, Stats& stats) {
    const size_t lights = scene.lights().size();
    stats.lights.assign(figures.begin(), figures.begin() + static_cast<ptrdiff_t>(lights));
    stats.emissiveMedia.clear();
    for (size_t r = 0; r < scene.emissiveRegions().size(); ++r)
        stats.emissiveMedia.push_back(
            {scene.media()[static_cast<size_t>(scene.emissiveRegions()[r].medium)].name,
             figures[lights + r]});
}

std::vector<PhotonEmitter> planPhotonPass(const Scene& scene, const PhotonTracingOptions& opt,
                                          PhotonPass pass, std::vector<ProjectionMap>& maps,
                                          std::vector<LightStats>& stats,
                                          std::vector<std::optional<ProjectionCells>>* cells) {
    const auto& lights = scene.lights();
    std::vector<BoundingSphere> targets = projectionTargets(scene, pass == PhotonPass::Caustic);
    maps.clear();
    if (stats.size() < emitterStatsSlots(scene)) stats.resize(emitterStatsSlots(scene));
    std::vector<double> weights;
    for (size_t l = 0; l < lights.size(); ++l) {
        const Light& light = lights[l];
        // A light in a medium sends global photons everywhere: they scatter in the medium on
        // their way, wherever the objects are.
        const bool inMedium = pass == PhotonPass::Global && scene.lightMedium(l) >= 0;
        if (opt.projectionMaps && light.projectable() && !inMedium) {
            std::optional<ProjectionCells> own;
            std::optional<ProjectionCells>& c = cells ? (*cells)[l] : own;
            if (!c) c.emplace(light, opt.projectionResolution);
            maps.emplace_back(*c, targets);
        } else if (opt.guideEmission && light.type() == LightType::Environment)
            // Cells of the environment's directions for the guide (kEnvironmentDirectionCells²).
            maps.push_back(ProjectionMap::all(kEnvironmentDirectionCells));
        else
            maps.push_back(ProjectionMap::all());
        // The RGB power measure is the channel average, in double: three channels near the
        // float limit overflow a float sum.
        const RGB p = light.power();
        const double average = (static_cast<double>(p.r) + p.g + p.b) / 3.0;
        weights.push_back(average * maps.back().powerScale());
    }
    // Emissive media after the lights: photons everywhere from their boxes, weighed by the
    // share of the box the medium fills.
    const std::vector<EmissiveRegion>& regions = scene.emissiveRegions();
    for (const EmissiveRegion& r : regions) {
        maps.push_back(ProjectionMap::all());
        const double average = (static_cast<double>(r.power.r) + r.power.g + r.power.b) / 3.0;
        weights.push_back(average * r.share);
    }
    if (pass == PhotonPass::Caustic && targets.empty())
        std::fill(weights.begin(), weights.end(), 0.0);
    int64_t total = pass == PhotonPass::Global ? opt.globalPhotons : opt.causticPhotons;
    std::vector<int64_t> counts = splitPhotonBudget(total, weights);

    std::vector<PhotonEmitter> plan;
    for (size_t l = 0; l < lights.size(); ++l) {
        EmissionStats& es = pass == PhotonPass::Global ? stats[l].global : stats[l].caustic;
        es.photonsEmitted = counts[l];
        es.cellsTotal = opt.projectionMaps ? maps[l].cellsTotal() : 0;
        es.cellsOccupied = opt.projectionMaps ? maps[l].cellsOccupied() : 0;
        if (counts[l] == 0) continue;
        // Jensen eq. 1, with the projection map's factor of eq. 2.
        es.photonPower = lights[l].power() * (maps[l].powerScale() / static_cast<float>(counts[l]));
        uint64_t stream = streamId(pass == PhotonPass::Global ? 1 : 2, l);
        PhotonEmitter em{&lights[l], &maps[l], counts[l], es.photonPower, stream};
        em.medium = scene.lightMedium(l);
        plan.push_back(em);
    }
    for (size_t r = 0; r < regions.size(); ++r) {
        const size_t e = lights.size() + r;
        EmissionStats& es = pass == PhotonPass::Global ? stats[e].global : stats[e].caustic;
        es.photonsEmitted = counts[e];
        if (counts[e] == 0) continue;
        const uint64_t stream = streamId(pass == PhotonPass::Global ? 1 : 2, e);
        es.photonPower = regions[r].power / static_cast<float>(counts[e]);  // eq. 1
        PhotonEmitter em{nullptr, &maps[e], counts[e], es.photonPower, stream};
        em.medium = regions[r].medium;
        em.region = &regions[r];
        plan.push_back(em);
    }
    return plan;
}

PhotonTracingResult tracePhotons(const Scene& scene, const PhotonTracingOptions& opt,
                                 const Cluster* clusterOrNull) {
    const LocalCluster local;
    const Cluster& cluster = clusterOrNull ? *clusterOrNull : local;
    PhotonTracingResult result;
    result.lights.resize(emitterStatsSlots(scene));
    std::atomic<int64_t> depthLimited{0};
    std::vector<std::optional<ProjectionCells>> cells(scene.lights().size());
    for (PhotonPass pass : {PhotonPass::Global, PhotonPass::Caustic}) {
        EmissionPlan::Pass local;
        EmissionPlan::Pass& plan =
            opt.plan ? opt.plan->passes[pass == PhotonPass::Global ? 0 : 1] : local;
        auto part = [&](size_t l) -> EmissionStats& {
            return pass == PhotonPass::Global ? result.lights[l].global : result.lights[l].caustic;
        };
        if (!plan.ready) {
            plan.emitters = planPhotonPass(scene, opt, pass, plan.maps, result.lights, &cells);
            if (opt.guideEmission && opt.importance) {
                const int64_t photons =
                    pass == PhotonPass::Global ? opt.globalPhotons : opt.causticPhotons;
                // Every rank runs the same pilot (its streams depend on the seed only).
                guideEmission(scene, plan.emitters, plan.guides, pass, *opt.importance,
                              photons / kPilotFraction, opt.maxDepth, opt.seed);
            }
            plan.stats.clear();
            for (size_t l = 0; l < result.lights.size(); ++l) plan.stats.push_back(part(l));
            plan.ready = true;
        } else {
            for (size_t l = 0; l < result.lights.size(); ++l) part(l) = plan.stats[l];
        }
        PassOutput out = tracePass(scene, plan.emitters, pass, opt, cluster, depthLimited);
        if (cluster.size() > 1) {
            // Every rank builds the same maps from all ranks' photons (32 B each).
            out.photons = allgather(cluster, out.photons);
            out.sites = allgather(cluster, out.sites);
            out.volume = allgather(cluster, out.volume);
        }
        result.volume.insert(result.volume.end(), out.volume.begin(), out.volume.end());
        if (pass == PhotonPass::Global) {
            if (opt.importance) result.globalNearCamera = countNear(out.photons, *opt.importance);
            result.global = std::move(out.photons);
            result.irradianceSites = std::move(out.sites);
        } else {
            result.caustic = std::move(out.photons);
        }
        result.invalidPhotons += out.invalid;
    }
    std::array<int64_t, 2> counts{depthLimited.load(), result.invalidPhotons};
    cluster.allreduceSum(counts);
    result.depthLimited = counts[0];
    result.invalidPhotons = counts[1];
    return result;
}

}  // namespace pm
