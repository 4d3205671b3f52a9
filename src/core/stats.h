// Statistics as data: each stage fills its part; --stats writes them as JSON, tests read them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/rgb.h"

namespace pm {

/// Emission figures of one light for one photon map's pass.
struct EmissionStats {
    int64_t photonsEmitted = 0;  ///< n_e: every photon shot, hit or miss (eq. 1)
    RGB photonPower;             ///< power of each emitted photon, W per channel (eq. 2)
    int cellsTotal = 0;          ///< projection-map cells (0 without projection map)
    int cellsOccupied = 0;       ///< cells through which photons were shot
};

struct LightStats {
    EmissionStats global;   ///< photons for the global map
    EmissionStats caustic;  ///< photons for the caustic map
};

/// The same for an emissive medium's photons (scene/emissive_region.h).
struct MediumEmissionStats {
    std::string medium;  ///< its name
    LightStats emission;
};

struct Stats {
    std::vector<LightStats> lights;
    std::vector<MediumEmissionStats> emissiveMedia;  ///< one per emissive region, in scene order
    int64_t globalMapPhotons = 0;
    /// Of them, those within the estimate radius of a point where the camera looks (camera
    /// paths' first three non-specular hits: photon/emission_pilot.h).
    int64_t globalNearCamera = 0;
    int64_t causticMapPhotons = 0;
    /// SPPM: the photons this run's passes emitted, and those whose deposits reached a visible
    /// point (photon path visibility: what guided emission raises).
    int64_t sppmPhotons = 0, sppmPhotonsInView = 0;
    int64_t photonsDepthLimited = 0;
    /// Photons whose power came out NaN or infinite: dropped, not stored (nor splatted).
    int64_t invalidPhotons = 0;
    /// Camera samples (or light-tracer splats) that came out NaN or infinite: dropped.
    int64_t invalidSamples = 0;
    /// Pixels left black because the render was interrupted before their tile started.
    int64_t pixelsSkipped = 0;
    double photonTracingSeconds = 0;
    double mapBuildSeconds = 0;
    double irradianceSeconds = 0;  ///< precomputing irradiance (Christensen)
    int64_t irradiancePoints = 0;  ///< sites with precomputed irradiance
    double cameraSeconds = 0;
    int passes = 1;  ///< progressive passes averaged into the image
    double totalSeconds = 0;
    size_t peakMemoryBytes = 0;
};

}  // namespace pm
