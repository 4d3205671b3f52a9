#include "io/stats_json.h"

#include "io/atomic_file.h"

namespace pm {

namespace {

nlohmann::json emissionToJson(const EmissionStats& e) {
    return {
        {"photons_emitted", e.photonsEmitted},
        {"photon_power", {e.photonPower.r, e.photonPower.g, e.photonPower.b}},
        {"projection_cells_total", e.cellsTotal},
        {"projection_cells_occupied", e.cellsOccupied},
    };
}

}  // namespace

nlohmann::json statsToJson(const Stats& stats) {
    nlohmann::json lights = nlohmann::json::array();
    for (const LightStats& light : stats.lights) {
        nlohmann::json entry = emissionToJson(light.global);
        entry["caustic"] = emissionToJson(light.caustic);
        lights.push_back(std::move(entry));
    }
    nlohmann::json j = {
        {"lights", std::move(lights)},
        {"global_map",
         {{"photons", stats.globalMapPhotons}, {"near_camera", stats.globalNearCamera}}},
        {"caustic_map", {{"photons", stats.causticMapPhotons}}},
        {"irradiance_points", stats.irradiancePoints},
        {"photons_depth_limited", stats.photonsDepthLimited},
        {"invalid_photons", stats.invalidPhotons},
        {"invalid_samples", stats.invalidSamples},
        {"pixels_skipped", stats.pixelsSkipped},
        {"passes", stats.passes},
        {"times_s",
         {
             {"photon_tracing", stats.photonTracingSeconds},
             {"map_build", stats.mapBuildSeconds},
             {"precompute_irradiance", stats.irradianceSeconds},
             {"camera", stats.cameraSeconds},
             {"total", stats.totalSeconds},
         }},
        {"peak_memory_bytes", stats.peakMemoryBytes},
    };
    if (!stats.emissiveMedia.empty()) {
        nlohmann::json media = nlohmann::json::array();
        for (const MediumEmissionStats& m : stats.emissiveMedia) {
            nlohmann::json entry = emissionToJson(m.emission.global);
            entry["caustic"] = emissionToJson(m.emission.caustic);
            entry["medium"] = m.medium;
            media.push_back(std::move(entry));
        }
        j["emissive_media"] = std::move(media);
    }
    if (stats.sppmPhotons > 0)
        j["sppm_photons"] = {{"emitted", stats.sppmPhotons},
                             {"reached_visible_points", stats.sppmPhotonsInView}};
    return j;
}

void writeStatsJson(const std::filesystem::path& path, const Stats& stats) {
    writeFileAtomically(path, statsToJson(stats).dump(2) + "\n");
}

}  // namespace pm
