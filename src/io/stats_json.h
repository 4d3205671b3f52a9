// Render statistics as JSON (the --stats file); keys and units in docs/output-formats.md.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/stats.h"

namespace pm {

/// The stats file's document: lights (global-pass figures with a nested "caustic" object),
/// global_map, caustic_map, photons_depth_limited, times_s, peak_memory_bytes.
nlohmann::json statsToJson(const Stats& stats);

/// Writes statsToJson(stats), indented, atomically to path; throws pm::Error naming path.
void writeStatsJson(const std::filesystem::path& path, const Stats& stats);

}  // namespace pm
