#include "scene/shading_point.h"

#include <algorithm>
#include <cmath>

#include "core/frame.h"
#include "core/sampling.h"
#include "material/bump.h"

namespace pm {
namespace {

/// Where the hit's textures are looked up: filtered over the pixel footprint the camera gives
/// this point (the same for every path that reaches it: Camera::footprint).
TextureContext textureContext(const Scene& scene, const SurfaceHit& hit, Vec3 wo) {
    TextureContext ctx;
    ctx.p = hit.p;
    ctx.n = hit.ng;
    ctx.wo = wo;
    ctx.uv = hit.uv;
    if (!scene.textures().empty()) {
        Vec3 dpdx, dpdy;
        scene.camera().footprint(hit.p, hit.ng, scene.settings().spp, dpdx, dpdy);
        ctx.setFootprint(dpdx, dpdy, hit.dpdu, hit.dpdv);
    }
    return ctx;
}

}  // namespace

ShadingPoint::ShadingPoint(const Scene& scene, const SurfaceHit& hit, Vec3 wo_, TransportMode mode,
                           int rayMedium)
    : p(hit.p),
      wo(wo_),
      ng(dot(wo_, hit.ng) > 0 ? hit.ng : -hit.ng),
      ns(dot(wo_, hit.ng) > 0 ? hit.ns : -hit.ns),
      front(dot(wo_, hit.ng) > 0),
      scene_(&scene),
      material_(nullptr),
      bsdf_(Frame(ns), ng, wo, mode),
      media_(hit.media),
      rayMedium_(rayMedium) {
    const TextureSet& textures = scene.textures();
    const TextureContext ctx = textureContext(scene, hit, wo);
    material_ = &resolveMaterial(scene.materials(), hit.material, ctx, textures);
    ShadingGeometry shading{hit.ns, hit.shadingDpdu, hit.shadingDpdv};
    // A bump or normal map bends the shading normal (and its tangents).
    const bool bumped = material_->bumped();
    if (bumped) {
        shading = material_->normalMap >= 0
                      ? normalMap(textures.image(material_->normalMap), hit.uv, shading, hit.ng)
                      : bumpMap(textures, material_->displacement, ctx, shading, hit.ng);
        ns = front ? shading.n : -shading.n;
    }
    // An isotropic BSDF is the same in every frame about ns: only anisotropic roughness needs
    // the tangent (pbrt-v4's shading ∂p/∂u), and the other frames stay as they were.
    if (material_->anisotropic())
        bsdf_ = Bsdf(Frame(ns, shading.dpdu), ng, wo, mode);
    else if (bumped)
        bsdf_ = Bsdf(Frame(ns), ng, wo, mode);
    material_->addLobes(bsdf_, front, ctx, textures);
}

Ray ShadingPoint::shadowRay(const LightSample& ls) const {
    float eps = scene_->epsilon();
    Vec3 o = p + ng * (dot(ls.wi, ng) > 0 ? eps : -eps);
    if (!std::isfinite(ls.dist)) return Ray{o, ls.wi, 0.0f};  // directional light
    Vec3 d = p + ls.wi * ls.dist - o;
    float len = length(d);
    return Ray{o, d / len, 0.0f, len - eps};
}

float ShadingPoint::sampleVisibleLight(const Light& light, Rng& rng, LightSample& ls) const {
    float u1 = rng.uniform(), u2 = rng.uniform();
    if (!light.sampleLi(p, u1, u2, ls)) return 0.0f;
    // Light from behind reaches wo only through a transmitting lobe.
    const bool behind = dot(ls.wi, ng) <= 0;
    if (behind && !any(bsdf_.flags(), LobeFlags::Transmission)) return 0.0f;
    float cosTheta = std::abs(dot(ls.wi, ns));
    if (!(cosTheta > 0)) return 0.0f;
    if (!scene_->hasMedia()) return scene_->occluded(shadowRay(ls)) ? 0.0f : cosTheta;
    const RGB T = scene_->transmittance(shadowRay(ls), mediumToward(ls.wi), rng);
    if (T.isBlack()) return 0.0f;
    ls.radiance *= T;
    return cosTheta;
}

RGB ShadingPoint::directLight(Rng& rng, LobeFlags kinds) const {
    RGB L;
    // The light strategy: the lights the scene's light sampler picks, one sample each.
    scene_->lightSampler().forEachSample(rng.uniform(), [&](int index, float pmf) {
        const Light& light = scene_->lights()[static_cast<size_t>(index)];
        LightSample ls;
        const float cosTheta = sampleVisibleLight(light, rng, ls);
        const RGB f = cosTheta > 0 ? bsdf_.f(ls.wi, kinds) : RGB(0.0f);
        if (f.isBlack()) return;
        // A BSDF-sampled ray can find a light that is not a delta light.
        const float w =
            light.isDelta() ? 1.0f : powerHeuristic(pmf * ls.pdf, bsdf_.pdf(ls.wi, kinds));
        L += ls.radiance * f * (cosTheta * w / pmf);
    });
    if (!scene_->hasFindableLights()) return L;
    // The BSDF strategy: one sample of the non-delta lobes; the light it finds, if any, with
    // the power heuristic against that light's own sampling.
    const float ul = rng.uniform(), uc = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
    std::optional<LobeSample> s = bsdf_.sample(kinds, ul, uc, Vec2(u1, u2));
    if (!s || s->weight.isBlack() || !(s->pdf > 0)) return L;
    const LightSampler& sampler = scene_->lightSampler();
    SurfaceHit hit;
    int medium = mediumToward(s->wi);
    RGB T;  // the media's transmittance along the way (1 without media)
    if (!scene_->intersect(spawn(s->wi), medium, rng, hit, T)) {
        if (const Light* env = scene_->environment()) {
            const float lightPdf =
                sampler.pmf(scene_->environmentIndex()) * env->pdfLi(p, s->wi, s->wi);
            L += s->weight * T * env->emittedRadiance(s->wi, s->wi) *
                 powerHeuristic(s->pdf, lightPdf);
        }
        return L;
    }
    if (hit.emitter < 0) return L;
    const Light& light = scene_->lights()[static_cast<size_t>(hit.emitter)];
    const RGB Le = light.emittedRadiance(-s->wi, hit.ng, hit.uv);
    if (!Le.isBlack()) {
        const float lightPdf = sampler.pmf(hit.emitter) * light.pdfLi(p, hit.p, hit.ng);
        L += s->weight * T * Le * powerHeuristic(s->pdf, lightPdf);
    }
    return L;
}

}  // namespace pm
