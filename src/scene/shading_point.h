// A surface hit seen from one direction: normals turned toward the viewer, the material, and
// the BSDF it makes there (src/material/bsdf.h), with the rays and light samples that leave it.
// Shared by the photon tracer, the camera pass, final gathering, SPPM and the path and light
// tracers.
#pragma once

#include "core/ray.h"
#include "core/rgb.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "material/bsdf.h"
#include "material/material.h"
#include "scene/light.h"
#include "scene/scene.h"

namespace pm {

class ShadingPoint {
  public:
    /// wo: unit direction from the surface toward the viewer (the camera side for Radiance,
    /// the light's side for Importance); rayMedium: the medium the arriving ray was in.
    /// hit must be a surface (hit.material >= 0), not a medium boundary.
    ShadingPoint(const Scene& scene, const SurfaceHit& hit, Vec3 wo, TransportMode mode,
                 int rayMedium = -1);

    /// The material seen here (a mix resolved to its component at this hit).
    const Material& material() const { return *material_; }
    const Bsdf& bsdf() const { return bsdf_; }
    /// A non-delta lobe: photons are stored here, estimates and direct light apply.
    bool scattersDiffusely() const { return bsdf_.has(LobeFlags::NonDelta); }
    /// A delta lobe: mirror or glass, followed by recursion or sampling.
    bool scattersSpecularly() const { return bsdf_.has(LobeFlags::Specular); }

    /// The non-delta BSDF for light arriving from wi toward wo (0 on the wrong side).
    RGB f(Vec3 wi) const { return bsdf_.f(wi); }
    /// The density with which the non-delta lobes sample wi.
    float pdf(Vec3 wi) const { return bsdf_.pdf(wi); }

    /// A ray leaving the surface in direction dir, offset to the side it points to.
    Ray spawn(Vec3 dir) const { return spawnRay(p, ng, dir, scene_->epsilon()); }
    /// The medium a ray leaving along dir is in: the shape's medium on that side if it is a
    /// boundary between media, else the arriving ray's.
    int mediumToward(Vec3 dir) const { return media_.toward(dir, front ? ng : -ng, rayMedium_); }
    /// The shadow ray toward a light sample: from the offset origin to the light point, ending
    /// just short of it. (Aimed from the offset origin, not along the sampled direction: at a
    /// grazing angle that ray would cross an area light's plane before its end, and the
    /// light's own quad would shadow it.)
    Ray shadowRay(const LightSample& ls) const;
    /// Samples direct light from `light` (two uniform numbers from rng) into ls. Returns
    /// |cos θ| at the shading normal, or 0 when the BSDF cannot scatter it toward wo (behind
    /// a reflecting surface, say) or it is occluded. In media, ls.radiance is scaled by the
    /// shadow ray's transmittance.
    float sampleVisibleLight(const Light& light, Rng& rng, LightSample& ls) const;
    /// Reflected direct light through the non-delta BSDF by one shadow-ray sample of one light
    /// chosen by the scene's light sampler (probability pmf ∝ power), L f |cos θ| / (p pmf),
    /// combined by multiple importance sampling (Veach's power heuristic) with one
    /// BSDF-sampled ray that finds the area and environment lights. The path tracer uses its
    /// own continuation ray as that sample instead (render/path_integrator.cpp). `kinds`
    /// restricts both strategies to those lobes (SPPM splits a hit's diffuse and glossy lobes).
    RGB directLight(Rng& rng, LobeFlags kinds = LobeFlags::NonDelta) const;

    Vec3 p;
    Vec3 wo;
    Vec3 ng;     ///< geometric normal on the viewer's side
    Vec3 ns;     ///< shading normal on the viewer's side
    bool front;  ///< the viewer is on the side the geometric normal points to (outside)

  private:
    const Scene* scene_;
    const Material* material_;
    Bsdf bsdf_;
    MediumInterface media_;
    int rayMedium_;
};

}  // namespace pm
