#include "render/final_gather.h"

#include <cmath>

#include "core/frame.h"
#include "core/sampling.h"
#include "scene/scene.h"
#include "scene/shading_point.h"

namespace pm {

RGB gatherRadiance(const Scene& scene, const PhotonMap& global, const EstimateOptions& options,
                   Ray ray, int maxDepth, Rng& rng, EstimateScratch& scratch) {
    RGB throughput(1.0f);
    for (int depth = 0; depth < maxDepth; ++depth) {
        SurfaceHit hit;
        if (!scene.intersect(ray, hit)) return RGB(0.0f);
        ShadingPoint sp(scene, hit, -ray.d);
        const Material& mat = sp.material();
        if (mat.hasDiffuse()) {
            RGB f = mat.diffuseBrdf();
            return throughput *
                   estimateRadiance(global, sp.p, sp.ns, options, scratch, [f](Vec3) { return f; });
        }
        // A purely specular surface: follow one of its branches.
        SpecularBranch branch = sp.sampleSpecular(rng.uniform());
        if (branch.weight.isBlack()) return RGB(0.0f);
        throughput *= branch.weight;
        ray = sp.spawn(branch.direction);
    }
    return RGB(0.0f);
}

RGB finalGather(const Scene& scene, const PhotonMap& global, const EstimateOptions& options, Vec3 p,
                Vec3 ng, Vec3 n, int rays, int maxDepth, Rng& rng, EstimateScratch& scratch) {
    if (rays <= 0) return RGB(0.0f);
    Frame frame(n);
    // Stratify the first ⌊√M⌋² rays on a grid; any remaining ones are uniform.
    int side = static_cast<int>(std::sqrt(static_cast<float>(rays)));
    RGB sum;
    for (int i = 0; i < rays; ++i) {
        float u1 = rng.uniform(), u2 = rng.uniform();
        if (i < side * side) {
            u1 = (static_cast<float>(i % side) + u1) / static_cast<float>(side);
            u2 = (static_cast<float>(i / side) + u2) / static_cast<float>(side);
        }
        Vec3 dir = frame.toWorld(sampleCosineHemisphere(u1, u2));
        if (dot(dir, ng) <= 0) continue;  // below the true surface (shading normal differs)
        Ray ray{p + ng * scene.epsilon(), dir, 0.0f};
        sum += gatherRadiance(scene, global, options, ray, maxDepth, rng, scratch);
    }
    return sum / static_cast<float>(rays);
}

}  // namespace pm
