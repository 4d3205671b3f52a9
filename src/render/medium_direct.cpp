#include "render/medium_direct.h"

#include <cmath>

#include "photon/volume_estimate.h"
#include "scene/medium_walk.h"
#include "scene/scene.h"
#include "scene/shading_point.h"

namespace pm {

RGB mediumDirectLight(const Scene& scene, Vec3 p, Vec3 wo, int medium,
                      const HenyeyGreenstein& phase, Rng& rng, DirectLighting direct) {
    RGB L;
    scene.lightSampler().forEachSample(rng.uniform(), [&](int index, float pmf) {
        const Light& light = scene.lights()[static_cast<size_t>(index)];
        const bool findable = !light.isDelta();
        if (findable && direct == DirectLighting::BsdfSampling) return;
        const float u1 = rng.uniform(), u2 = rng.uniform();
        LightSample ls;
        if (!light.sampleLi(p, u1, u2, ls)) return;
        // No surface here to offset from: the shadow ray starts at p and stops short of the
        // light point by the scene's epsilon.
        Ray shadow{p, ls.wi, 0.0f};
        if (std::isfinite(ls.dist)) shadow.tfar = ls.dist - scene.epsilon();
        const RGB T = scene.transmittance(shadow, medium, rng);
        if (T.isBlack()) return;
        const float f = phase.p(wo, ls.wi);
        float w = 1.0f;
        if (findable && direct == DirectLighting::Mis) w = powerHeuristic(pmf * ls.pdf, f);
        L += ls.radiance * T * (f * w / pmf);
    });
    return L;
}

RGB mediumDirectLightByPhase(const Scene& scene, Vec3 p, Vec3 wo, int medium,
                             const HenyeyGreenstein& phase, Rng& rng) {
    if (!scene.hasFindableLights()) return RGB(0.0f);
    const float u1 = rng.uniform(), u2 = rng.uniform();
    const PhaseSample s = phase.sample(wo, u1, u2);
    const LightSampler& sampler = scene.lightSampler();
    SurfaceHit hit;
    RGB T;
    if (!scene.intersect(Ray{p, s.wi, 0.0f}, medium, rng, hit, T)) {
        const Light* env = scene.environment();
        if (!env) return RGB(0.0f);
        const float lightPdf = sampler.pmf(scene.environmentIndex()) * env->pdfLi(p, s.wi, s.wi);
        return T * env->emittedRadiance(s.wi, s.wi) * powerHeuristic(s.pdf, lightPdf);
    }
    if (hit.emitter < 0) return RGB(0.0f);
    const Light& light = scene.lights()[static_cast<size_t>(hit.emitter)];
    const RGB Le = light.emittedRadiance(-s.wi, hit.ng, hit.uv);
    if (Le.isBlack()) return RGB(0.0f);
    const float lightPdf = sampler.pmf(hit.emitter) * light.pdfLi(p, hit.p, hit.ng);
    return T * Le * powerHeuristic(s.pdf, lightPdf);
}

RGB mediumInScattered(const Scene& scene, const MediumEvent& e, Vec3 wo, int medium,
                      const PhotonMap* volume, const EstimateOptions& volumeOptions, Rng& rng,
                      EstimateScratch& scratch) {
    const Medium& m = scene.media()[static_cast<size_t>(medium)];
    const RGB sigmaT = e.at.sigmaA + e.at.sigmaS;
    RGB L = e.at.albedo() *
            (mediumDirectLight(scene, e.p, wo, medium, m.phase(), rng, DirectLighting::Mis) +
             mediumDirectLightByPhase(scene, e.p, wo, medium, m.phase(), rng));
    // The volume map holds every real collision, so its sum estimates σt L_s; the collision
    // goes on scattering with the albedo σs / σt.
    RGB rest = e.at.sigmaA * e.at.Le;
    if (volume)
        rest += e.at.albedo() *
                estimateVolumeRadiance(*volume, e.p, wo, m.phase(), volumeOptions, scratch);
    for (int c = 0; c < 3; ++c)
        if (sigmaT[c] > 0) L[c] += rest[c] / sigmaT[c];
    return L;
}

RGB beamRadiance(const Scene& scene, const Ray& ray, int medium, const PhotonMap& volume,
                 const VolumeBeamMap& beams, int maxPhotonDepth, Rng& rng,
                 std::vector<BeamPhoton>& scratch) {
    RGB L;
    RGB T(1.0f);  // from the ray's origin to the current stretch's start
    SurfaceHit hit;
    walkMedia(scene, ray, medium, hit, [&](const Ray& unit, float end, int inside) {
        const Medium& m = scene.media()[static_cast<size_t>(inside)];
        beams.along(unit, end, scratch);
        float t = 0;
        for (const BeamPhoton& b : scratch) {
            T *= m.transmittance(Ray{unit.o + unit.d * t, unit.d, 0.0f}, b.t - t, rng);
            t = b.t;
            if (T.isBlack()) return false;
            const Photon& photon = volume[b.index];
            if (photon.depth() > maxPhotonDepth) continue;
            const float kernel = 1.0f / (kPi * b.radius * b.radius);
            L += T * m.at(photon.position).albedo() * photon.power *
                 (m.phase().p(-unit.d, photon.direction()) * kernel);
        }
        if (!std::isfinite(end)) return false;  // nothing lies beyond an endless stretch
        T *= m.transmittance(Ray{unit.o + unit.d * t, unit.d, 0.0f}, end - t, rng);
        return !T.isBlack();
    });
    return L;
}

}  // namespace pm
