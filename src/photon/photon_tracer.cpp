#include "photon/photon_tracer.h"

#include <tbb/parallel_for.h>

#include <atomic>

#include "core/frame.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "photon/emission.h"
#include "photon/projection_map.h"
#include "scene/scene.h"
#include "scene/shading_point.h"

namespace pm {
namespace {

constexpr int64_t kBlock = 4096;  ///< photons per work item: joined in order for determinism

enum class Pass { Global, Caustic };

/// One light's share of a pass.
struct LightPass {
    const Light* light;
    const ProjectionMap* map;
    int64_t count;  ///< n_e
    RGB power;      ///< per-photon power: P_light / n_e · cells_objects / cells_total
    uint64_t stream;
};

/// Where one block of photons is stored.
struct PassOutput {
    std::vector<Photon> photons;
    std::vector<SurfacePoint> sites;
};

/// Follows one photon through the scene. Stores into `out` (and every `stride`-th stored photon
/// of the global pass into out.sites); returns true if the depth guard ended the path.
bool tracePhoton(const Scene& scene, const LightPass& lp, Pass pass, int maxDepth, int stride,
                 Rng& rng, PassOutput& out) {
    // Declarations are sequenced: the random numbers are drawn in this order on any compiler.
    float u0 = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
    float v1 = rng.uniform(), v2 = rng.uniform();
    float s1, s2;
    lp.map->sample(u0, u1, u2, s1, s2);
    EmittedPhoton e = lp.light->emit(s1, s2, v1, v2);
    // tnear: an area light's photons start on its own (absorbing) quad.
    Ray ray{e.origin, e.direction, scene.epsilon()};
    RGB power = lp.power;
    bool specularPath = false;  // light followed by specular bounces only (L S+)

    for (int depth = 0;; ++depth) {
        if (depth >= maxDepth) return true;
        SurfaceHit hit;
        if (!scene.intersect(ray, hit)) return false;
        // Two-sided surfaces: the shading point turns its normals toward the arriving photon.
        ShadingPoint sp(scene, hit, -ray.d);
        const Material& mat = sp.material();

        // Photons are stored at diffuse and glossy surfaces; the caustic map keeps L S+ D paths
        // with D diffuse or glossy (Jensen's path notation; the glossy lobe is not a delta, so
        // the camera pass cannot find those paths by tracing toward the light).
        if (mat.hasDiffuseOrGlossy() && (pass == Pass::Global || specularPath)) {
            if (pass == Pass::Global && stride > 0 && out.photons.size() % stride == 0)
                out.sites.push_back({hit.p, sp.ns});
            out.photons.emplace_back(hit.p, sp.wo, power);
        }

        const LocalCoefficients& c = sp.coefficients();
        RouletteProbabilities p = Material::roulette(c);
        Scatter event = Material::choose(p, rng.uniform());
        if (event == Scatter::Absorbed) return false;
        power *= Material::survivorScale(c, p, event);

        Vec3 dir;
        if (event == Scatter::Diffuse) {
            // A caustic path ends at its first diffuse bounce.
            if (pass == Pass::Caustic) return false;
            float d1 = rng.uniform(), d2 = rng.uniform();
            dir = Frame(sp.ns).toWorld(sampleCosineHemisphere(d1, d2));
            specularPath = false;
        } else if (event == Scatter::Glossy) {
            // Glossy ends a caustic path like diffuse (treated as the D of L S+ D).
            if (pass == Pass::Caustic) return false;
            float g1 = rng.uniform(), g2 = rng.uniform();
            LobeSample ls = sp.sampleGlossy(g1, g2);
            // f cos θ / pdf per unit g; 0 below the surface (the lobe's grazing energy loss).
            if (ls.weight.isBlack()) return false;
            power *= ls.weight;
            dir = ls.direction;
            specularPath = false;
        } else {
            // Fresnel set t to 0 under total internal reflection, so refraction exists here.
            dir = (event == Scatter::Specular ? sp.reflection() : sp.refraction()).direction;
            specularPath = depth == 0 || specularPath;
        }
        ray = sp.spawn(dir);
    }
}

/// Joins the blocks' outputs in block order, freeing each as it goes.
PassOutput concatenate(std::vector<PassOutput>& blocks) {
    size_t photons = 0, sites = 0;
    for (const PassOutput& b : blocks) {
        photons += b.photons.size();
        sites += b.sites.size();
    }
    PassOutput all;
    all.photons.reserve(photons);
    all.sites.reserve(sites);
    for (PassOutput& b : blocks) {
        all.photons.insert(all.photons.end(), b.photons.begin(), b.photons.end());
        all.sites.insert(all.sites.end(), b.sites.begin(), b.sites.end());
        b = PassOutput();
    }
    return all;
}

/// Traces every photon of a pass, in parallel blocks joined in a fixed order.
PassOutput tracePass(const Scene& scene, const std::vector<LightPass>& lights, Pass pass,
                     const PhotonTracingOptions& opt, std::atomic<int64_t>& depthLimited) {
    struct Block {
        size_t light;
        int64_t begin, end;
    };
    std::vector<Block> blocks;
    for (size_t l = 0; l < lights.size(); ++l)
        for (int64_t b = 0; b < lights[l].count; b += kBlock)
            blocks.push_back({l, b, std::min(lights[l].count, b + kBlock)});

    std::vector<PassOutput> stored(blocks.size());
    tbb::parallel_for(size_t{0}, blocks.size(), [&](size_t bi) {
        const Block& b = blocks[bi];
        const LightPass& lp = lights[b.light];
        PassOutput& out = stored[bi];
        out.photons.reserve(static_cast<size_t>(b.end - b.begin));
        int64_t limited = 0;
        for (int64_t i = b.begin; i < b.end; ++i) {
            Rng rng(opt.seed, streamId(lp.stream, static_cast<uint64_t>(i)));
            limited += tracePhoton(scene, lp, pass, opt.maxDepth, opt.irradianceStride, rng, out);
        }
        depthLimited += limited;
    });

    return concatenate(stored);
}

/// Builds the per-light shares of one pass: projection maps, budget split by the power each
/// light sends toward its targets (so that all photons carry about the same power), and the
/// photon power of eqs. 1 and 2.
std::vector<LightPass> planPass(const Scene& scene, const PhotonTracingOptions& opt, Pass pass,
                                std::vector<ProjectionMap>& maps, std::vector<LightStats>& stats) {
    const auto& lights = scene.lights();
    std::vector<BoundingSphere> targets = projectionTargets(scene, pass == Pass::Caustic);
    maps.clear();
    std::vector<double> weights;
    for (const Light& light : lights) {
        if (opt.projectionMaps)
            maps.emplace_back(light, targets, opt.projectionResolution);
        else
            maps.push_back(ProjectionMap::all());
        // The RGB power measure is the channel average.
        weights.push_back(static_cast<double>(light.power().average()) * maps.back().powerScale());
    }
    if (pass == Pass::Caustic && targets.empty()) std::fill(weights.begin(), weights.end(), 0.0);
    int64_t total = pass == Pass::Global ? opt.globalPhotons : opt.causticPhotons;
    std::vector<int64_t> counts = splitPhotonBudget(total, weights);

    std::vector<LightPass> plan;
    for (size_t l = 0; l < lights.size(); ++l) {
        EmissionStats& es = pass == Pass::Global ? stats[l].global : stats[l].caustic;
        es.photonsEmitted = counts[l];
        es.cellsTotal = opt.projectionMaps ? maps[l].cellsTotal() : 0;
        es.cellsOccupied = opt.projectionMaps ? maps[l].cellsOccupied() : 0;
        if (counts[l] == 0) continue;
        // Jensen eq. 1, with the projection map's factor of eq. 2.
        es.photonPower = lights[l].power() * (maps[l].powerScale() / static_cast<float>(counts[l]));
        uint64_t stream = streamId(pass == Pass::Global ? 1 : 2, l);
        plan.push_back({&lights[l], &maps[l], counts[l], es.photonPower, stream});
    }
    return plan;
}

}  // namespace

PhotonTracingResult tracePhotons(const Scene& scene, const PhotonTracingOptions& opt) {
    PhotonTracingResult result;
    result.lights.resize(scene.lights().size());
    std::atomic<int64_t> depthLimited{0};
    std::vector<ProjectionMap> maps;
    for (Pass pass : {Pass::Global, Pass::Caustic}) {
        std::vector<LightPass> plan = planPass(scene, opt, pass, maps, result.lights);
        PassOutput out = tracePass(scene, plan, pass, opt, depthLimited);
        if (pass == Pass::Global) {
            result.global = std::move(out.photons);
            result.irradianceSites = std::move(out.sites);
        } else {
            result.caustic = std::move(out.photons);
        }
    }
    result.depthLimited = depthLimited;
    return result;
}

}  // namespace pm
