#include "render/sppm.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <span>
#include <string>

#include "core/error.h"
#include "core/parallel.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "core/sobol.h"
#include "photon/disc_coverage.h"
#include "photon/emission_pilot.h"
#include "photon/photon_tracer.h"
#include "photon/radiance_estimate.h"
#include "render/medium_direct.h"
#include "render/visible_point_grid.h"
#include "scene/medium_walk.h"
#include "scene/scene.h"
#include "scene/shading_point.h"

namespace pm {
namespace {

constexpr uint64_t kCameraStream = 4;    ///< after the photon tracer's 1, 2 and the camera's 3
constexpr uint64_t kCoverageStream = 5;  ///< the visible points' disc-coverage probes
/// A camera path's dimensions drawn from the padded Sobol' sequence, the rest independent: 8
/// cover a directly seen diffuse point's pixel, lobe choice and light sample (measured on the
/// Cornell box: 2 or 4 gain nothing, 8 and 16 the same 10%; docs/performance.md).
constexpr int kSobolDimensions = 8;
constexpr int kRadiusRays = 8;  ///< per side of the grid sppmDefaultRadius probes
constexpr float kRadiusFootprints = 2;
/// Guided emission (guidedImportance): the prior's photons κ and the share of each pass's photons
/// emitted uniformly, so that a photon's weight stays below 1 / 0.25. Chosen on classroom at
/// 60 s (one thread; clamped RMSE 0.255 unguided) and tests/sppm_test.cpp's window room at 16
/// passes: κ = 1 kept the room's error below the uniform emission's but lost half of
/// classroom's gain (0.150 against 0.120 at κ = 0.02); no prior, the weighted credit alone,
/// gained most on classroom (0.096) and lost on the room (with a share from the credit's
/// spread: RMSE 0.04 to 0.07 against 0.031 to 0.035 uniform); a share of 0.1 gave classroom
/// 0.117 and the room more error than 0.25. docs/rendering.md.
constexpr double kGuidePrior = 0.02, kGuidedUniformShare = 0.25;

/// Where a pass's camera path ended: on a diffuse or glossy surface (sp), or at a real
/// collision in a medium (a volumetric visible point: p, wo and the medium's phase function).
struct VisiblePoint {
    std::optional<ShadingPoint> sp;  ///< empty for a volumetric point
    Vec3 p;
    Vec3 wo;                                  ///< toward the camera (volumetric points)
    int medium = -1;                          ///< the medium of a volumetric point
    const HenyeyGreenstein* phase = nullptr;  ///< its phase function
    /// Path throughput from the camera; for a volumetric point also the albedo over σt, as the
    /// collision estimator weighs the volume photons' σt L_s (render/medium_direct.h).
    RGB beta;
    uint32_t pixel;
    /// The camera path's scattering events up to this point's included: a photon deposits
    /// here only if its own events (the shared one once) keep the path within max_depth.
    int events = 1;
};

/// A photon's emitter and the guide's cell it left through.
struct EmissionCell {
    uint32_t emitter, cell;
};

/// A guided pass's importance of each of an emitter's cells: the share v_c of its photons that
/// reach a visible point, estimated from the photons of the passes before as
/// (V_c + κ) / (m_c + κ / v̄), with V_c the photons that did and m_c those the cell emitted
/// (both summed over the cell's neighbours in position) and v̄ = Σ V / Σ m the emitter's share:
/// a prior of κ photons at the emitter's share keeps a cell of few photons near v̄ until its
/// own say otherwise, so that a cell which has not yet found a visible point is not starved
/// (its photons would carry large weights: a room's first passes through a window find few
/// of the cells that see it), while one that has sent many photons without is. Empty while
/// no photon has reached one (the guide stays uniform).
std::vector<double> guidedImportance(const EmissionGuide& guide, std::span<const double> visible,
                                     std::span<const double> photons) {
    double reached = 0, emitted = 0;
    for (size_t c = 0; c < visible.size(); ++c) {
        reached += visible[c];
        emitted += photons[c];
    }
    if (!(reached > 0 && emitted > 0)) return {};
    const double prior = emitted / reached;  // photons per one that reaches a point: 1 / v̄
    std::vector<double> v = guide.neighbourhoodSums(visible);
    const std::vector<double> m = guide.neighbourhoodSums(photons);
    for (size_t c = 0; c < v.size(); ++c)
        v[c] = (v[c] + kGuidePrior) / (m[c] + kGuidePrior * prior);
    return v;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// One camera path of pixel (x, y): emitted light seen directly or through mirrors and glass,
/// and direct light at its glossy vertices and the visible point (light and BSDF sampling,
/// MIS), into L; the visible point, if the path reaches a diffuse surface or collides in a
/// medium (delta tracking, as the photon mapper's camera rays: there L takes the medium's
/// emission and single scattering, and the point is volumetric). At each hit the diffuse,
/// glossy or specular lobes are chosen by their mean albedo (docs/sppm.md, step 1), so a
/// surface of several kinds is handled without branching. The path starts at an offset from the
/// pixel's centre drawn from the pixel filter, with the filter's sign (and its normalisation, for
/// filters with negative lobes) in the throughput: a pass's pixel is one sample of ∫ f L / ∫ f.
std::optional<VisiblePoint> cameraPath(const Scene& scene, int x, int y, Rng& rng, RGB& L) {
    float jx = rng.uniform(), jy = rng.uniform();
    float lu = 0.5f, lv = 0.5f;  // a thin lens draws its point (a pinhole draws nothing more)
    if (!scene.camera().isPinhole()) lu = rng.uniform(), lv = rng.uniform();
    const PixelFilter& filter = scene.filter();
    const PixelFilter::Sample fs = filter.sample({jx, jy});
    Ray ray = scene.camera().generateRay(static_cast<float>(x) + (0.5f + fs.offset.x),
                                         static_cast<float>(y) + (0.5f + fs.offset.y), lu, lv);
    RGB beta(fs.weight * filter.signedNormalization());
    const uint32_t pixel = static_cast<uint32_t>(y) * scene.camera().width() + x;
    int medium = scene.cameraMedium();
    bool countEmission = true;  // false right after a glossy vertex: its direct light has it
    for (int depth = 0; depth < scene.settings().maxDepth; ++depth) {
        SpectralMis mis = startPath(scene, rng);
        const MediumStep step = nextEvent(scene, ray, medium, rng, mis, beta);
        if (step.kind == MediumStep::Kind::Absorbed) break;
        beta *= mis.weight();
        if (step.kind == MediumStep::Kind::Escaped) {
            if (const Light* env = scene.environment(); env && countEmission)
                L += beta * env->emittedRadiance(ray.d, ray.d);
            break;
        }
        if (step.kind == MediumStep::Kind::Medium) {
            const MediumEvent& e = step.event;
            EstimateScratch none;  // no volume map: the photons come to the point instead
            L += beta *
                 mediumInScattered(scene, e, -ray.d, medium, nullptr, EstimateOptions{}, rng, none);
            const RGB sigmaT = e.at.sigmaA + e.at.sigmaS;
            RGB w = beta * e.at.albedo();
            for (int c = 0; c < 3; ++c) w[c] = sigmaT[c] > 0 ? w[c] / sigmaT[c] : 0.0f;
            return VisiblePoint{std::nullopt,
                                e.p,
                                -ray.d,
                                medium,
                                &scene.media()[static_cast<size_t>(medium)].phase(),
                                w,
                                pixel,
                                depth + 1};
        }
        const SurfaceHit& hit = step.hit;
        ShadingPoint sp(scene, hit, -ray.d, TransportMode::Radiance, medium);
        if (hit.emitter >= 0 && countEmission)
            L += beta * scene.lights()[static_cast<size_t>(hit.emitter)].emittedRadiance(
                            sp.wo, hit.ng, hit.uv);
        const Bsdf& bsdf = sp.bsdf();
        const float wd = bsdf.albedo(LobeFlags::Diffuse).average();
        const float wg = bsdf.albedo(LobeFlags::Glossy).average();
        const float ws = bsdf.albedo(LobeFlags::Specular).average();
        const float total = wd + wg + ws;
        if (!(total > 0)) break;
        const float u = rng.uniform() * total;
        if (u < wd) {
            beta *= total / wd;
            L += beta * sp.directLight(rng, LobeFlags::Diffuse);
            return VisiblePoint{sp, sp.p, sp.wo, -1, nullptr, beta, pixel, depth + 1};
        }
        if (u < wd + wg) {
            // Glossy lobes are followed, not estimated: a density estimate of a narrow lobe
            // finds almost no photon within it (a near-mirror coat's reflection). Their direct
            // light is this vertex's (both strategies), so the next hit's emission is not.
            beta *= total / wg;
            L += beta * sp.directLight(rng, LobeFlags::Glossy);
            const float ul = rng.uniform(), uc = rng.uniform(), u1 = rng.uniform(),
                        u2 = rng.uniform();
            std::optional<LobeSample> s = bsdf.sample(LobeFlags::Glossy, ul, uc, Vec2(u1, u2));
            if (!s || s->weight.isBlack()) break;
            beta *= s->weight;
            ray = sp.spawn(s->wi);
            medium = sp.mediumToward(s->wi);
            countEmission = false;
            continue;
        }
        const float uc = rng.uniform();
        std::optional<LobeSample> s =
            bsdf.sample(LobeFlags::Specular, (u - wd - wg) / ws, uc, Vec2());
        if (!s || s->weight.isBlack()) break;
        beta *= s->weight * (total / ws);
        ray = sp.spawn(s->wi);
        medium = sp.mediumToward(s->wi);
        countEmission = true;
    }
    return std::nullopt;
}

}  // namespace

/// Kept from pass to pass: allocating them afresh costs page faults (a sixth of the run).
struct SppmRenderer::PassBuffers {
    explicit PassBuffers(size_t pixels)
        : found(pixels), deposits(new std::atomic<int64_t>[4 * pixels]), sums(4 * pixels) {}
    std::vector<std::optional<VisiblePoint>> found;  ///< per pixel
    std::vector<const VisiblePoint*> vps;            ///< the found ones, in pixel order
    std::vector<Vec3> positions;
    std::vector<float> radii;  ///< the found ones' current radii
    VisiblePointGrid grid;
    double cameraSeconds = 0;     ///< the last pass's camera paths (the rest is its photons)
    std::vector<float> coverage;  ///< per found point: its disc's share on its surface
    /// Per visible point j: Φ as fixed point in [3j, 3j + 3), the photon count M at 3n + j.
    std::unique_ptr<std::atomic<int64_t>[]> deposits;
    /// The deposits summed over the cluster's ranks, in the same layout.
    std::vector<int64_t> sums;
};

size_t sppmBytesPerPixel() {
    // The state (radius 4 B, three doubles of flux and of direct light, one of count), the
    // pass's visible point with its BSDF, its pointer, position and radius, and its grid
    // entry (a sort key, position and squared radius, index, two hash slots). The deposits
    // are counted apart.
    return 4 + 7 * sizeof(double) + sizeof(std::optional<VisiblePoint>) + sizeof(void*) +
           sizeof(Vec3) + sizeof(float) + 8 + 16 + 4 + 8;
}

float sppmDefaultRadius(const Scene& scene) {
    const Camera& camera = scene.camera();
    std::vector<float> distances;
    for (int j = 0; j < kRadiusRays; ++j)
        for (int i = 0; i < kRadiusRays; ++i) {
            Ray ray = camera.generateRay((i + 0.5f) * camera.width() / kRadiusRays,
                                         (j + 0.5f) * camera.height() / kRadiusRays);
            SurfaceHit hit;
            if (scene.intersect(ray, hit)) distances.push_back(hit.t * length(ray.d));
        }
    float distance;
    if (!distances.empty()) {
        const auto middle = distances.begin() + static_cast<std::ptrdiff_t>(distances.size() / 2);
        std::nth_element(distances.begin(), middle, distances.end());
        distance = distances[distances.size() / 2];
    } else {
        distance = length((scene.bounds().lo + scene.bounds().hi) * 0.5f - camera.desc().position);
    }
    float r = kRadiusFootprints * distance * std::sqrt(camera.pixelArea());
    // A camera inside a point-sized scene: the radius still must be positive.
    return r > 0 && std::isfinite(r) ? r : 1e3f * scene.epsilon();
}

SppmRenderer::SppmRenderer(const Scene& scene, const Cluster* cluster)
    : scene_(scene), cluster_(cluster ? *cluster : local_) {
    const RenderSettings& s = scene.settings();
    if (s.photonsPerPass < 1) throw Error("sppm: photons per pass must be at least 1");
    if (!(s.alpha > 0 && s.alpha < 1)) throw Error("sppm: alpha must lie in (0, 1)");
    if (s.initialRadius && !(*s.initialRadius > 0 && std::isfinite(*s.initialRadius)))
        throw Error("sppm: the initial radius must be a finite number > 0");
    initialRadius_ = s.initialRadius.value_or(sppmDefaultRadius(scene));
    PhotonTracingOptions opt;
    opt.globalPhotons = s.photonsPerPass;
    opt.projectionMaps = s.projectionMaps;
    opt.projectionResolution = s.projectionResolution;
    opt.maxDepth = s.maxDepth;
    opt.guideEmission = s.guidesEmission(Integrator::Sppm);
    emitters_ = planPhotonPass(scene, opt, PhotonPass::Global, maps_, lightStats_);
    if (s.guidesEmission(Integrator::Sppm)) {
        creditOffsets_.push_back(0);
        for (const EmissionGuide& g : uniformGuides(emitters_))
            creditOffsets_.push_back(creditOffsets_.back() + g.cells());
    }
    // Deposits are summed as 64-bit fixed-point integers: integer addition is associative, so
    // the sums are the same whatever order the threads add in (a float atomic add would not
    // be), and one atomic per channel needs no per-thread copies of the image. A photon's
    // power maps to 2^30 units, so a deposit Φ f_r (f_r ≤ 1/π diffuse) is ~2^28 units:
    // resolution 2^-28 relative, finer than a float's, and room for 2^33 deposits per pixel
    // and pass.
    float maxPower = 0;
    for (const PhotonEmitter& em : emitters_)
        maxPower = std::max(maxPower, em.power.maxComponent());
    fixedScale_ = maxPower > 0 ? std::ldexp(1.0, 30) / maxPower : 1.0;
}

SppmState SppmRenderer::initialState() const {
    SppmState st;
    st.width = scene_.camera().width();
    st.height = scene_.camera().height();
    const size_t n = static_cast<size_t>(st.width) * st.height;
    st.radius.assign(n, initialRadius_);
    st.count.assign(n, 0.0);
    st.flux.assign(n, {0, 0, 0});
    st.direct.assign(n, {0, 0, 0});
    st.emissionVisible.assign(creditOffsets_.empty() ? 0 : creditOffsets_.back(), 0.0);
    st.emissionPhotons = st.emissionVisible;
    return st;
}

void SppmRenderer::checkState(const SppmState& st) const {
    const int w = scene_.camera().width(), h = scene_.camera().height();
    if (st.width != w || st.height != h)
        throw Error("sppm: the state is for a " + std::to_string(st.width) + "x" +
                    std::to_string(st.height) + " image, the scene renders " + std::to_string(w) +
                    "x" + std::to_string(h));
    const size_t n = static_cast<size_t>(w) * h;
    if (st.pass < 0 || st.radius.size() != n || st.count.size() != n || st.flux.size() != n ||
        st.direct.size() != n)
        throw Error("sppm: the state's pixel arrays do not match its size");
    const size_t cells = creditOffsets_.empty() ? 0 : creditOffsets_.back();
    if (st.emissionVisible.size() != cells || st.emissionPhotons.size() != cells)
        throw Error("sppm: the state has " + std::to_string(st.emissionVisible.size()) +
                    " emission cells, the scene's guided emission " + std::to_string(cells));
}

std::array<int64_t, 2> SppmRenderer::runPass(SppmState& st, PassBuffers& buffers) const {
    const RenderSettings& s = scene_.settings();
    const int w = st.width, h = st.height;
    const auto pass = static_cast<uint64_t>(st.pass);

    // 1. Camera paths, one per pixel, each from its own stream of (seed, pass, pixel).
    const auto cameraStart = std::chrono::steady_clock::now();
    std::vector<std::optional<VisiblePoint>>& found = buffers.found;
    const uint64_t sobolSeed = streamId(s.seed, kCameraStream);
    parallelFor(static_cast<size_t>(h), [&](size_t row) {
        const int y = static_cast<int>(row);
        for (int x = 0; x < w; ++x) {
            const size_t i = static_cast<size_t>(y) * w + x;
            Rng rng(s.seed, streamId(streamId(kCameraStream, pass), i));
            // The path's first dimensions (the pixel and its light sample, for a diffuse
            // point seen directly) stratified over the pixel's passes.
            std::array<float, kSobolDimensions> u;
            paddedSobol(streamId(sobolSeed, i), static_cast<uint32_t>(pass), u);
            rng.setPrefix(u);
            RGB L;
            found[i] = cameraPath(scene_, x, y, rng, L);
            if (!L.isFinite()) continue;  // dropped, as the path tracer drops it
            st.direct[i][0] += L.r;
            st.direct[i][1] += L.g;
            st.direct[i][2] += L.b;
        }
    });
    std::vector<const VisiblePoint*>& vps = buffers.vps;
    std::vector<Vec3>& positions = buffers.positions;
    std::vector<float>& radii = buffers.radii;
    vps.clear();
    positions.clear();
    radii.clear();
    for (std::optional<VisiblePoint>& v : found)
        if (v && !v->beta.isBlack() && v->beta.isFinite()) {
            positions.push_back(v->p);
            radii.push_back(st.radius[v->pixel]);
            vps.push_back(&*v);
        }
    // The part of each surface point's disc that its surface covers (photon/disc_coverage.h):
    // its photons are divided by that area, not the whole disc, so thin objects and edges are
    // not dark. From its own stream of (seed, pass, pixel), as the camera path.
    std::vector<float>& coverage = buffers.coverage;
    coverage.assign(vps.size(), 1.0f);
    if (s.discCoverage)
        parallelFor(vps.size(), [&](size_t j) {
            const VisiblePoint& vp = *vps[j];
            if (!vp.sp) return;
            Rng rng(s.seed, streamId(streamId(kCoverageStream, pass), vp.pixel));
            coverage[j] = rimCheckedDiscCoverage(scene_, vp.p, vp.sp->ng, radii[j],
                                                 kPlaneDistanceFraction * radii[j], rng);
        });
    buffers.cameraSeconds = secondsSince(cameraStart);
    st.pass += 1;
    if (cluster_.size() > 1) {
        // The deposits are summed point by point: the ranks must have found the same points
        // (they do, from the same streams, unless their CPUs round differently).
        const auto n = static_cast<double>(vps.size());
        std::array<double, 2> range{n, -n};
        cluster_.allreduceMax(range);
        if (range[0] != n || -range[1] != n)
            throw Error("sppm: the ranks found different visible points (" +
                        std::to_string(static_cast<int64_t>(-range[1])) + " to " +
                        std::to_string(static_cast<int64_t>(range[0])) +
                        "): run all ranks on one kind of CPU");
    }
    if (vps.empty()) return {0, 0};

    // 2. The grid, and 3. the photons of this pass deposited at the visible points.
    VisiblePointGrid& grid = buffers.grid;
    grid.build(positions, radii);
    std::atomic<int64_t>* phi = buffers.deposits.get();
    std::atomic<int64_t>* hits = phi + 3 * vps.size();
    parallelFor(4 * vps.size(), [&](size_t k) { phi[k].store(0, std::memory_order_relaxed); });
    const double scale = fixedScale_;
    auto fixed = [scale](float v) {
        return static_cast<int64_t>(std::llround(std::min(static_cast<double>(v) * scale, 0x1p62)));
    };
    auto deposit = [&](uint32_t j, const RGB& v) {
        if (v.isBlack() || !v.isFinite()) return;
        std::atomic<int64_t>* pj = phi + 3 * size_t{j};
        pj[0].fetch_add(fixed(v.r), std::memory_order_relaxed);
        pj[1].fetch_add(fixed(v.g), std::memory_order_relaxed);
        pj[2].fetch_add(fixed(v.b), std::memory_order_relaxed);
        hits[j].fetch_add(1, std::memory_order_relaxed);
    };
    // Guided emission: each pass's density from the counts of the passes before it.
    std::vector<PhotonEmitter> emitters = emitters_;
    std::vector<EmissionGuide> guides;
    if (!creditOffsets_.empty()) {
        guides = uniformGuides(emitters_);
        for (size_t e = 0; e < guides.size(); ++e) {
            const size_t first = creditOffsets_[e], n = guides[e].cells();
            const std::vector<double> importance =
                guidedImportance(guides[e], std::span(st.emissionVisible).subspan(first, n),
                                 std::span(st.emissionPhotons).subspan(first, n));
            if (!importance.empty()) guides[e].setImportance(importance, kGuidedUniformShare);
            emitters[e].guide = &guides[e];
        }
    }
    // This rank's share of the photons: whole blocks, as the photon tracer shares them.
    const std::vector<PhotonBlock> all = photonBlocks(emitters);
    const Share share = shareOf(all.size(), cluster_.rank(), cluster_.size());
    const std::vector<PhotonBlock> blocks(all.begin() + static_cast<ptrdiff_t>(share.begin),
                                          all.begin() + static_cast<ptrdiff_t>(share.end));
    const uint64_t passSeed = streamId(s.seed, pass);
    // Guided emission: the cells of the photons that reached a visible point, per block.
    std::vector<std::vector<EmissionCell>> reached(guides.empty() ? 0 : blocks.size());
    std::atomic<int64_t> inView{0};
    parallelFor(blocks.size(), [&](size_t bi) {
        int64_t blockInView = 0;
        const PhotonBlock& b = blocks[bi];
        const PhotonEmitter& em = emitters[b.emitter];
        for (int64_t p = b.begin; p < b.end; ++p) {
            Rng rng(passSeed, streamId(em.stream, static_cast<uint64_t>(p)));
            const PhotonStart start = emitPhoton(scene_, em, rng);
            bool visible = false;
            walkPhotonFrom(
                scene_, start, PhotonPass::Global, s.maxDepth, rng,
                [&](const SurfaceHit& hit, const ShadingPoint& psp, const RGB& power, bool,
                    int depth) {
                    // Direct light is the camera pass's light sample (a light's, not an
                    // emissive medium's).
                    if (depth == 0 && em.directByLightSampling()) return;
                    grid.forEachWithin(hit.p, [&](uint32_t j) {
                        const VisiblePoint& vp = *vps[j];
                        // The photon's depth + 1 events, this one shared with the point's.
                        if (!vp.sp || depth + vp.events > s.maxDepth) return;
                        // With disc coverage only its own surface's photons, as the photon
                        // mapper's estimates take (photon/radiance_estimate.h).
                        if (s.discCoverage && (dot(psp.ng, vp.sp->ng) < kMinNormalCosine ||
                                               std::abs(dot(hit.p - vp.p, vp.sp->ng)) >
                                                   kPlaneDistanceFraction * radii[j]))
                            return;
                        visible = true;
                        deposit(j, power * vp.sp->bsdf().f(psp.wo, LobeFlags::Diffuse));
                    });
                },
                [&](const MediumEvent& e, Vec3 wp, int medium, const RGB& power, bool, int depth) {
                    // Single scattering is the camera pass's too.
                    if (depth == 0 && em.directByLightSampling()) return;
                    grid.forEachWithin(e.p, [&](uint32_t j) {
                        const VisiblePoint& vp = *vps[j];
                        if (vp.sp || vp.medium != medium || depth + vp.events > s.maxDepth) return;
                        const float r = radii[j];
                        // The sphere's volume (4/3) π r³ is the disc's π r² times 4r/3: the
                        // 3/(4r) here lets the pixel's π r² normalise both (the update keeps
                        // τ/r², so each pass's deposits keep that pass's r).
                        visible = true;
                        deposit(j, power * (vp.phase->p(vp.wo, wp) * 0.75f / r));
                    });
                });
            blockInView += visible ? 1 : 0;
            if (visible && !reached.empty())
                reached[bi].push_back(
                    {static_cast<uint32_t>(b.emitter), static_cast<uint32_t>(start.cell)});
        }
        inView += blockInView;
    });
    // This pass's photons (all ranks') and those that reached a visible point.
    std::array<int64_t, 2> counts{0, inView.load()};
    for (const PhotonEmitter& em : emitters) counts[0] += em.count;
    cluster_.allreduceSum(std::span(counts).subspan(1));
    // On every rank, also one without blocks (the gather is collective).
    if (!guides.empty()) {
        // Every rank counts all ranks' photons (whole numbers: the sums are exact in any order).
        std::vector<EmissionCell> cells;
        for (const std::vector<EmissionCell>& r : reached)
            cells.insert(cells.end(), r.begin(), r.end());
        if (cluster_.size() > 1) cells = allgather(cluster_, cells);
        for (const EmissionCell& c : cells)
            st.emissionVisible[creditOffsets_[c.emitter] + c.cell] += 1;
        for (size_t e = 0; e < guides.size(); ++e)
            for (size_t c = 0; c < guides[e].cells(); ++c)
                st.emissionPhotons[creditOffsets_[e] + c] +=
                    static_cast<double>(emitters[e].count) * guides[e].probability(c);
    }

    // Integer sums over the ranks are exact: every rank updates from the same numbers.
    const std::span<int64_t> sums(buffers.sums.data(), 4 * vps.size());
    parallelFor(sums.size(), [&](size_t k) { sums[k] = phi[k].load(std::memory_order_relaxed); });
    cluster_.allreduceSum(sums);
    const int64_t* phiSum = sums.data();
    const int64_t* hitSum = phiSum + 3 * vps.size();

    // 4. The progressive update (Hachisuka & Jensen 2009, eqs. 6, 8 and 11; pbrt-v4):
    // N' = N + αM, r' = r √(N' / (N + M)), τ' = (τ + β Φ) r'² / r².
    const double alpha = s.alpha;
    parallelFor(vps.size(), [&](size_t j) {
        const int64_t m = hitSum[j];
        if (m == 0) return;
        const VisiblePoint& vp = *vps[j];
        const size_t i = vp.pixel;
        const double n = st.count[i];
        const double nNew = n + alpha * static_cast<double>(m);
        const double r = st.radius[i];
        const double rNew = r * std::sqrt(nNew / (n + static_cast<double>(m)));
        const double shrink = (rNew * rNew) / (r * r);
        const RGB beta = vp.beta / buffers.coverage[j];
        for (int c = 0; c < 3; ++c) {
            const double flux = static_cast<double>(phiSum[3 * j + c]) / scale;
            st.flux[i][c] = (st.flux[i][c] + beta[c] * flux) * shrink;
        }
        st.count[i] = nNew;
        st.radius[i] = static_cast<float>(rNew);
    });
    return counts;
}

void SppmRenderer::run(SppmState& st, const SppmControl& control, Progress::Style progressStyle,
                       Stats& stats) const {
    checkState(st);
    if (!cluster_.isRoot()) progressStyle = Progress::Style::Quiet;
    const auto t0 = std::chrono::steady_clock::now();
    auto lastSnapshot = t0;
    const int firstPass = st.pass;
    PassBuffers buffers(st.radius.size());
    // The bar's fraction is the larger of the passes' and the budget's, in millionths.
    constexpr int64_t kParts = 1000000;
    Progress progress(progressStyle, "sppm", kParts);
    int64_t shown = 0;
    const int64_t photons = std::max<int64_t>(scene_.settings().photonsPerPass, 1);
    while (st.pass < control.passes) {
        // A budget stops the run after at least one pass: an image is never left black.
        bool stop = control.seconds && st.pass > firstPass && secondsSince(t0) >= *control.seconds;
        stop = stop || (control.cancel && control.cancel->load());
        // The ranks' clocks and signals differ: all stop if one would, so none waits alone.
        if (cluster_.size() > 1) {
            std::array<double, 1> any{stop ? 1.0 : 0.0};
            cluster_.allreduceMax(any);
            stop = any[0] > 0;
        }
        if (stop) break;
        const auto tp = std::chrono::steady_clock::now();
        const std::array<int64_t, 2> emitted = runPass(st, buffers);
        stats.sppmPhotons += emitted[0];
        stats.sppmPhotonsInView += emitted[1];
        const double passSeconds = secondsSince(tp), elapsed = secondsSince(t0);
        stats.cameraSeconds += buffers.cameraSeconds;
        stats.photonTracingSeconds += passSeconds - buffers.cameraSeconds;

        double fraction =
            static_cast<double>(st.pass - firstPass) / std::max(1, control.passes - firstPass);
        if (control.seconds) fraction = std::max(fraction, elapsed / *control.seconds);
        const auto parts = static_cast<int64_t>(std::min(1.0, fraction) * kParts);
        // The bar has its own ETA; the lines print this detail only.
        char detail[128];
        const double rate = static_cast<double>(photons) / std::max(passSeconds, 1e-9);
        const double left = fraction > 0 ? elapsed * (1 - std::min(1.0, fraction)) / fraction : 0;
        if (control.passes < std::numeric_limits<int>::max())
            std::snprintf(detail, sizeof detail, "pass %d/%d, %.3g photons/s, %.1f s left", st.pass,
                          control.passes, rate, left);
        else
            std::snprintf(detail, sizeof detail, "pass %d, %.3g photons/s, %.1f s left", st.pass,
                          rate, left);
        progress.setDetail(detail);
        progress.advance(parts - shown);
        shown = parts;

        if (control.onSnapshot && control.snapshotSeconds > 0 &&
            secondsSince(lastSnapshot) >= control.snapshotSeconds) {
            control.onSnapshot(st);
            lastSnapshot = std::chrono::steady_clock::now();
        }
    }
    progress.finish();
    setEmissionStats(scene_, lightStats_, stats);
    stats.passes = st.pass;
}

Image SppmRenderer::image(const SppmState& st) const {
    checkState(st);
    Image image(st.width, st.height);
    if (st.pass == 0) return image;
    const double passes = st.pass;
    parallelFor(image.pixels.size(), [&](size_t i) {
        const double r = st.radius[i];
        const double area = passes * kPi * r * r;
        float v[3];
        for (int c = 0; c < 3; ++c)
            v[c] = static_cast<float>(st.direct[i][c] / passes + st.flux[i][c] / area);
        image.pixels[i] = RGB(v[0], v[1], v[2]);
    });
    return image;
}

Image renderSppm(const Scene& scene, Progress::Style progress, Stats& stats,
                 const Cluster* cluster) {
    SppmRenderer sppm(scene, cluster);
    SppmState state = sppm.initialState();
    SppmControl control;
    control.passes = scene.settings().passCount();
    sppm.run(state, control, progress, stats);
    return sppm.image(state);
}

}  // namespace pm
