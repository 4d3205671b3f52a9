// The photon-tracing pass: emission (eqs. 1, 2), Russian roulette at every hit (seed), storage
// at diffuse hits into the global and caustic photon lists.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/stats.h"
#include "photon/emission_pilot.h"
#include "photon/irradiance_map.h"
#include "photon/photon.h"
#include "photon/photon_walk.h"
#include "photon/projection_map.h"

namespace pm {

class Cluster;
class Scene;

/// What tracePhotons plans for each pass (global, caustic) and can reuse on later calls: the
/// projection maps, the emission guides its pilot sets, and the per-light shares. A progressive
/// render keeps one for all its passes, which differ only in their seed (render/progressive.h):
/// the guides of the first pass's pilot then serve every pass, each unbiased (the photons carry
/// the weights of the density they were drawn from), without a pilot per pass.
struct EmissionPlan {
    struct Pass {
        bool ready = false;
        std::vector<ProjectionMap> maps;
        std::vector<EmissionGuide> guides;
        std::vector<PhotonEmitter> emitters;  ///< point into maps, guides and the scene's lights
        std::vector<EmissionStats> stats;     ///< per light: this pass's part of LightStats
    };
    std::array<Pass, 2> passes;
};

struct PhotonTracingOptions {
    int64_t globalPhotons = 0;   ///< photons emitted for the global map (all lights together)
    int64_t causticPhotons = 0;  ///< photons emitted toward specular objects, caustic map
    bool projectionMaps = true;
    int projectionResolution = 64;
    int maxDepth = 64;
    uint64_t seed = 0;
    /// Every n-th photon stored in the global map also becomes a site for precomputed
    /// irradiance (Christensen: n = 4); 0 for none.
    int irradianceStride = 0;
    /// Where the camera looks (photon/emission_pilot.h): the stored global photons near it are
    /// counted; with guideEmission, a pilot of an eighth of each pass's photons guides where
    /// the pass emits. nullptr: neither.
    const ImportanceIndex* importance = nullptr;
    /// Emission cells for a guide (planPhotonPass gives the environment direction cells; SPPM
    /// guides from its own passes' photons), and the pilot when `importance` is set.
    bool guideEmission = false;
    /// Planned on the first call and reused after it; nullptr: planned at every call.
    EmissionPlan* plan = nullptr;
};

struct PhotonTracingResult {
    std::vector<Photon> global;   ///< every diffuse hit of the global pass
    std::vector<Photon> caustic;  ///< diffuse hits after one or more specular bounces only
    std::vector<SurfacePoint> irradianceSites;  ///< every irradianceStride-th global photon
    /// Scattering events in media after at least one bounce or scattering (both passes: L S+ V
    /// from the caustic pass when it runs), for the volume photon map.
    std::vector<Photon> volume;
    std::vector<LightStats> lights;  ///< per light, then per emissive region (emissionStats)
    int64_t depthLimited = 0;        ///< paths the depth guard ended
    int64_t invalidPhotons = 0;      ///< hits whose power came out NaN or infinite: not stored
    int64_t globalNearCamera = 0;    ///< global photons within the importance radius of a point
};

/// Traces both passes on all cores. The result depends on the seed only, not on the number of
/// threads: each photon draws from its own random stream and blocks are joined in order.
/// With a `cluster` of several ranks, each rank traces a contiguous run of the blocks and the
/// stored photons are gathered in rank order: every rank returns what one process would,
/// bit for bit (n_e per light is the whole budget's, eq. 1).
PhotonTracingResult tracePhotons(const Scene& scene, const PhotonTracingOptions& options,
                                 const Cluster* cluster = nullptr);

/// The per-light shares of one pass: projection maps (into `maps`, which the result points
/// into), budget split by the power each light sends toward its targets (so that all photons
/// carry about the same power), and the photon power of eqs. 1 and 2; fills the pass's part of
/// `stats` (one per light, then one per emissive region: emitterStatsSlots; resized to that).
/// Photon i of share e draws from Rng(options.seed, streamId(e.stream, i)). `cells`, when given
/// (one slot per light), keeps each light's ProjectionCells for the other pass: the two passes'
/// maps differ only in their targets. The entries planPhotonPass fills: the scene's lights and its
/// emissive regions.
size_t emitterStatsSlots(const Scene& scene);
/// Stats::lights and Stats::emissiveMedia from planPhotonPass's figures.
void setEmissionStats(const Scene& scene, const std::vector<LightStats>& figures, Stats& stats);

std::vector<PhotonEmitter> planPhotonPass(
    const Scene& scene, const PhotonTracingOptions& options, PhotonPass pass,
    std::vector<ProjectionMap>& maps, std::vector<LightStats>& stats,
    std::vector<std::optional<ProjectionCells>>* cells = nullptr);

}  // namespace pm
