#include "render/light_tracer.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/parallel.h"
#include "photon/photon_tracer.h"
#include "scene/scene.h"

namespace pm {
namespace {

/// Blocks whose splats are held at once, for a filter reaching one pixel; a wider filter
/// splats each connection onto more pixels, and fewer blocks are held.
constexpr size_t kBlocksPerGroup = 64;

/// One photon's contribution to one pixel.
struct Splat {
    int pixel;
    RGB value;
};

/// The connection of a photon hit to the camera. The pixel's radiance is its mean over the
/// pixel's solid angle Ω_pix = A_pix cos³θ_cam; a photon of power Φ arriving at x adds
/// f_r(x, ω_p, ω_cam) Φ cos θ_x / d² to ∫ L dω (the radiance f Φ / dA it reflects, over the
/// solid angle dA cos θ_x / d² its area subtends), so it adds
/// Φ f_r cos θ_x / (d² A_pix cos³θ_cam) to the pixel. With a pixel filter it adds that times
/// f(film point − pixel centre) / ∫f to every pixel the filter reaches from the film point
/// (pbrt-v4's RGBFilm::AddSplat): the camera pass's filtered pixel in expectation. Returns
/// false for a NaN or infinite splat, which it drops.
bool connect(const Scene& scene, const ShadingPoint& sp, const RGB& power,
             std::vector<Splat>& out) {
    const Camera& camera = scene.camera();
    const PixelFilter& filter = scene.filter();
    std::optional<FilmPoint> fp = camera.project(sp.p, filter.radius());
    if (!fp) return true;
    Vec3 toCamera = camera.desc().position - sp.p;
    float d = length(toCamera);
    Vec3 w = toCamera / d;
    // The BSDF answers 0 for a camera on a side it does not scatter to (behind a reflecting
    // surface, say).
    float cosX = std::abs(dot(sp.ng, w));
    RGB f = sp.f(w);
    if (f.isBlack()) return true;
    Ray shadow = sp.spawn(w);
    shadow.tfar = d * (1.0f - 1e-4f);
    if (scene.occluded(shadow)) return true;
    float c = fp->cosTheta;
    RGB value = power * f * (cosX / (d * d * camera.pixelArea() * c * c * c));
    if (!value.isFinite()) return false;
    const Vec2 r = filter.radius();
    const float norm = 1.0f / filter.integral();
    // Pixels whose centre (x + 0.5) lies within the radius of the film point.
    const int x0 = std::max(0, static_cast<int>(std::ceil(fp->x - 0.5f - r.x)));
    const int x1 = std::min(camera.width() - 1, static_cast<int>(std::floor(fp->x - 0.5f + r.x)));
    const int y0 = std::max(0, static_cast<int>(std::ceil(fp->y - 0.5f - r.y)));
    const int y1 = std::min(camera.height() - 1, static_cast<int>(std::floor(fp->y - 0.5f + r.y)));
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            const float wt = filter.evaluate(
                {fp->x - (static_cast<float>(x) + 0.5f), fp->y - (static_cast<float>(y) + 0.5f)});
            if (wt != 0) out.push_back({y * camera.width() + x, value * (wt * norm)});
        }
    return true;
}

}  // namespace

Image traceLightImage(const Scene& scene, Progress::Style progressStyle, Stats& stats) {
    return traceLightImage(scene, scene.settings(), progressStyle, stats);
}

Image traceLightImage(const Scene& scene, const RenderSettings& s, Progress::Style progressStyle,
                      Stats& stats) {
    // Splatting connects each hit to one camera point; a lens would need a point per splat.
    if (!scene.camera().isPinhole())
        throw Error(FileLoc{scene.source(), 0, 0},
                    "the light tracer needs a pinhole camera (camera.lens_radius 0)");
    PhotonTracingOptions opt;
    opt.globalPhotons = s.photons;
    opt.projectionMaps = s.projectionMaps;
    opt.projectionResolution = s.projectionResolution;
    opt.maxDepth = s.maxDepth;
    opt.seed = s.seed;
    std::vector<ProjectionMap> maps;
    stats.lights.assign(scene.lights().size(), LightStats{});
    // The global pass's emitters and streams: the light tracer follows the same photons.
    std::vector<PhotonEmitter> emitters =
        planPhotonPass(scene, opt, PhotonPass::Global, maps, stats.lights);

    std::vector<PhotonBlock> blocks = photonBlocks(emitters);

    Image image(scene.camera().width(), scene.camera().height());
    Progress progress(progressStyle, "light tracing", s.photons);
    int64_t depthLimited = 0;
    // Blocks splat in parallel into their own lists, summed into the image in block order: the
    // sums, and so the image, do not depend on scheduling; groups bound the memory.
    const Vec2 reach = scene.filter().radius();
    const auto footprint = static_cast<size_t>(std::ceil(2 * reach.x) * std::ceil(2 * reach.y));
    const size_t perGroup = std::max<size_t>(4, kBlocksPerGroup / std::max<size_t>(1, footprint));
    for (size_t g = 0; g < blocks.size(); g += perGroup) {
        size_t n = std::min(perGroup, blocks.size() - g);
        std::vector<std::vector<Splat>> splats(n);
        std::vector<int64_t> limited(n, 0), invalid(n, 0);
        parallelFor(n, [&](size_t i) {
            const PhotonBlock& b = blocks[g + i];
            const PhotonEmitter& em = emitters[b.emitter];
            for (int64_t p = b.begin; p < b.end; ++p) {
                Rng rng(opt.seed, streamId(em.stream, static_cast<uint64_t>(p)));
                limited[i] += walkPhoton(
                    scene, em, PhotonPass::Global, opt.maxDepth, rng,
                    [&](const SurfaceHit&, const ShadingPoint& sp, const RGB& power, bool, int) {
                        invalid[i] += !connect(scene, sp, power, splats[i]);
                    });
            }
            progress.advance(b.end - b.begin);
        });
        for (size_t i = 0; i < n; ++i) {
            for (const Splat& sp : splats[i])
                image.pixels[static_cast<size_t>(sp.pixel)] += sp.value;
            depthLimited += limited[i];
            stats.invalidSamples += invalid[i];
        }
    }
    progress.finish();
    stats.photonsDepthLimited = depthLimited;
    return image;
}

}  // namespace pm
