// The JSON scene file (docs/scene-format.md) -> SceneDescription. Every problem throws pm::Error
// at the file:line:column of the offending value; unknown keys become warnings.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene_description.h"

namespace pm {

/// Reads and parses a scene file. OBJ paths in it are relative to the file's directory.
/// Warnings ("file:line:col: unknown key 'foo' in shapes[2] (ignored)", ...) are appended to
/// `warnings` when it is not null.
SceneDescription loadScene(const std::filesystem::path& file, std::vector<std::string>* warnings);

/// Parses scene text. `fileName` names it in messages and in SceneDescription::source;
/// OBJ paths are relative to `baseDir`.
SceneDescription parseScene(std::string_view text, const std::string& fileName,
                            const std::filesystem::path& baseDir,
                            std::vector<std::string>* warnings);

}  // namespace pm
