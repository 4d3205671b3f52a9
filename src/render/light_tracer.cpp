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

/// Adds to `out` a connection of radiance weight `value` made at film point fp: that times
/// f(film point − pixel centre) / ∫f on every pixel the filter reaches from the film point
/// (pbrt-v4's RGBFilm::AddSplat), the camera pass's filtered pixel in expectation. Returns
/// false for a NaN or infinite value, which it drops.
bool splat(const Scene& scene, const FilmPoint& fp, const RGB& value, std::vector<Splat>& out) {
    if (!value.isFinite()) return false;
    const Camera& camera = scene.camera();
    const PixelFilter& filter = scene.filter();
    const Vec2 r = filter.radius();
    const float norm = 1.0f / filter.integral();
    // Pixels whose centre (x + 0.5) lies within the radius of the film point.
    const int x0 = std::max(0, static_cast<int>(std::ceil(fp.x - 0.5f - r.x)));
    const int x1 = std::min(camera.width() - 1, static_cast<int>(std::floor(fp.x - 0.5f + r.x)));
    const int y0 = std::max(0, static_cast<int>(std::ceil(fp.y - 0.5f - r.y)));
    const int y1 = std::min(camera.height() - 1, static_cast<int>(std::floor(fp.y - 0.5f + r.y)));
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            const float wt = filter.evaluate(
                {fp.x - (static_cast<float>(x) + 0.5f), fp.y - (static_cast<float>(y) + 0.5f)});
            if (wt != 0) out.push_back({y * camera.width() + x, value * (wt * norm)});
        }
    return true;
}

/// The camera seen from p: its film point, the unit direction toward it and the distance.
struct CameraView {
    FilmPoint film;
    Vec3 w;
    float d;
};

std::optional<CameraView> viewFrom(const Scene& scene, Vec3 p) {
    const Camera& camera = scene.camera();
    std::optional<FilmPoint> fp = camera.project(p, scene.filter().radius());
    if (!fp) return std::nullopt;
    const Vec3 toCamera = camera.desc().position - p;
    const float d = length(toCamera);
    return CameraView{*fp, toCamera / d, d};
}

/// The transmittance from the shadow ray's origin to the camera, the ray starting in `medium`
/// (0 if a surface blocks it; without media 1 or 0).
RGB towardCamera(const Scene& scene, Ray shadow, float d, int medium, Rng& rng) {
    shadow.tfar = d * (1.0f - 1e-4f);
    return scene.transmittance(shadow, medium, rng);
}

/// The connection of a photon hit to the camera. The pixel's radiance is its mean over the
/// pixel's solid angle Ω_pix = A_pix cos³θ_cam; a photon of power Φ arriving at x adds
/// f_r(x, ω_p, ω_cam) Φ cos θ_x / d² to ∫ L dω (the radiance f Φ / dA it reflects, over the
/// solid angle dA cos θ_x / d² its area subtends), so it adds
/// Φ f_r cos θ_x T / (d² A_pix cos³θ_cam) to the pixel, T the media's transmittance on the way.
bool connect(const Scene& scene, const ShadingPoint& sp, const RGB& power, Rng& rng,
             std::vector<Splat>& out) {
    const std::optional<CameraView> v = viewFrom(scene, sp.p);
    if (!v) return true;
    // The BSDF answers 0 for a camera on a side it does not scatter to (behind a reflecting
    // surface, say).
    const RGB f = sp.f(v->w);
    if (f.isBlack()) return true;
    const RGB T = towardCamera(scene, sp.spawn(v->w), v->d, sp.mediumToward(v->w), rng);
    if (T.isBlack()) return true;
    const float cosX = std::abs(dot(sp.ng, v->w));
    const float c = v->film.cosTheta;
    const float pixel = scene.camera().pixelArea();
    return splat(scene, v->film, power * f * T * (cosX / (v->d * v->d * pixel * c * c * c)), out);
}

/// The connection of a photon's real collision in a medium to the camera: the collision
/// scatters the albedo σs/σt of the power Φ arriving there, with radiant intensity
/// Φ (σs/σt) p(ω_cam, ω_p) toward the camera (collisions come at density σt along the photon's
/// way, the collision estimator of the in-scattering integral), so it adds
/// Φ (σs/σt) p T / (d² A_pix cos³θ_cam) to the pixel.
bool connectInMedium(const Scene& scene, const MediumEvent& e, Vec3 wp, int medium,
                     const RGB& power, Rng& rng, std::vector<Splat>& out) {
    const std::optional<CameraView> v = viewFrom(scene, e.p);
    if (!v) return true;
    const float phase = scene.media()[static_cast<size_t>(medium)].phase().p(v->w, wp);
    const RGB T = towardCamera(scene, Ray{e.p, v->w, 0.0f}, v->d, medium, rng);
    if (T.isBlack()) return true;
    const float c = v->film.cosTheta;
    const float pixel = scene.camera().pixelArea();
    return splat(scene, v->film,
                 power * e.at.albedo() * T * (phase / (v->d * v->d * pixel * c * c * c)), out);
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
    std::vector<LightStats> figures;  // planPhotonPass sizes it
    // The global pass's emitters and streams: the light tracer follows the same photons.
    std::vector<PhotonEmitter> emitters =
        planPhotonPass(scene, opt, PhotonPass::Global, maps, figures);
    setEmissionStats(scene, figures, stats);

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
                        invalid[i] += !connect(scene, sp, power, rng, splats[i]);
                    },
                    [&](const MediumEvent& e, Vec3 wp, int medium, const RGB& power, bool, int) {
                        invalid[i] += !connectInMedium(scene, e, wp, medium, power, rng, splats[i]);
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
