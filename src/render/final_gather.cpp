#include "render/final_gather.h"

#include <cmath>

#include "core/frame.h"
#include "core/sampling.h"
#include "render/gather_guide.h"
#include "scene/scene.h"
#include "scene/shading_point.h"

namespace pm {

FinalGather::FinalGather(const Scene& scene, const PhotonMap& global,
                         const IrradianceMap& irradiance, const EstimateOptions& options,
                         int maxDepth, bool importance)
    : scene_(scene),
      global_(global),
      irradiance_(irradiance),
      options_(options),
      maxDepth_(maxDepth),
      importance_(importance) {}

RGB FinalGather::radiance(Ray ray, Rng& rng, EstimateScratch& scratch) const {
    RGB throughput(1.0f);
    for (int depth = 0; depth < maxDepth_; ++depth) {
        SurfaceHit hit;
        if (!scene_.intersect(ray, hit)) return RGB(0.0f);
        ShadingPoint sp(scene_, hit, -ray.d, TransportMode::Radiance);
        const Material& mat = sp.material();
        if (mat.hasDiffuseOrGlossy()) {
            // Precomputed irradiance serves a Lambertian surface only; a glossy one takes the
            // estimate with the full BRDF toward the ray's origin (eq. 6).
            RGB e;
            if (!mat.hasGlossy() && irradiance_.lookup(sp.p, sp.ns, options_.maxRadius, e))
                return throughput * mat.diffuseBrdf() * e;
            return throughput * estimateRadiance(global_, sp.p, sp.ns, options_, scratch,
                                                 [&sp](Vec3 wp) { return sp.f(wp); });
        }
        // A purely specular surface: follow one of its branches.
        SpecularBranch branch = sp.sampleSpecular(rng.uniform());
        if (branch.weight.isBlack()) return RGB(0.0f);
        throughput *= branch.weight;
        ray = sp.spawn(branch.direction);
    }
    return RGB(0.0f);
}

RGB FinalGather::gather(Vec3 p, Vec3 ng, Vec3 n, int rays, Rng& rng,
                        EstimateScratch& scratch) const {
    if (rays <= 0) return RGB(0.0f);
    Frame frame(n);
    RGB sum;
    auto trace = [&](Vec3 dir, float weight) {
        if (dot(dir, ng) <= 0) return;  // below the true surface (shading normal differs)
        sum += radiance(Ray{p + ng * scene_.epsilon(), dir, 0.0f}, rng, scratch) * weight;
    };
    if (importance_ && !global_.empty()) {
        // Jensen 1995: sample where the nearby photons came from; stratified over the cells.
        if (scratch.neighbors.size() < options_.photonCount)
            scratch.neighbors.resize(options_.photonCount);
        KNearestResult found =
            global_.kNearest(p, options_.photonCount, options_.maxRadius, scratch.neighbors,
                             [n](const Photon& ph) { return ph.arrivedFromSideOf(n); });
        GatherGuide guide(global_, found, frame);
        for (int i = 0; i < rays; ++i) {
            float u0 = (static_cast<float>(i) + rng.uniform()) / static_cast<float>(rays);
            float u1 = rng.uniform(), u2 = rng.uniform();
            float s1, s2;
            float weight = guide.sample(u0, u1, u2, s1, s2);
            trace(frame.toWorld(sampleCosineHemispherePolar(s1, s2)), weight);
        }
        return sum / static_cast<float>(rays);
    }
    // Stratify the first ⌊√M⌋² rays on a grid; any remaining ones are uniform.
    int side = static_cast<int>(std::sqrt(static_cast<float>(rays)));
    for (int i = 0; i < rays; ++i) {
        float u1 = rng.uniform(), u2 = rng.uniform();
        if (i < side * side) {
            const auto column = i % side, row = i / side;  // a stratum of the side² grid
            u1 = (static_cast<float>(column) + u1) / static_cast<float>(side);
            u2 = (static_cast<float>(row) + u2) / static_cast<float>(side);
        }
        trace(frame.toWorld(sampleCosineHemisphere(u1, u2)), 1.0f);
    }
    return sum / static_cast<float>(rays);
}

}  // namespace pm
