// A surface hit seen from one direction: normals turned toward the viewer, the material, the
// specular branches (Fresnel-weighted) and the non-delta BRDF (diffuse + glossy) with its
// samplers, shared by the photon tracer, the camera pass, final gathering and the path tracer.
#pragma once

#include "core/ray.h"
#include "core/rgb.h"
#include "core/rng.h"
#include "scene/light.h"
#include "scene/material.h"
#include "scene/scene.h"

namespace pm {

/// One specular continuation: the direction and the factor on the radiance it brings back.
struct SpecularBranch {
    Vec3 direction;
    RGB weight;  ///< s (+ F t) for reflection, (1 − F) t for refraction, divided by any pdf
};

/// A sampled direction of a non-delta lobe.
struct LobeSample {
    Vec3 direction;
    RGB weight;  ///< f cos θ / pdf; 0 below the surface
    float pdf = 0;
};

/// What a path carries (Veach's thesis, ch. 5): camera paths carry radiance, which refraction
/// scales by (η_i / η_t)², being compressed into a narrower cone; photon paths carry
/// importance's adjoint, power, which refraction does not scale.
enum class TransportMode { Radiance, Importance };

class ShadingPoint {
  public:
    /// wo: unit direction from the surface toward the viewer (the camera side for Radiance,
    /// the light's side for Importance).
    ShadingPoint(const Scene& scene, const SurfaceHit& hit, Vec3 wo, TransportMode mode);

    const Material& material() const { return *material_; }
    const LocalCoefficients& coefficients() const { return coef_; }

    /// Mirror reflection and refraction with their weights (weight 0 when absent). In Radiance
    /// mode refraction's weight carries the factor (η_wo / η_wt)² (pbrt-v4's DielectricBxDF).
    SpecularBranch reflection() const;
    SpecularBranch refraction() const;
    /// One of the two, chosen with probability proportional to its mean weight.
    SpecularBranch sampleSpecular(float u) const;

    /// The non-delta BRDF toward wo: d / π + f_glossy(wi, wo) (0 for wi below the surface).
    RGB f(Vec3 wi) const;
    /// The glossy lobe alone, sampled about the mirror direction; weight per unit g (multiply by
    /// g): (n + 2) / (n + 1) cos θ.
    LobeSample sampleGlossy(float u1, float u2) const;
    /// The diffuse + glossy mixture: lobe chosen by u with probability proportional to its mean
    /// coefficient, then cosine or Phong sampled; pdf is the mixture's (pdf(dir)), weight
    /// f(dir) cos θ / pdf.
    LobeSample sampleDiffuseGlossy(float u, float u1, float u2) const;
    /// The mixture pdf of sampleDiffuseGlossy (solid angle).
    float pdf(Vec3 wi) const;

    /// A ray leaving the surface in direction dir, offset to the side it points to.
    Ray spawn(Vec3 dir) const;
    /// The shadow ray toward a light sample: from the offset origin to the light point, ending
    /// just short of it. (Aimed from the offset origin, not along the sampled direction: at a
    /// grazing angle that ray would cross an area light's plane before its end, and the
    /// light's own quad would shadow it.)
    Ray shadowRay(const LightSample& ls) const;
    /// Samples direct light from `light` (two uniform numbers from rng) into ls. Returns cos θ
    /// at the shading normal, or 0 when the sample lies behind the surface or is occluded.
    float sampleVisibleLight(const Light& light, Rng& rng, LightSample& ls) const;
    /// Reflected direct light by one shadow-ray sample per light through the non-delta BRDF:
    /// Σ L f cos θ / p.
    RGB sampleDirectLight(Rng& rng) const;

    Vec3 p;
    Vec3 wo;
    Vec3 ng;     ///< geometric normal on the viewer's side
    Vec3 ns;     ///< shading normal on the viewer's side
    bool front;  ///< the viewer is on the side the geometric normal points to (outside)

  private:
    const Scene* scene_;
    const Material* material_;
    TransportMode mode_;
    LocalCoefficients coef_;
};

}  // namespace pm
