#include "render/photon_integrator.h"

#include <algorithm>
#include <array>
#include <optional>

#include "core/sampling.h"
#include "photon/disc_coverage.h"
#include "render/final_gather.h"
#include "render/medium_direct.h"
#include "scene/medium_walk.h"
#include "scene/scene.h"
#include "scene/shading_point.h"

namespace pm {
namespace {

/// Depth up to which the camera pass follows both reflection and refraction of a dielectric;
/// deeper, one branch is chosen at random (keeps glass from branching exponentially).
constexpr int kSplitDepth = 3;

/// Glossy indirect light is Monte Carlo ray traced (Jensen's choice for glossy: a density
/// estimate would blur the lobe) up to this depth of the camera path; deeper, the glossy rays
/// look up the global map at their next hit, as final-gather rays do.
constexpr int kGlossyTraceDepth = 2;

}  // namespace

EstimateOptions globalEstimateOptions(const RenderSettings& s) {
    EstimateOptions o;
    o.photonCount = static_cast<uint32_t>(s.k);
    o.maxRadius = s.maxRadius;
    o.maxPlaneDistance = kPlaneDistanceFraction * s.maxRadius;
    o.discCoverage = s.discCoverage;
    return o;
}

EstimateOptions causticEstimateOptions(const RenderSettings& s) {
    EstimateOptions o;
    o.photonCount = static_cast<uint32_t>(s.causticK.value_or(std::max(1, s.k / 2)));
    o.maxRadius = s.causticMaxRadius.value_or(0.25f * s.maxRadius);
    o.maxPlaneDistance = kPlaneDistanceFraction * o.maxRadius;
    o.filter = s.causticFilter;
    o.discCoverage = s.discCoverage;
    return o;
}

PhotonIntegrator::PhotonIntegrator(const Scene& scene, const PhotonMap& global,
                                   const PhotonMap& caustic, const IrradianceMap& irradiance,
                                   const RenderSettings& settings, const PhotonMap* volume)
    : scene_(scene),
      global_(global),
      caustic_(caustic),
      volume_(volume && !volume->empty() ? volume : nullptr),
      settings_(settings),
      globalOptions_(globalEstimateOptions(settings)),
      causticOptions_(causticEstimateOptions(settings)),
      volumeOptions_(globalEstimateOptions(settings)),
      gather_(scene, global, caustic, irradiance, globalOptions_, causticOptions_,
              settings.maxDepth, settings.gatherImportance, settings.gatherBounces, volume_) {
    if (volume_ && settings.volumeEstimate == VolumeEstimate::Beam)
        beams_ = VolumeBeamMap(scene.device(), *volume_, volumeOptions_.photonCount,
                               volumeOptions_.maxRadius);
}

RGB PhotonIntegrator::Li(const Ray& ray, Rng& rng, EstimateScratch& scratch) const {
    return trace(ray, scene_.cameraMedium(), 0, true, rng, scratch);
}

RGB PhotonIntegrator::trace(const Ray& ray, int medium, int depth, bool emission, Rng& rng,
                            EstimateScratch& scratch) const {
    if (depth >= settings_.maxDepth) return RGB(0.0f);
    // The beam estimate takes the volume map's light along the whole ray, whichever event the
    // ray meets (so the collision below takes single scattering only).
    RGB L = traceEvent(ray, medium, depth, emission, rng, scratch);
    if (!beams_.empty())
        L += beamRadiance(scene_, ray, medium, *volume_, beams_, settings_.maxDepth - depth, rng,
                          scratch.beam);
    return L;
}

RGB PhotonIntegrator::traceEvent(const Ray& ray, int medium, int depth, bool emission, Rng& rng,
                                 EstimateScratch& scratch) const {
    // The next surface, or a collision in a medium (delta tracking; beta its weight).
    RGB beta(1.0f);
    SpectralMis mis = startPath(scene_, rng);
    MediumStep step = nextEvent(scene_, ray, medium, rng, mis, beta);
    if (step.kind == MediumStep::Kind::Absorbed) return RGB(0.0f);
    beta *= mis.weight();
    // Events so far: `depth` before this one, so a photon stored at it may have
    // max_depth − depth of its own.
    if (step.kind == MediumStep::Kind::Medium)
        return beta * mediumInScattered(
                          scene_, step.event, -ray.d, medium, beams_.empty() ? volume_ : nullptr,
                          volumeOptions_.withMaxPhotonDepth(settings_.maxDepth - depth), rng,
                          scratch);
    // Light sources seen directly or through mirrors and glass (never after a diffuse bounce:
    // that light is in the direct, caustic and gathered terms).
    if (step.kind == MediumStep::Kind::Escaped) {
        const Light* env = scene_.environment();
        return emission && env ? beta * env->emittedRadiance(ray.d, ray.d) : RGB(0.0f);
    }
    const SurfaceHit& hit = step.hit;
    ShadingPoint sp(scene_, hit, -ray.d, TransportMode::Radiance, medium);
    RGB L;
    if (emission && hit.emitter >= 0)
        L += scene_.lights()[static_cast<size_t>(hit.emitter)].emittedRadiance(sp.wo, hit.ng,
                                                                               hit.uv);
    if (sp.scattersDiffusely()) L += reflected(sp, depth, rng, scratch);

    // Specular reflection and refraction by recursion.
    if (!sp.scattersSpecularly()) return beta * L;
    if (depth < kSplitDepth) {
        Bsdf::BranchList branches;
        const int n = sp.bsdf().specularBranches(branches);
        for (int i = 0; i < n; ++i)
            L += branches[i].weight * trace(sp.spawn(branches[i].wi),
                                            sp.mediumToward(branches[i].wi), depth + 1, emission,
                                            rng, scratch);
    } else {
        const float ul = rng.uniform(), uc = rng.uniform();
        std::optional<LobeSample> s = sp.bsdf().sample(LobeFlags::Specular, ul, uc, Vec2());
        if (s && !s->weight.isBlack())
            L += s->weight *
                 trace(sp.spawn(s->wi), sp.mediumToward(s->wi), depth + 1, emission, rng, scratch);
    }
    return beta * L;
}

RGB PhotonIntegrator::reflected(const ShadingPoint& sp, int depth, Rng& rng,
                                EstimateScratch& scratch) const {
    // The estimates evaluate f_r(x, w_p, w) per photon (Jensen eq. 6): the non-delta lobes.
    // sp is the camera path's (depth + 1)-th event, and a photon stored here shares it.
    auto brdf = [&sp](Vec3 wp) { return sp.f(wp); };
    const int photonDepth = settings_.maxDepth - depth;
    if (settings_.mode == RenderMode::Photons)
        return coveredEstimate(scene_, global_, sp.p, sp.ns,
                               globalOptions_.withMaxPhotonDepth(photonDepth), scratch, brdf,
                               sp.bsdf().transmitsNonDelta(), rng);
    RGB L = sp.directLight(rng);
    if (!caustic_.empty())
        L += coveredEstimate(scene_, caustic_, sp.p, sp.ns,
                             causticOptions_.withMaxPhotonDepth(photonDepth), scratch, brdf,
                             sp.bsdf().transmitsNonDelta(), rng);
    if (sp.bsdf().has(LobeFlags::Diffuse))
        L += gather_.gather(sp, depth + 1, settings_.gatherRaysPerHit(), rng, scratch);
    if (sp.bsdf().has(LobeFlags::Glossy)) L += glossyIndirect(sp, depth, rng, scratch);
    return L;
}

RGB PhotonIntegrator::glossyIndirect(const ShadingPoint& sp, int depth, Rng& rng,
                                     EstimateScratch& scratch) const {
    // Light sources seen along glossy rays count nothing (the direct term has them), and light
    // arriving by L S+ is in the caustic estimate: trace(emission = false).
    // One ray per hit: camera samples per pixel average it (a final gather at its next hit
    // already costs as much as the gather here).
    const float ul = rng.uniform(), uc = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
    std::optional<LobeSample> s = sp.bsdf().sample(LobeFlags::Glossy, ul, uc, Vec2(u1, u2));
    if (!s || s->weight.isBlack()) return RGB(0.0f);
    Ray ray = sp.spawn(s->wi);
    RGB Li = depth + 1 < kGlossyTraceDepth
                 ? trace(ray, sp.mediumToward(s->wi), depth + 1, false, rng, scratch)
                 : gather_.radiance(ray, sp.mediumToward(s->wi), depth + 1, rng, scratch);
    return s->weight * Li;
}

}  // namespace pm
