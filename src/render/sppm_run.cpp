#include "render/sppm_run.h"

#include <limits>
#include <utility>

#include "core/error.h"
#include "core/peak_memory.h"
#include "default_scene.h"
#include "distributed/agreement.h"
#include "io/image_io.h"
#include "io/scene_file.h"
#include "render/memory_estimate.h"

namespace pm {

std::vector<SceneInput> sceneInputs(const std::string& scenePath, const SceneDescription& desc) {
    if (scenePath.empty()) return {{kBuiltInSceneName, fnv1a64(kDefaultSceneJson)}};
    return hashSceneInputs(desc.inputs);
}

SppmJob freshSppmJob(SceneDescription desc, const std::string& scenePath, const std::string& output,
                     int passes) {
    SppmJob job;
    job.checkpoint.scenePath =
        scenePath.empty() ? std::string() : std::filesystem::absolute(scenePath).string();
    job.checkpoint.inputs = sceneInputs(scenePath, desc);
    job.checkpoint.output = output.empty() ? output : std::filesystem::absolute(output).string();
    job.passes = passes;
    job.desc = std::move(desc);
    return job;
}

SppmJob resumedSppmJob(const std::filesystem::path& checkpoint, const ResumeRequest& request) {
    SppmJob job;
    job.resumed = true;
    job.checkpointPath = checkpoint.string();
    job.checkpoint = readCheckpoint(checkpoint);
    SppmCheckpoint& ck = job.checkpoint;
    if (!request.output.empty()) ck.output = request.output;
    std::vector<std::string> warnings;  // printed by the first run
    job.desc = loadSceneFile(ck.scenePath, &warnings);
    checkSceneInputs(checkpoint, ck.inputs, sceneInputs(ck.scenePath, job.desc));
    ck.settings.applyTo(job.desc);
    // Passes in total; with --time alone, as many as the budget allows.
    job.passes = request.passes    ? *request.passes
                 : request.seconds ? std::numeric_limits<int>::max()
                                   : ck.settings.targetPasses;
    if (request.seconds)
        job.seconds = request.seconds;
    else if (!request.passes && ck.settings.targetSeconds > 0)
        job.seconds = ck.settings.targetSeconds;
    // The checkpoint remembers this run's target for the next resume's default.
    ck.settings.targetPasses = job.passes;
    ck.settings.targetSeconds = job.seconds.value_or(0.0);
    job.writeEvery = request.writeEvery;
    return job;
}

SppmRun::SppmRun(SppmJob job, const Cluster& cluster, const Cluster& renderCluster)
    : job_(std::move(job)), cluster_(cluster), start_(std::chrono::steady_clock::now()) {
    SppmCheckpoint& ck = job_.checkpoint;
    agreeOn(cluster, [&] {
        scene_.emplace(std::move(job_.desc));
        checkMemory(*scene_, scene_->settings().maxMemoryBytes);
        sppm_.emplace(*scene_, &renderCluster);
        if (!job_.resumed) return;
        try {
            sppm_->checkState(ck.state);
        } catch (const Error& e) {
            throw Error(FileLoc{job_.checkpointPath}, e.message());
        }
    });
    if (!job_.resumed) {
        ck.state = sppm_->initialState();
        ck.settings = SppmCheckpointSettings::of(scene_->camera().desc(), scene_->settings(),
                                                 sppm_->initialRadius(), job_.passes,
                                                 job_.seconds.value_or(0.0));
    }
}

void SppmRun::save(const SppmState& state) const {
    if (!cluster_.isRoot()) return;
    const SppmCheckpoint& ck = job_.checkpoint;
    if (!ck.output.empty()) writeImage(ck.output, sppm_->image(state), scene_->settings().exposure);
    if (job_.checkpointPath.empty()) return;
    // The checkpoint holds a copy of the state: write the one being run.
    SppmCheckpoint snapshot{ck.scenePath, ck.inputs, ck.output, ck.settings, {}};
    snapshot.state = state;
    writeCheckpoint(job_.checkpointPath, snapshot);
}

Stats SppmRun::run(const std::atomic<bool>* cancel, Progress::Style progress,
                   const std::function<void(int passes)>& onPass, double onPassSeconds) {
    SppmControl control;
    control.passes = job_.passes;
    control.seconds = job_.seconds;
    control.cancel = cancel;
    if (job_.writeEvery) {
        control.snapshotSeconds = *job_.writeEvery;
        control.onSnapshot = [this](const SppmState& state) { save(state); };
    } else if (onPass) {
        control.snapshotSeconds = onPassSeconds;
        control.onSnapshot = [&onPass](const SppmState& state) { onPass(state.pass); };
    }
    Stats stats;
    sppm_->run(job_.checkpoint.state, control, progress, stats);
    save(job_.checkpoint.state);
    stats.totalSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    stats.peakMemoryBytes = peakMemoryBytes();
    return stats;
}

}  // namespace pm
