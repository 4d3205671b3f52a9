#include "render/final_gather.h"

#include <cmath>
#include <optional>

#include "core/frame.h"
#include "core/sampling.h"
#include "photon/disc_coverage.h"
#include "render/gather_guide.h"
#include "render/medium_direct.h"
#include "scene/medium_walk.h"
#include "scene/scene.h"
#include "scene/shading_point.h"

namespace pm {
namespace {

/// Photons whose f a gather ray's estimate evaluates at a layered surface.
constexpr uint32_t kLayeredEvaluations = 8;

}  // namespace

FinalGather::FinalGather(const Scene& scene, const PhotonMap& global, const PhotonMap& caustic,
                         const IrradianceMap& irradiance, const EstimateOptions& options,
                         const EstimateOptions& causticOptions, int maxDepth, bool importance,
                         int bounces, const PhotonMap* volume)
    : scene_(scene),
      global_(global),
      caustic_(caustic),
      irradiance_(irradiance),
      volume_(volume),
      options_(options),
      causticOptions_(causticOptions),
      maxDepth_(maxDepth),
      importance_(importance),
      bounces_(bounces) {}

RGB FinalGather::radiance(Ray ray, int medium, int events, int bounces, Rng& rng,
                          EstimateScratch& scratch) const {
    RGB throughput(1.0f);
    SpectralMis mis = startPath(scene_, rng);
    // The next event is the path's (events + 1)-th: a photon stored there may have max_depth −
    // events of its own, that one included.
    for (; events < maxDepth_; ++events) {
        const int photonDepth = maxDepth_ - events;
        // Delta tracking through media, as the camera rays (photon_integrator.cpp): the
        // collision estimator's weight goes into throughput, its spectral MIS weight applies
        // to what is returned.
        const MediumStep step = nextEvent(scene_, ray, medium, rng, mis, throughput);
        if (step.kind == MediumStep::Kind::Escaped || step.kind == MediumStep::Kind::Absorbed)
            return RGB(0.0f);
        if (step.kind == MediumStep::Kind::Medium)
            return throughput * mis.weight() *
                   mediumInScattered(scene_, step.event, -ray.d, medium, volume_,
                                     options_.withMaxPhotonDepth(photonDepth), rng, scratch);
        throughput *= mis.weight();
        mis = startPath(scene_, rng);
        const SurfaceHit& hit = step.hit;
        ShadingPoint sp(scene_, hit, -ray.d, TransportMode::Radiance, medium);
        if (sp.scattersDiffusely() && bounces > 0)
            return throughput * pathVertex(sp, events + 1, bounces, rng, scratch);
        if (sp.scattersDiffusely()) {
            // Precomputed irradiance serves a Lambertian surface only; any other takes the
            // estimate with its BSDF toward the ray's origin (eq. 6). Its sites hold the paths
            // a gather ray from a camera ray's first hit may use; after mirrors and glass,
            // their longest paths pass max_depth by those bounces (renderer.cpp).
            RGB e;
            if (const LambertianLobe* lambert = sp.bsdf().soleLambertian();
                lambert && irradiance_.lookup(sp.p, sp.ns, options_.maxRadius, e))
                return throughput * lambert->albedoValue * kInvPi * e;
            EstimateOptions o = options_.withMaxPhotonDepth(photonDepth);
            if (sp.bsdf().estimated()) {
                // A layered BSDF's f is a random walk: a few photons' worth per gather ray
                // (the gather's rays average the subset's noise away).
                o.bsdfSubset = kLayeredEvaluations;
                o.subsetOffset = rng.uniform();
            }
            return throughput * coveredEstimate(
                                    scene_, global_, sp.p, sp.ns, o, scratch,
                                    [&sp](Vec3 wp) { return sp.f(wp); },
                                    sp.bsdf().transmitsNonDelta(), rng);
        }
        // A purely specular surface: follow one of its branches.
        const float ul = rng.uniform(), uc = rng.uniform();
        std::optional<LobeSample> s = sp.bsdf().sample(LobeFlags::Specular, ul, uc, Vec2());
        if (!s || s->weight.isBlack()) return RGB(0.0f);
        throughput *= s->weight;
        ray = sp.spawn(s->wi);
        medium = sp.mediumToward(s->wi);
    }
    return RGB(0.0f);
}

RGB FinalGather::pathVertex(const ShadingPoint& sp, int events, int bounces, Rng& rng,
                            EstimateScratch& scratch) const {
    // A k-nearest estimate blurs over its disc (and, without disc coverage, is dark where the
    // disc reaches past edges and thin objects); looked up one vertex later, its error is
    // weighed by this vertex's albedo. The light sources (next-event estimation with MIS,
    // ShadingPoint::directLight) and L S+ D light (the caustic map) are this vertex's own, as at a
    // camera hit.
    RGB L = sp.directLight(rng);
    if (!caustic_.empty())
        L += coveredEstimate(
            scene_, caustic_, sp.p, sp.ns,
            causticOptions_.withMaxPhotonDepth(maxDepth_ - events + 1), scratch,
            [&sp](Vec3 wp) { return sp.f(wp); }, sp.bsdf().transmitsNonDelta(), rng);
    const float ul = rng.uniform(), uc = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
    std::optional<LobeSample> s = sp.bsdf().sample(LobeFlags::NonDelta, ul, uc, Vec2(u1, u2));
    if (s && !s->weight.isBlack())
        L += s->weight *
             radiance(sp.spawn(s->wi), sp.mediumToward(s->wi), events, bounces - 1, rng, scratch);
    return L;
}

RGB FinalGather::gather(const ShadingPoint& sp, int events, int rays, Rng& rng,
                        EstimateScratch& scratch) const {
    if (rays <= 0) return RGB(0.0f);
    const Bsdf& bsdf = sp.bsdf();
    if (const LambertianLobe* lambert = bsdf.soleLambertian(LobeFlags::Diffuse);
        lambert && importance_ && !global_.empty())
        return lambert->albedoValue * gatherGuided(sp, events, rays, rng, scratch);
    // Rays from the diffuse lobes' own sampler (cosine-distributed for a Lambertian one), the
    // first ⌊√M⌋² stratified on a grid.
    const int side = static_cast<int>(std::sqrt(static_cast<float>(rays)));
    RGB sum;
    for (int i = 0; i < rays; ++i) {
        const float ul = rng.uniform(), uc = rng.uniform();
        float u1 = rng.uniform(), u2 = rng.uniform();
        if (i < side * side) {
            const auto column = i % side, row = i / side;  // a stratum of the side² grid
            u1 = (static_cast<float>(column) + u1) / static_cast<float>(side);
            u2 = (static_cast<float>(row) + u2) / static_cast<float>(side);
        }
        std::optional<LobeSample> s = bsdf.sample(LobeFlags::Diffuse, ul, uc, Vec2(u1, u2));
        if (s && !s->weight.isBlack())
            sum +=
                s->weight * radiance(sp.spawn(s->wi), sp.mediumToward(s->wi), events, rng, scratch);
    }
    return sum / static_cast<float>(rays);
}

RGB FinalGather::gatherGuided(const ShadingPoint& sp, int events, int rays, Rng& rng,
                              EstimateScratch& scratch) const {
    // Jensen 1995: sample where the nearby photons came from; stratified over the cells.
    const Vec3 p = sp.p, n = sp.ns;
    const Frame frame(n);
    if (scratch.neighbors.size() < options_.photonCount)
        scratch.neighbors.resize(options_.photonCount);
    KNearestResult found =
        global_.kNearest(p, options_.photonCount, options_.maxRadius, scratch.neighbors,
                         [n](const Photon& ph) { return ph.arrivedFromSideOf(n); });
    GatherGuide guide(global_, found, frame);
    RGB sum;
    for (int i = 0; i < rays; ++i) {
        float u0 = (static_cast<float>(i) + rng.uniform()) / static_cast<float>(rays);
        float u1 = rng.uniform(), u2 = rng.uniform();
        float s1, s2;
        float weight = guide.sample(u0, u1, u2, s1, s2);
        const Vec3 dir = frame.toWorld(sampleCosineHemispherePolar(s1, s2));
        // Below the true surface (the shading normal differs): nothing.
        if (dot(dir, sp.ng) > 0)
            sum += radiance(sp.spawn(dir), sp.mediumToward(dir), events, rng, scratch) * weight;
    }
    return sum / static_cast<float>(rays);
}

}  // namespace pm
