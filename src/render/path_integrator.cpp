#include "render/path_integrator.h"

#include <algorithm>
#include <cmath>

#include "core/frame.h"
#include "core/sampling.h"
#include "scene/scene.h"
#include "scene/shading_point.h"

namespace pm {
namespace {

/// Bounces after which Russian roulette may end a path: short paths, which carry most of the
/// light, are never cut.
constexpr int kRouletteDepth = 3;

/// Veach's power heuristic (β = 2) for strategy a against strategy b, one sample each.
float powerHeuristic(float pa, float pb) {
    if (!(pa > 0)) return 0.0f;
    float r = pb / pa;  // as a ratio: pa² would overflow for near-grazing light samples
    return 1.0f / (1.0f + r * r);
}

}  // namespace

PathIntegrator::PathIntegrator(const Scene& scene, const RenderSettings& settings,
                               DirectLighting direct)
    : scene_(scene), maxDepth_(settings.maxDepth), direct_(direct) {}

RGB PathIntegrator::Li(const Ray& cameraRay, Rng& rng) const {
    Ray ray = cameraRay;
    RGB L;
    RGB beta(1.0f);  // path throughput: product of f_r cos θ / pdf over the bounces so far
    // The vertex the ray left, if it left by a diffuse or glossy bounce: its position
    // and the solid-angle pdf of the direction, for the MIS weight of an emitter hit.
    bool afterDiffuse = false;
    Vec3 prevP;
    float prevPdf = 0;
    // Emitted light: in full on camera rays and after mirrors and glass (no light sample
    // can find those paths); after a diffuse bounce as the BSDF strategy's share.
    auto emitted = [&](const Light& light, Vec3 lightPoint, Vec3 lightNormal, RGB Le) {
        float w = 1.0f;
        if (afterDiffuse && direct_ == DirectLighting::Mis)
            w = powerHeuristic(prevPdf, light.pdfLi(prevP, lightPoint, lightNormal));
        else if (afterDiffuse && direct_ == DirectLighting::LightSampling)
            w = 0.0f;
        if (w > 0) L += beta * Le * w;
    };
    for (int depth = 0; depth < maxDepth_; ++depth) {
        SurfaceHit hit;
        if (!scene_.intersect(ray, hit)) {
            if (const Light* env = scene_.environment())
                emitted(*env, ray.d, ray.d, env->emittedRadiance(ray.d, ray.d));
            break;
        }
        ShadingPoint sp(scene_, hit, -ray.d, TransportMode::Radiance);
        if (hit.emitter >= 0) {
            const Light& light = scene_.lights()[static_cast<size_t>(hit.emitter)];
            emitted(light, sp.p, hit.ng, light.emittedRadiance(sp.wo, hit.ng));
        }

        // Choose the diffuse + glossy, specular or transmission lobe by its mean weight.
        const LocalCoefficients& c = sp.coefficients();
        const float wd = c.d.average() + c.g.average(), ws = c.s.average(), wt = c.t.average();
        const float total = wd + ws + wt;
        if (!(total > 0)) break;
        const float u = rng.uniform() * total;
        Vec3 dir;
        if (u < wd) {
            beta *= total / wd;
            L += beta * directLight(sp, rng);
            // Diffuse or glossy by the mixture sampler (u / wd is again uniform): the MIS weight
            // of an emitter hit needs the mixture's pdf.
            float u1 = rng.uniform(), u2 = rng.uniform();
            LobeSample ls = sp.sampleDiffuseGlossy(u / wd, u1, u2);
            if (ls.weight.isBlack()) break;  // below the surface (glossy lobe, shading normal)
            beta *= ls.weight;
            dir = ls.direction;
            afterDiffuse = true;
            prevP = sp.p;
            prevPdf = ls.pdf;
        } else {
            const bool reflects = u < wd + ws;
            SpecularBranch b = reflects ? sp.reflection() : sp.refraction();
            if (b.weight.isBlack()) break;
            beta *= b.weight * (total / (reflects ? ws : wt));
            dir = b.direction;
            afterDiffuse = false;
        }
        ray = sp.spawn(dir);

        // Russian roulette on the throughput: survivors carry 1/q more.
        if (depth >= kRouletteDepth) {
            float q = std::min(1.0f, beta.maxComponent());
            if (!(rng.uniform() < q)) break;
            beta = beta / q;
        }
    }
    return L;
}

RGB PathIntegrator::directLight(const ShadingPoint& sp, Rng& rng) const {
    // Reflected radiance through the diffuse + glossy BRDF, L f cos θ / p.
    RGB L;
    for (const Light& light : scene_.lights()) {
        const bool findable = !light.isDelta();  // a BSDF-sampled ray can hit it too
        if (findable && direct_ == DirectLighting::BsdfSampling) continue;
        LightSample ls;
        float cosTheta = sp.sampleVisibleLight(light, rng, ls);
        if (cosTheta <= 0) continue;
        float w = 1.0f;
        if (findable && direct_ == DirectLighting::Mis) w = powerHeuristic(ls.pdf, sp.pdf(ls.wi));
        L += ls.radiance * sp.f(ls.wi) * (cosTheta * w);
    }
    return L;
}

}  // namespace pm
