// Render parameters: read from the scene's "render" block, overridden by the command line.
#pragma once

#include <cstdint>

namespace pm {

enum class RenderMode {
    Photons,  ///< global map seen directly at the first diffuse hit
    Full,     ///< Jensen's two passes: direct + specular + caustic map + final gathering
};

struct RenderSettings {
    int64_t photons = 200000;         ///< photons emitted for the global map
    int64_t causticPhotons = 100000;  ///< photons emitted toward specular objects, caustic map
    int k = 100;                      ///< photons per radiance estimate
    float maxRadius = 0.1f;           ///< largest search radius of an estimate (scene units)
    int spp = 4;                      ///< jittered camera samples per pixel
    int gatherRays = 64;              ///< final-gathering rays per diffuse camera hit
    RenderMode mode = RenderMode::Full;
    bool projectionMaps = true;
    int projectionResolution = 64;  ///< cells per side of each projection map
    int maxDepth = 64;              ///< guard on path length; kills are counted
    uint64_t seed = 0;
    float exposure = 0.0f;    ///< stops applied before PNG encoding
    bool coneFilter = false;  ///< cone filter (Jensen) on the caustic estimate
    /// Final gathering looks up irradiance precomputed at every 4th global photon
    /// (Christensen 1999) instead of estimating at each gather ray.
    bool precomputeIrradiance = true;
};

}  // namespace pm
