// SPPM checkpoints: the whole progressive state (render/sppm.h) with what a later process needs
// to continue it bit for bit: the scene file, a hash of every file the scene was read from, and
// every setting the passes depend on. Binary, little-endian, with magic, version and a CRC-32;
// written atomically. The layout is in docs/sppm.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "render/sppm.h"
#include "scene/scene_description.h"

namespace pm {

/// The settings SPPM's passes and its image file depend on, as the first run resolved them.
struct SppmCheckpointSettings {
    int width = 0, height = 0;
    uint64_t seed = 0;
    int maxDepth = 0;
    bool projectionMaps = true;
    int projectionResolution = 0;
    int64_t photonsPerPass = 0;
    float alpha = 0;
    float initialRadius = 0;   ///< resolved (the default rule applied)
    int targetPasses = 0;      ///< the run's pass target (resume's default)
    double targetSeconds = 0;  ///< the run's time budget, 0 for none (resume's default)
    float exposure = 0;
    bool guideEmission = false;
    bool operator==(const SppmCheckpointSettings&) const = default;

    /// A scene's camera and settings, with the initial radius SPPM resolved.
    static SppmCheckpointSettings of(const CameraDesc& camera, const RenderSettings& render,
                                     float initialRadius, int targetPasses, double targetSeconds);
    /// Sets them on a scene description loaded from the scene file (integrator: sppm).
    void applyTo(SceneDescription& desc) const;
};

/// A file a scene was read from, and the fnv1a64 of its bytes when the checkpoint was written.
struct SceneInput {
    std::string path;  ///< absolute, or "<built-in cornell-box.json>"
    uint64_t hash = 0;
    bool operator==(const SceneInput&) const = default;
};

struct SppmCheckpoint {
    std::string scenePath;           ///< absolute; empty for the built-in scene
    std::vector<SceneInput> inputs;  ///< SceneDescription::inputs, hashed
    std::string output;              ///< the image path of the run
    SppmCheckpointSettings settings;
    SppmState state;
};

/// 64-bit FNV-1a (Fowler, Noll, Vo) of bytes: tells one scene text from another.
uint64_t fnv1a64(std::string_view bytes);
/// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320) of bytes: detects corruption.
uint32_t crc32(std::string_view bytes);

/// The files (SceneDescription::inputs) with their hashes, read again now. Throws pm::Error
/// naming a file that can no longer be read.
std::vector<SceneInput> hashSceneInputs(const std::vector<std::filesystem::path>& files);
/// Refuses to resume (pm::Error at `checkpoint`) when the scene is read from other files than it
/// was, or one of them has changed since; names the first such file.
void checkSceneInputs(const std::filesystem::path& checkpoint,
                      const std::vector<SceneInput>& recorded, const std::vector<SceneInput>& now);

/// Writes the checkpoint atomically (io/atomic_file.h). Throws pm::Error naming path.
void writeCheckpoint(const std::filesystem::path& path, const SppmCheckpoint& checkpoint);
/// Reads and validates a checkpoint: magic, version, sizes and checksum. Throws pm::Error naming
/// path and the problem (not a checkpoint, other version, truncated, corrupted); nothing of a
/// refused file is returned.
SppmCheckpoint readCheckpoint(const std::filesystem::path& path);

}  // namespace pm
