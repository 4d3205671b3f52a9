// Faults on several ranks (docs/distributed.md): mpirun jobs of the photonmap CLI in which one
// rank is made to fail (the hidden --fail-rank / --fail-at options) while loading or midway. Every
// job must end, non-zero, with one message naming the rank and the reason; SPPM's last
// checkpoint must survive and resume, under another number of ranks, to the image of an
// uninterrupted run. This binary runs as one process: it starts the mpirun jobs itself.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "temp_dir.h"

namespace pm {
namespace {

namespace fs = std::filesystem;

struct Job {
    int exitCode = 0;  ///< −1 if it had to be killed
    std::string err;   ///< stderr and stdout
};

/// Runs `ranks` ranks of `photonmap ARGS` (split at spaces) under mpirun in `dir`, or the plain
/// binary for ranks = 0. A job still running after 60 s is killed and counts as a hang.
Job photonmap(int ranks, const std::string& args, const fs::path& dir) {
    std::vector<std::string> words;
    if (ranks > 0)
        words = {PM_MPIEXEC, "--allow-run-as-root", "--oversubscribe", "--bind-to", "none",
                 "-np",      std::to_string(ranks)};
    words.push_back(PM_CLI_PATH);
    std::istringstream in(args);
    for (std::string w; in >> w;) words.push_back(w);
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    const fs::path log = dir / "log.txt";
    const std::string d = dir.string(), l = log.string();
    pid_t pid = fork();
    if (pid == 0) {  // only async-signal-safe calls before exec
        setpgid(0, 0);
        if (chdir(d.c_str()) != 0) _exit(127);
        int fd = open(l.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd < 0) _exit(127);
        dup2(fd, STDERR_FILENO);
        dup2(fd, STDOUT_FILENO);
        execv(argv[0], argv.data());
        _exit(127);
    }
    Job run;
    int status = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (waitpid(pid, &status, WNOHANG) == 0) {
        if (std::chrono::steady_clock::now() > deadline) {
            kill(-pid, SIGKILL);
            waitpid(pid, &status, 0);
            status = -1;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    run.exitCode = status == -1 ? -1 : WIFEXITED(status) ? WEXITSTATUS(status) : 128;
    run.err = test::readFile(log);
    return run;
}

size_t occurrences(const std::string& text, const std::string& part) {
    size_t n = 0;
    for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
    return n;
}

class MpiFaults : public ::testing::Test {
  protected:
    void SetUp() override { dir_ = test::freshTestDirectory("pm-mpi-faults"); }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
    const std::string scene_ = std::string(PM_SOURCE_DIR) + "/scenes/cornell-box.json";
    /// A small photon-mapper render.
    const std::string small_ = "render " + scene_ +
                               " --width 32 --height 32 --spp 1 --photons 20000 "
                               "--caustic-photons 5000 --gather-rays 4 -q";
};

TEST_F(MpiFaults, RankFailingAtStartStopsEveryRankWithOneMessage) {
    Job r = photonmap(2, small_ + " -o out.png --fail-rank 1 --fail-at start", dir_);
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_EQ(occurrences(r.err,
                          "photonmap: error: rank 1 of 2: failure injected for testing "
                          "(--fail-at start)"),
              1u)
        << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out.png"));
}

TEST_F(MpiFaults, SceneNoRankCanReadIsOneMessage) {
    Job r = photonmap(3, "render missing.json -o out.png -q", dir_);
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_EQ(occurrences(r.err, "photonmap: error: ranks 0, 1, 2 of 3: missing.json"), 1u)
        << r.err;
    EXPECT_EQ(occurrences(r.err, "missing.json"), 1u) << r.err;
}

TEST_F(MpiFaults, RankFailingMidwayEndsTheJobWithItsMessage) {
    // Collective 1 is the global photons' gather: rank 0 waits there for rank 1.
    for (int at : {1, 6}) {
        Job r = photonmap(2, small_ + " -o out.png --fail-rank 1 --fail-at " + std::to_string(at),
                          dir_);
        EXPECT_NE(r.exitCode, 0) << r.err;
        EXPECT_NE(r.exitCode, -1) << "hang: " << r.err;
        EXPECT_EQ(occurrences(r.err,
                              "photonmap: error: rank 1 of 2: failure injected for "
                              "testing at collective " +
                                  std::to_string(at)),
                  1u)
            << r.err;
        EXPECT_FALSE(fs::exists(dir_ / "out.png"));
    }
}

TEST_F(MpiFaults, SppmCheckpointSurvivesAFailedRankAndResumesOnOtherRankCounts) {
    const std::string sppm = "render " + scene_ +
                             " --integrator sppm --width 32 --height 32 --photons-per-pass 5000 "
                             "--seed 5 -q";
    // The reference: 8 passes, one process, uninterrupted.
    Job ref = photonmap(0, sppm + " --passes 8 -o ref.pfm", dir_);
    ASSERT_EQ(ref.exitCode, 0) << ref.err;
    // Two ranks, a checkpoint after every pass; rank 1 fails in pass 3 (a pass is 5 collectives:
    // the stop agreement, the visible points' count, the photons that reached them, the guided
    // emission's cells, the deposits), rank 0 waits for it there.
    Job failed = photonmap(2,
                           sppm +
                               " --passes 8 -o out.pfm --checkpoint ck.bin --write-every 0.001 "
                               "--fail-rank 1 --fail-at 15",
                           dir_);
    EXPECT_NE(failed.exitCode, 0) << failed.err;
    EXPECT_NE(failed.exitCode, -1) << "hang: " << failed.err;
    EXPECT_EQ(occurrences(failed.err, "rank 1 of 2: failure injected for testing at collective 15"),
              1u)
        << failed.err;
    ASSERT_TRUE(fs::exists(dir_ / "ck.bin")) << failed.err;
    fs::copy_file(dir_ / "ck.bin", dir_ / "ck1.bin");
    // Resumed on 3 ranks, and on one process, to the reference's 8 passes: the same image.
    Job three = photonmap(3, "resume ck.bin -o three.pfm --passes 8 -q", dir_);
    ASSERT_EQ(three.exitCode, 0) << three.err;
    Job one = photonmap(0, "resume ck1.bin -o one.pfm --passes 8 -q", dir_);
    ASSERT_EQ(one.exitCode, 0) << one.err;
    const std::string reference = test::readFile(dir_ / "ref.pfm");
    EXPECT_FALSE(reference.empty());
    EXPECT_EQ(test::readFile(dir_ / "three.pfm"), reference);
    EXPECT_EQ(test::readFile(dir_ / "one.pfm"), reference);
}

}  // namespace
}  // namespace pm
