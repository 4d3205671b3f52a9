// Everything a scene file says, as plain data: the parser's output and the Scene's input.
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "core/affine.h"
#include "core/error.h"
#include "material/material.h"
#include "medium/medium.h"
#include "scene/camera.h"
#include "scene/light.h"
#include "scene/render_settings.h"
#include "scene/shape.h"
#include "texture/texture.h"

namespace pm {

/// Shapes defined once in a space of their own (pbrt's ObjectBegin/End) and placed by
/// instances: Embree builds one BVH of them, shared by every instance.
struct Prototype {
    std::string name;
    std::vector<TriangleMesh> meshes;  ///< emitter -1: instances are no lights
    std::vector<Sphere> spheres;       ///< emitter -1
};

/// The box around a prototype's shapes, in its own space.
inline Bounds3 boundsOf(const Prototype& prototype) {
    Bounds3 b;
    for (const TriangleMesh& m : prototype.meshes) b.extend(boundsOf(m));
    for (const Sphere& s : prototype.spheres) b.extend(boundsOf(s));
    return b;
}

/// A prototype placed in the world.
struct Instance {
    int prototype = -1;  ///< index into SceneDescription::prototypes
    Affine3 toWorld;     ///< prototype space → world; invertible
    FileLoc loc = {};    ///< where the scene file places it (for the Scene's messages), if known
};

struct SceneDescription {
    std::string source;  ///< file the scene came from (for messages), or "<built-in>"
    /// Every file the scene was read from, in the order read: the scene file, its Includes,
    /// meshes, MTL libraries, images. What an SPPM checkpoint checks before resuming.
    std::vector<std::filesystem::path> inputs;
    CameraDesc camera;
    RenderSettings render;
    std::vector<Material> materials;
    TextureSet textures;  ///< what the materials' parameters look up
    std::vector<TriangleMesh> meshes;
    std::vector<Sphere> spheres;
    std::vector<Prototype> prototypes;
    std::vector<Instance> instances;
    std::vector<Light> lights;
    /// Participating media, named by the shapes' MediumInterface, the camera and the lights.
    std::vector<Medium> media;
    int cameraMedium = -1;  ///< the medium the camera is in, -1 for none

    /// Something gives light: a light, or a medium that emits.
    bool emits() const {
        return !lights.empty() ||
               std::any_of(media.begin(), media.end(), [](const Medium& m) { return m.emits(); });
    }
    /// Per light: the medium its photons start in (-1: none); empty: none for every light.
    std::vector<int> lightMedia;
};

}  // namespace pm
