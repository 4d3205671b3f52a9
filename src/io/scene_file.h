// A scene from a file by its extension (JSON, or pbrt-v4 for .pbrt), or the built-in Cornell box:
// what `photonmap render SCENE`, `photonmap resume` and Python's photonmap.load read.
#pragma once

#include <string>
#include <vector>

#include "scene/scene_description.h"

namespace pm {

/// The name errors and checkpoints give the built-in scene (scenes/cornell-box.json).
inline constexpr const char* kBuiltInSceneName = "<built-in cornell-box.json>";

/// Whether `path` names a pbrt-v4 file (extension .pbrt, any case).
bool isPbrtFile(const std::string& path);

/// Loads `path` (the built-in scene when empty; a relative path from the working directory),
/// adding what it ignores to `warnings`; `strict`: pbrt files refuse what they would ignore.
/// Throws pm::Error naming the file and place of the problem.
SceneDescription loadSceneFile(const std::string& path, std::vector<std::string>* warnings,
                               bool strict = false);

}  // namespace pm
