// An SPPM run as `photonmap render --integrator sppm` and `photonmap resume` start it: the
// scene built, the passes run to a target or a time budget, the image (and checkpoint) written
// at snapshots and at the end. Fresh runs start from the initial state; resumed ones from a
// checkpoint's (io/checkpoint.h), bit for bit as if never stopped (docs/sppm.md).
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/stats.h"
#include "distributed/cluster.h"
#include "io/checkpoint.h"
#include "render/progress.h"
#include "render/sppm.h"
#include "scene/scene.h"
#include "scene/scene_description.h"

namespace pm {

/// What an SPPM run renders and where it writes.
struct SppmJob {
    SceneDescription desc;
    /// Scene path and hashes, and the image path (ck.output; empty: no file). Resumed: the
    /// state and settings too.
    SppmCheckpoint checkpoint;
    bool resumed = false;
    int passes = 0;  ///< passes in total, those of a resumed state included
    std::optional<double> seconds, writeEvery;
    std::string checkpointPath;  ///< empty: none is written
};

/// What a checkpoint records of the scene at `scenePath` (empty: the built-in scene): every file
/// it was read from, hashed; the built-in scene's text.
std::vector<SceneInput> sceneInputs(const std::string& scenePath, const SceneDescription& desc);

/// A fresh job: `desc` (integrator sppm) from `scenePath`, its image to `output` (empty: none).
SppmJob freshSppmJob(SceneDescription desc, const std::string& scenePath, const std::string& output,
                     int passes);

/// What `photonmap resume` may change of a checkpoint's run.
struct ResumeRequest {
    std::string output;  ///< empty: the first run's
    std::optional<int> passes;
    std::optional<double> seconds, writeEvery;
};

/// Reads the checkpoint and its scene, refusing a scene whose files changed since (pm::Error),
/// and resolves the passes: --passes, else with --time alone as many as it allows, else the
/// first run's target (and its budget). The checkpoint then records this run's target.
SppmJob resumedSppmJob(const std::filesystem::path& checkpoint, const ResumeRequest& request);

/// One SPPM run: the constructor builds the scene and the renderer (every rank together: all
/// throw if one cannot), run() runs the passes.
class SppmRun {
  public:
    /// `renderCluster`: the cluster the passes run on (`cluster` itself, or one injecting
    /// faults); both must outlive the run.
    SppmRun(SppmJob job, const Cluster& cluster, const Cluster& renderCluster);
    SppmRun(const SppmRun&) = delete;
    SppmRun& operator=(const SppmRun&) = delete;

    /// Runs the passes until the target, the budget or `cancel`, rank 0 writing the image and
    /// checkpoint at every snapshot and at the end; returns the stats of the run (timings from
    /// the constructor on, peak memory). A job that writes no snapshots (no writeEvery) calls
    /// `onPass` instead, with the passes done, after a pass at most every `onPassSeconds`.
    Stats run(const std::atomic<bool>* cancel, Progress::Style progress,
              const std::function<void(int passes)>& onPass = {}, double onPassSeconds = 0.25);

    const SppmState& state() const { return job_.checkpoint.state; }
    Image image() const { return sppm_->image(state()); }
    const SppmJob& job() const { return job_; }

  private:
    void save(const SppmState& state) const;

    SppmJob job_;
    const Cluster& cluster_;
    std::chrono::steady_clock::time_point start_;
    std::optional<Scene> scene_;
    std::optional<SppmRenderer> sppm_;
};

}  // namespace pm
