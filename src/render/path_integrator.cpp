#include "render/path_integrator.h"

#include <algorithm>
#include <cmath>

#include "core/frame.h"
#include "core/sampling.h"
#include "render/medium_direct.h"
#include "scene/medium_walk.h"
#include "scene/scene.h"
#include "scene/shading_point.h"

namespace pm {
namespace {

/// Bounces after which Russian roulette may end a path: short paths, which carry most of the
/// light, are never cut.
constexpr int kRouletteDepth = 3;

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
    // Chromatic media: the channel that decides delta tracking, and the weight (SpectralMis).
    SpectralMis mis = startPath(scene_, rng);
    const LightSampler& sampler = scene_.lightSampler();
    auto emitted = [&](int index, Vec3 lightPoint, Vec3 lightNormal, RGB Le) {
        const Light& light = scene_.lights()[static_cast<size_t>(index)];
        float w = 1.0f;
        if (afterDiffuse && direct_ == DirectLighting::Mis)
            w = powerHeuristic(prevPdf,
                               sampler.pmf(index) * light.pdfLi(prevP, lightPoint, lightNormal));
        else if (afterDiffuse && direct_ == DirectLighting::LightSampling)
            w = 0.0f;
        if (w > 0) L += beta * Le * (w * mis.weight());
    };
    // Russian roulette on the throughput: survivors carry 1/q more.
    auto survives = [&](int depth) {
        if (depth < kRouletteDepth) return true;
        float q = std::min(1.0f, beta.maxComponent() * mis.weight());
        if (!(rng.uniform() < q)) return false;
        beta = beta / q;
        return true;
    };
    int medium = scene_.cameraMedium();  // the medium the ray travels in
    // pbrt-v4's maxdepth: at most maxDepth_ scattering events (surface or medium), each with
    // its light sample; the vertex after the last one still adds the emitter it hits, the BSDF
    // strategy's share of that last light sample.
    for (int depth = 0; depth <= maxDepth_; ++depth) {
        // The next surface, or a collision in a medium by delta tracking.
        MediumStep step = nextEvent(scene_, ray, medium, rng, mis, beta);
        if (step.kind == MediumStep::Kind::Absorbed) break;
        if (step.kind == MediumStep::Kind::Escaped) {
            if (const Light* env = scene_.environment())
                emitted(scene_.environmentIndex(), ray.d, ray.d,
                        env->emittedRadiance(ray.d, ray.d));
            break;
        }
        if (step.kind == MediumStep::Kind::Medium) {
            if (depth == maxDepth_) break;
            std::optional<PhaseSample> s =
                scatterInMedium(step.event, -ray.d, medium, mis, rng, beta, L);
            if (!s) break;
            afterDiffuse = true;  // the phase function is the "BSDF" of MIS
            prevP = step.event.p;
            prevPdf = s->pdf;
            ray = Ray{step.event.p, s->wi, 0.0f};
            if (!survives(depth)) break;
            continue;
        }
        const SurfaceHit& hit = step.hit;
        ShadingPoint sp(scene_, hit, -ray.d, TransportMode::Radiance, medium);
        if (hit.emitter >= 0) {
            const Light& light = scene_.lights()[static_cast<size_t>(hit.emitter)];
            emitted(hit.emitter, sp.p, hit.ng, light.emittedRadiance(sp.wo, hit.ng, hit.uv));
        }
        if (depth == maxDepth_) break;

        // Choose the non-delta lobes (diffuse, glossy) or the delta ones (mirror, glass) by
        // their mean albedo toward wo.
        const Bsdf& bsdf = sp.bsdf();
        const float wd = bsdf.albedo(LobeFlags::NonDelta).average();
        const float ws = bsdf.albedo(LobeFlags::Specular).average();
        const float total = wd + ws;
        if (!(total > 0)) break;
        const float u = rng.uniform() * total;
        const float uc = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
        std::optional<LobeSample> s;
        if (u < wd) {
            beta *= total / wd;
            L += beta * directLight(sp, rng) * mis.weight();
            // The non-delta mixture (u / wd is again uniform): the MIS weight of an emitter
            // hit needs the mixture's pdf.
            s = bsdf.sample(LobeFlags::NonDelta, u / wd, uc, Vec2(u1, u2));
            if (!s || s->weight.isBlack()) break;
            beta *= s->weight;
            afterDiffuse = true;
            prevP = sp.p;
            prevPdf = s->pdf;
        } else {
            s = bsdf.sample(LobeFlags::Specular, (u - wd) / ws, uc, Vec2(u1, u2));
            if (!s || s->weight.isBlack()) break;
            beta *= s->weight * (total / ws);
            afterDiffuse = false;
        }
        const Vec3 dir = s->wi;
        ray = sp.spawn(dir);
        medium = sp.mediumToward(dir);
        if (!survives(depth)) break;
    }
    return L;
}

std::optional<PhaseSample> PathIntegrator::scatterInMedium(const MediumEvent& e, Vec3 wo,
                                                           int medium, const SpectralMis& mis,
                                                           Rng& rng, RGB& beta, RGB& L) const {
    const Medium& m = scene_.media()[static_cast<size_t>(medium)];
    // The collision estimator of ∫ T (σa Le + σs L_s) dt: delta tracking made beta T σt / pdf,
    // so emission adds beta σa Le / σt and scattering goes on with beta σs / σt.
    const RGB sigmaT = e.at.sigmaA + e.at.sigmaS;
    const float w = mis.weight();
    if (!e.at.Le.isBlack())
        for (int c = 0; c < 3; ++c)
            if (sigmaT[c] > 0) L[c] += beta[c] * w * e.at.sigmaA[c] * e.at.Le[c] / sigmaT[c];
    beta *= e.at.albedo();
    if (beta.isBlack()) return std::nullopt;
    L += beta * mediumDirectLight(scene_, e.p, wo, medium, m.phase(), rng, direct_) * w;
    // Phase sampling: p / pdf = 1, so beta is unchanged.
    const float u1 = rng.uniform(), u2 = rng.uniform();
    return m.phase().sample(wo, u1, u2);
}

RGB PathIntegrator::directLight(const ShadingPoint& sp, Rng& rng) const {
    // Reflected radiance through the non-delta lobes from the lights the scene's light sampler
    // picks: Σ L f cos θ / (p pmf).
    RGB L;
    scene_.lightSampler().forEachSample(rng.uniform(), [&](int index, float pmf) {
        const Light& light = scene_.lights()[static_cast<size_t>(index)];
        const bool findable = !light.isDelta();  // a BSDF-sampled ray can hit it too
        if (findable && direct_ == DirectLighting::BsdfSampling) return;
        LightSample ls;
        const float cosTheta = sp.sampleVisibleLight(light, rng, ls);
        if (cosTheta <= 0) return;
        float w = 1.0f;
        if (findable && direct_ == DirectLighting::Mis)
            w = powerHeuristic(pmf * ls.pdf, sp.pdf(ls.wi));
        L += ls.radiance * sp.f(ls.wi) * (cosTheta * w / pmf);
    });
    return L;
}

}  // namespace pm
