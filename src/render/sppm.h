// Stochastic progressive photon mapping (Hachisuka & Jensen 2009, as in pbrt-v4): each pass
// traces one camera path per pixel to its first diffuse or glossy hit (the visible point, with
// direct light by light sampling there), then a pass of photons with the photon mapper's
// emission, projection maps and Russian roulette (photon/photon_walk.h), each adding to the
// visible points within their radius; then every pixel's radius shrinks and its flux is
// rescaled by the progressive rule. The estimate converges: the bias of classic photon mapping
// goes as the radius does. With guided emission each pass emits through the lights' cells in
// proportion to how often the earlier passes' photons from there reached a visible point
// (Hachisuka and Jensen 2011's photon path visibility), each photon weighted by the ratio of
// the uniform density to that one: every pass stays unbiased, whatever its density.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "core/image.h"
#include "core/stats.h"
#include "distributed/cluster.h"
#include "photon/photon_walk.h"
#include "render/progress.h"

namespace pm {

class Scene;

/// The progressive state of every pixel after `pass` passes: with the scene and its settings,
/// all a render needs to continue (the random streams derive from the seed and the pass).
struct SppmState {
    int width = 0, height = 0;
    int pass = 0;                               ///< passes done
    std::vector<float> radius;                  ///< r_i, the current search radius
    std::vector<double> count;                  ///< N_i, photons kept (α-weighted)
    std::vector<std::array<double, 3>> flux;    ///< τ_i, flux kept (already times r'²/r²)
    std::vector<std::array<double, 3>> direct;  ///< Σ over passes of emitted + direct light
    /// Guided emission: every emitter's emission cells in turn, each the number of its photons
    /// that reached a visible point, summed over the passes, and the number it was expected to
    /// emit (Σ over passes of the emitter's photons times the cell's probability); empty when
    /// unguided.
    std::vector<double> emissionVisible, emissionPhotons;
    bool operator==(const SppmState&) const = default;
};

/// When a run stops and what it does in between.
struct SppmControl {
    int passes = 0;  ///< stop when the state has this many passes in total
    /// Wall-clock budget: no pass starts after it (but a run does at least one).
    std::optional<double> seconds;
    /// Set (e.g. by a signal handler): stop after the pass in flight.
    const std::atomic<bool>* cancel = nullptr;
    /// Called after a pass when `snapshotSeconds` have passed since the last call (or the
    /// start), with the state so far: the CLI writes the image and checkpoint there.
    double snapshotSeconds = 0;
    std::function<void(const SppmState&)> onSnapshot;
};

/// The default first search radius: 2 pixel footprints at the median distance at which an
/// 8×8 grid of camera rays meets the scene (the distance to the bounds' centre if none does).
float sppmDefaultRadius(const Scene& scene);

/// Memory a pixel of an SPPM render holds (its state and the pass's visible point), without
/// the deposits (the memory estimate counts those apart).
size_t sppmBytesPerPixel();

class SppmRenderer {
  public:
    /// Plans the photon emitters (one plan for all passes: the pass changes only the seed).
    /// With a `cluster` (which must outlive the renderer) of several ranks, every rank traces
    /// all the camera paths of a pass, so all hold the same visible points, and a contiguous
    /// share of its photons; the deposits, exact integers, are summed over the ranks before the
    /// update. Every rank's state after a pass is then the single process's, bit for bit.
    explicit SppmRenderer(const Scene& scene, const Cluster* cluster = nullptr);
    // The emitters point into maps_: a copy would point into the original's.
    SppmRenderer(const SppmRenderer&) = delete;
    SppmRenderer& operator=(const SppmRenderer&) = delete;

    /// Zero passes: every pixel at the initial radius, no flux.
    SppmState initialState() const;
    /// Throws pm::Error unless `state` fits this scene's image.
    void checkState(const SppmState& state) const;
    /// Runs passes on `state` until `control` stops it; adds the light statistics and the
    /// photon tracing time to `stats`. The state after pass n is the same however the passes
    /// were split among runs, and whatever the number of threads (or ranks: on a cluster every
    /// rank calls it, the ranks stop together when one's budget or cancel says so, and rank 0
    /// alone shows progress; onSnapshot is called on every rank).
    void run(SppmState& state, const SppmControl& control, Progress::Style progress,
             Stats& stats) const;
    /// L = direct / passes + τ / (passes π r²): photon powers already carry 1/n_e (eq. 1).
    Image image(const SppmState& state) const;

    float initialRadius() const { return initialRadius_; }

  private:
    struct PassBuffers;
    /// One pass; returns its photons emitted and those that reached a visible point.
    std::array<int64_t, 2> runPass(SppmState& state, PassBuffers& buffers) const;

    const Scene& scene_;
    const LocalCluster local_;
    const Cluster& cluster_;  ///< local_ unless a cluster was given
    float initialRadius_;
    std::vector<ProjectionMap> maps_;
    std::vector<PhotonEmitter> emitters_;
    /// Guided emission: each emitter's first cell in SppmState::emissionVisible, and the end.
    std::vector<size_t> creditOffsets_;
    std::vector<LightStats> lightStats_;
    double fixedScale_;  ///< fixed-point units per watt of deposited flux
};

/// render() for Integrator::Sppm: settings().passCount() passes from the initial state.
Image renderSppm(const Scene& scene, Progress::Style progress, Stats& stats,
                 const Cluster* cluster = nullptr);

}  // namespace pm
