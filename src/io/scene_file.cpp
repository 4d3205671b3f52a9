#include "io/scene_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/error.h"
#include "default_scene.h"
#include "io/pbrt/pbrt_scene.h"
#include "io/scene_json.h"
#include "scene/emissive_region.h"

namespace pm {

bool isPbrtFile(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext == ".pbrt";
}

SceneDescription loadSceneFile(const std::string& path, std::vector<std::string>* warnings,
                               bool strict) {
    if (path.empty())
        return parseScene(kDefaultSceneJson, kBuiltInSceneName, std::filesystem::current_path(),
                          warnings);
    // A directory opens as an empty stream and would read as "invalid JSON".
    if (std::filesystem::is_directory(path))
        throw Error(FileLoc{path}, "is a directory, not a scene file");
    SceneDescription desc =
        isPbrtFile(path) ? loadPbrtScene(path, warnings, strict) : loadScene(path, warnings);
    if (warnings)
        for (const std::string& w : emissionWarnings(desc))
            warnings->push_back(FileLoc{path}.str() + ": " + w);
    return desc;
}

}  // namespace pm
