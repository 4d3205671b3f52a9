// pbrt-v4 scene files -> SceneDescription (docs/pbrt-support.md: what is read, approximated
// or refused). Errors throw pm::Error at file:line:column; whatever is not honoured becomes a
// warning in `warnings` (as the JSON parser's), or an error when `strict`.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene_description.h"

namespace pm {

/// Reads a .pbrt file and everything it Includes or Imports (relative to the including file).
SceneDescription loadPbrtScene(const std::filesystem::path& file,
                               std::vector<std::string>* warnings, bool strict = false);

/// Parses pbrt text named `fileName` in messages; Include paths are relative to `baseDir`.
SceneDescription parsePbrtScene(std::string_view text, const std::string& fileName,
                                const std::filesystem::path& baseDir,
                                std::vector<std::string>* warnings, bool strict = false);

}  // namespace pm
