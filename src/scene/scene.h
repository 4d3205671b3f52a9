// The immutable scene: geometry in Embree 3, materials, lights and camera. Built once from a
// SceneDescription; read-only afterwards, so every later stage shares it across threads.
#pragma once

#include <embree3/rtcore.h>

#include <memory>
#include <vector>

#include "core/bounds.h"
#include "core/ray.h"
#include "core/rng.h"
#include "core/vec2.h"
#include "material/material.h"
#include "scene/alpha_mask.h"
#include "scene/camera.h"
#include "scene/emissive_region.h"
#include "scene/light.h"
#include "scene/light_sampler.h"
#include "scene/render_settings.h"
#include "scene/scene_description.h"

namespace pm {

/// What a ray hit.
struct SurfaceHit {
    float t = 0;
    Vec3 p;   ///< hit point
    Vec3 ng;  ///< unit geometric normal, as the primitive is wound (not flipped)
    Vec3 ns;  ///< unit shading normal, on the same side as ng
    int material = -1;
    int emitter = -1;  ///< area light index when the surface is a light, else -1
    // The surface's derivatives below are computed only in a scene that reads them
    // (Scene::readsSurfaceDerivatives()), else left zero: every photon hit would pay for them.
    Vec2 uv;  ///< texture coordinates of the surface at p
    /// ∂p/∂u and ∂p/∂v of the surface (world space, not normalised): the texture's axes on
    /// it; ∂p/∂u is also the tangent the shading frame's x follows, along which anisotropic
    /// roughness has α_x.
    Vec3 dpdu, dpdv;
    /// The shading tangents (pbrt-v4's shading.dpdu, dpdv): dpdu made perpendicular to ns and
    /// ns × that where the mesh has vertex normals, else dpdu and dpdv.
    Vec3 shadingDpdu, shadingDpdv;
    MediumInterface media;
};

/// What the spheres' Embree callbacks read: the spheres and the textures of their alpha.
struct SphereGeometry {
    const std::vector<Sphere>* spheres;
    const TextureSet* textures;
};

/// Which shapes a ray query sees.
enum class Hits : unsigned {
    Surfaces = 1,               ///< shapes with a material
    SurfacesAndBoundaries = 3,  ///< also the medium boundaries of material "none"
};

/// A ray leaving a surface point p (geometric normal ng) along dir, its origin moved by eps to
/// the side dir points to, against self-intersection.
inline Ray spawnRay(Vec3 p, Vec3 ng, Vec3 dir, float eps) {
    return Ray{p + ng * (dot(dir, ng) > 0 ? eps : -eps), dir, 0.0f};
}

/// Where a shape of the scene came from, per Embree geometry id of the world or of a
/// prototype.
struct GeometryInfo {
    int material = -1;
    int emitter = -1;
    int mesh = -1;      ///< index into the world's or the prototype's meshes, or -1
    int sphere = -1;    ///< 0 for the spheres' user geometry, else -1
    int instance = -1;  ///< for an instance in the world: index into instances(), else -1
};

class Scene {
  public:
    explicit Scene(SceneDescription desc);
    ~Scene();
    Scene(const Scene&) = delete;
    Scene& operator=(const Scene&) = delete;

    /// Closest hit along the ray within [tnear, tfar]: a surface, or with
    /// Hits::SurfacesAndBoundaries also a medium boundary (hit.material -1). A ray Embree
    /// cannot trace (NaN, infinite or beyond ±kMaxRayComponent: core/ray.h traceable()) is a
    /// miss.
    bool intersect(const Ray& ray, SurfaceHit& hit, Hits hits = Hits::Surfaces) const;
    /// True if a surface blocks the ray within [tnear, tfar] (boundaries do not), and for a
    /// ray Embree cannot trace: no light is let through along it.
    bool occluded(const Ray& ray) const;

    /// The first surface along the ray, crossing the medium boundaries on the way. `medium`
    /// is the ray's medium at its origin, and on return the one at the hit (or where the ray
    /// ends); T the transmittance of the media crossed up to there (exact in homogeneous media,
    /// an unbiased estimate in grids). hit.t is along the ray as given. Without media: T = 1.
    bool intersect(const Ray& ray, int& medium, Rng& rng, SurfaceHit& hit, RGB& T) const;
    /// The transmittance along a shadow ray that starts in `medium`: 0 if a surface blocks
    /// it, else the media's transmittance over the stretches between the boundaries it
    /// crosses. Without media: 1 or 0, by occluded().
    RGB transmittance(const Ray& ray, int medium, Rng& rng) const;

    /// Participating media (SceneDescription::media), and where the camera and the lights are.
    const std::vector<Medium>& media() const { return desc_.media; }
    bool hasMedia() const { return !desc_.media.empty(); }
    int cameraMedium() const { return desc_.cameraMedium; }
    /// The emissive media that send photons, each from the box of the shapes it fills.
    const std::vector<EmissiveRegion>& emissiveRegions() const { return emissiveRegions_; }
    /// The medium p is in, by the first medium boundary along a fixed direction from p (the
    /// side of it that faces p); -1 if no boundary is there.
    int enclosingMedium(Vec3 p) const;
    /// The Embree device the scene is built on, for other Embree scenes beside it.
    RTCDevice device() const { return device_; }
    int lightMedium(size_t light) const {
        return light < desc_.lightMedia.size() ? desc_.lightMedia[light] : -1;
    }

    const Bounds3& bounds() const { return bounds_; }
    const Camera& camera() const { return camera_; }
    const RenderSettings& settings() const { return desc_.render; }
    /// The pixel filter of settings().filter.
    const PixelFilter& filter() const { return filter_; }
    const std::vector<Material>& materials() const { return desc_.materials; }
    const TextureSet& textures() const { return desc_.textures; }
    const std::vector<Light>& lights() const { return desc_.lights; }
    /// Picks the light a shading point samples for direct light.
    const LightSampler& lightSampler() const { return lightSampler_; }
    /// Index of the environment light in lights(), or -1.
    int environmentIndex() const { return environment_; }
    /// Some light is not a delta light: a BSDF-sampled ray can find it (MIS applies).
    bool hasFindableLights() const { return findableLights_; }
    /// Some texture, anisotropic material or emission image reads a hit's uv and ∂p/∂u, ∂p/∂v.
    bool readsSurfaceDerivatives() const { return surfaceDerivatives_; }
    /// The environment light, seen by every ray that leaves the scene; nullptr if none.
    const Light* environment() const {
        return environment_ < 0 ? nullptr : &desc_.lights[static_cast<size_t>(environment_)];
    }
    const std::vector<TriangleMesh>& meshes() const { return desc_.meshes; }
    const std::vector<Sphere>& spheres() const { return desc_.spheres; }
    /// Shapes kept once and placed by instances (not in meshes() or spheres()).
    const std::vector<Prototype>& prototypes() const { return desc_.prototypes; }
    const std::vector<Instance>& instances() const { return desc_.instances; }
    /// The box of each shape of prototype i in its own space: its meshes, then its spheres.
    const std::vector<Bounds3>& prototypeShapeBounds(size_t i) const { return shapeBounds_[i]; }
    const std::string& source() const { return desc_.source; }
    /// Scale for ray offsets against self-intersection, from the scene's extent.
    float epsilon() const { return epsilon_; }

  private:
    SceneDescription desc_;
    Camera camera_;
    PixelFilter filter_;
    Bounds3 bounds_;
    float epsilon_ = 1e-4f;
    int environment_ = -1;  ///< index into lights(), or -1
    LightSampler lightSampler_;
    std::vector<EmissiveRegion> emissiveRegions_;
    bool findableLights_ = false;
    bool surfaceDerivatives_ = true;
    /// The Embree scene of the world or of one prototype, and what its geometry ids are.
    struct Group {
        RTCScene scene = nullptr;
        std::vector<GeometryInfo> geometry;
        /// What the alpha filters and the sphere callbacks read (Embree keeps the pointers).
        std::vector<std::unique_ptr<AlphaMesh>> alphaMeshes;
        std::unique_ptr<SphereGeometry> spheres;
    };
    /// The geometry attached, not yet committed.
    Group buildGroup(const std::vector<TriangleMesh>& meshes, const std::vector<Sphere>& spheres);
    void release();
    /// Throws unless bounds_ and the camera lie within kMaxCoordinate (scene/coordinate_limit.h).
    void checkCoordinateLimit() const;
    /// The largest |component| of a ray origin of this scene: its box, the camera's lens, the
    /// discs directional and environment photons start from (Light::emit).
    float rayReach() const;
    /// Throws unless Embree can invert each instance's transform in single precision and
    /// carry this scene's rays into its object's space within what it traces.
    void checkInstanceTransforms() const;

    RTCDevice device_ = nullptr;
    Group world_;
    std::vector<Group> prototypes_;
    std::vector<Affine3> toObject_;  ///< per instance: the inverse of its toWorld
    std::vector<std::vector<Bounds3>> shapeBounds_;
};

}  // namespace pm
