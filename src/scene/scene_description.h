// Everything a scene file says, as plain data: the parser's output and the Scene's input.
#pragma once

#include <string>
#include <vector>

#include "scene/camera.h"
#include "scene/light.h"
#include "scene/material.h"
#include "scene/render_settings.h"
#include "scene/shape.h"

namespace pm {

struct SceneDescription {
    std::string source;  ///< file the scene came from (for messages), or "<built-in>"
    CameraDesc camera;
    RenderSettings render;
    std::vector<Material> materials;
    std::vector<TriangleMesh> meshes;
    std::vector<Sphere> spheres;
    std::vector<Light> lights;
};

}  // namespace pm
