#include "scene/shading_point.h"

#include <algorithm>
#include <cmath>

#include "core/frame.h"
#include "core/sampling.h"

namespace pm {

ShadingPoint::ShadingPoint(const Scene& scene, const SurfaceHit& hit, Vec3 wo_, TransportMode mode)
    : p(hit.p), wo(wo_), scene_(&scene), mode_(mode) {
    front = dot(wo, hit.ng) > 0;
    ng = front ? hit.ng : -hit.ng;
    ns = front ? hit.ns : -hit.ns;
    material_ = &scene.materials()[static_cast<size_t>(hit.material)];
    coef_ = material_->local(std::max(dot(wo, ns), 0.0f), front);
}

SpecularBranch ShadingPoint::reflection() const { return {reflect(wo, ns), coef_.s}; }

SpecularBranch ShadingPoint::refraction() const {
    Vec3 wt;
    const float eta = front ? material_->ior : 1.0f / material_->ior;  // η_t / η_i
    if (coef_.t.isBlack() || !refract(wo, ns, eta, wt)) return {Vec3{}, RGB(0.0f)};
    // Radiance entering a denser medium is divided by η², leaving it multiplied (Veach 5.2);
    // the power a photon carries is not scaled.
    const float scale = mode_ == TransportMode::Radiance ? 1.0f / (eta * eta) : 1.0f;
    return {normalize(wt), coef_.t * scale};
}

SpecularBranch ShadingPoint::sampleSpecular(float u) const {
    float ps = coef_.s.average(), pt = coef_.t.average();
    if (ps + pt <= 0) return {Vec3{}, RGB(0.0f)};
    float probReflect = ps / (ps + pt);
    SpecularBranch b = u < probReflect ? reflection() : refraction();
    b.weight = b.weight / (u < probReflect ? probReflect : 1.0f - probReflect);
    return b;
}

RGB ShadingPoint::f(Vec3 wi) const {
    if (dot(wi, ns) <= 0) return RGB(0.0f);
    return coef_.d * kInvPi + material_->glossyBrdf(wi, wo, ns);
}

LobeSample ShadingPoint::sampleGlossy(float u1, float u2) const {
    LobeSample ls;
    ls.direction = material_->samplePhong(wo, ns, u1, u2);
    ls.pdf = material_->phongPdf(ls.direction, wo, ns);
    // Below the true surface too (shading normal differs): weight 0.
    float w = dot(ls.direction, ng) > 0 ? material_->phongWeight(ls.direction, ns) : 0.0f;
    ls.weight = RGB(w);
    return ls;
}

float ShadingPoint::pdf(Vec3 wi) const {
    float wd = coef_.d.average(), wg = coef_.g.average();
    if (!(wd + wg > 0)) return 0.0f;
    float pd = std::max(dot(wi, ns), 0.0f) * kInvPi;
    float pg = wg > 0 ? material_->phongPdf(wi, wo, ns) : 0.0f;
    return (wd * pd + wg * pg) / (wd + wg);
}

LobeSample ShadingPoint::sampleDiffuseGlossy(float u, float u1, float u2) const {
    float wd = coef_.d.average(), wg = coef_.g.average();
    LobeSample ls;
    if (!(wd + wg > 0)) return ls;
    ls.direction = u * (wd + wg) < wd ? Frame(ns).toWorld(sampleCosineHemisphere(u1, u2))
                                      : material_->samplePhong(wo, ns, u1, u2);
    ls.pdf = pdf(ls.direction);
    float cosTheta = dot(ls.direction, ns);
    if (cosTheta <= 0 || dot(ls.direction, ng) <= 0 || !(ls.pdf > 0)) return ls;
    ls.weight = f(ls.direction) * (cosTheta / ls.pdf);
    return ls;
}

Ray ShadingPoint::spawn(Vec3 dir) const {
    float eps = scene_->epsilon();
    return Ray{p + ng * (dot(dir, ng) > 0 ? eps : -eps), dir, 0.0f};
}

Ray ShadingPoint::shadowRay(const LightSample& ls) const {
    float eps = scene_->epsilon();
    Vec3 o = p + ng * eps;
    if (!std::isfinite(ls.dist)) return Ray{o, ls.wi, 0.0f};  // directional light
    Vec3 d = p + ls.wi * ls.dist - o;
    float len = length(d);
    return Ray{o, d / len, 0.0f, len - eps};
}

float ShadingPoint::sampleVisibleLight(const Light& light, Rng& rng, LightSample& ls) const {
    float u1 = rng.uniform(), u2 = rng.uniform();
    if (!light.sampleLi(p, u1, u2, ls)) return 0.0f;
    float cosTheta = dot(ls.wi, ns);
    if (cosTheta <= 0 || dot(ls.wi, ng) <= 0) return 0.0f;
    return scene_->occluded(shadowRay(ls)) ? 0.0f : cosTheta;
}

RGB ShadingPoint::sampleDirectLight(Rng& rng) const {
    RGB L;
    for (const Light& light : scene_->lights()) {
        LightSample ls;
        float cosTheta = sampleVisibleLight(light, rng, ls);
        if (cosTheta > 0) L += ls.radiance * f(ls.wi) * cosTheta;
    }
    return L;
}

}  // namespace pm
