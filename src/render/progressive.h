// Progressive rendering for the photon mapper, the path tracer and the light tracer: passes,
// each with random streams of its own (and, for the photon mapper, photon maps traced afresh,
// whose estimates shrink their radii from pass to pass: Knaus and Zwicker 2011), averaged,
// until a number of passes or a wall-clock budget. SPPM has passes of its own (render/sppm.h).
#pragma once

#include <atomic>
#include <functional>
#include <optional>

#include "core/image.h"
#include "render/progress.h"
#include "render/renderer.h"
#include "scene/render_settings.h"

namespace pm {

class Cluster;
class Scene;

/// When a progressive run stops and what it does in between.
struct ProgressiveControl {
    int passes = 1;  ///< stop after this many passes
    /// Wall-clock budget: no pass starts after it (but a run does at least one).
    std::optional<double> seconds;
    /// Set (e.g. by a signal handler): the pass in flight stops starting tiles; the image is the
    /// mean of the passes completed, or, if none is, the first pass with its tiles not started
    /// left black (counted in Stats::pixelsSkipped).
    const std::atomic<bool>* cancel = nullptr;
    /// Called after a pass when `snapshotSeconds` have passed since the last call (or the
    /// start), with the mean so far and the passes in it: the CLI writes the image there.
    double snapshotSeconds = 0;
    std::function<void(const Image&, int passes)> onSnapshot;
};

/// r_p / r_1 for pass p (0-based) of probabilistic progressive photon mapping (Knaus and
/// Zwicker 2011, eq. 13): r²_{i+1} = r²_i (i + α) / (i + 1), i = 1, 2, … Both the variance and
/// the bias of the passes' mean vanish as the passes grow, for α ∈ (0, 1).
float progressiveRadiusScale(int pass, float alpha);

/// The settings of pass p: its own seed (pass 0 keeps the scene's, so that one pass is the
/// image render() makes) and, for the photon mapper, the estimates' largest radii times
/// s = progressiveRadiusScale(p, settings.alpha) and their photon counts k times s² (at least
/// 8): a k-nearest radius shrinks with √k.
RenderSettings passSettings(const RenderSettings& settings, int pass);

/// Runs passes of scene.settings()'s integrator (not SPPM) as `control` says and returns their
/// mean, with the stats of the whole run (the passes' times summed, the last pass's maps).
/// The same seed and number of passes give the same image, bit for bit, on any number of
/// threads. With a cluster, every rank calls it (the ranks agree on when to stop).
RenderResult renderProgressive(const Scene& scene, const ProgressiveControl& control,
                               Progress::Style progress, const Cluster* cluster = nullptr);

}  // namespace pm
