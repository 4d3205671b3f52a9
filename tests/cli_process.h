// Running the photonmap binary as a child process in tests that signal it (SIGINT, SIGTERM,
// SIGKILL): start it without waiting, then collect its exit status, within a bound.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace pm::test {

/// Polls `done` every 5 ms until it holds (true) or `limit` of wall-clock time has passed (false).
template <class Done>
bool pollFor(std::chrono::seconds limit, const Done& done) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (!done()) {
        if (std::chrono::steady_clock::now() > deadline) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
}

/// `photonmap ARGS` as a child process. One not waited for is killed (SIGKILL) and reaped when
/// it goes out of scope, so that a failed assertion leaves no render running on.
class CliProcess {
  public:
    /// What wait() returns for a process it had to kill.
    static constexpr int kTimedOut = 1000;

    /// Starts `photonmap ARGS` (split at spaces) in `dir`, its stderr into `errFile`.
    CliProcess(const std::string& args, const std::filesystem::path& dir,
               const std::filesystem::path& errFile) {
        std::istringstream in(args);
        std::vector<std::string> words{PM_CLI_PATH};
        for (std::string w; in >> w;) words.push_back(w);
        std::vector<char*> argv;
        for (std::string& w : words) argv.push_back(w.data());
        argv.push_back(nullptr);
        const std::string d = dir.string(), err = errFile.string();
        pid_ = fork();
        if (pid_ == 0) {  // only async-signal-safe calls before exec
            if (chdir(d.c_str()) != 0) _exit(127);
            int fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            if (fd < 0) _exit(127);
            dup2(fd, STDERR_FILENO);
            execv(argv[0], argv.data());
            _exit(127);
        }
    }
    CliProcess(CliProcess&& other) noexcept : pid_(std::exchange(other.pid_, -1)) {}
    CliProcess& operator=(CliProcess&&) = delete;
    ~CliProcess() {
        if (pid_ <= 0) return;
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
    }

    pid_t pid() const { return pid_; }
    void signal(int number) const { kill(pid_, number); }

    /// Waits for the exit: its exit code, or −signal if a signal ended it. A process still
    /// running after `limit` is killed, the test fails saying so, and kTimedOut is returned.
    int wait(std::chrono::seconds limit) {
        const pid_t pid = std::exchange(pid_, -1);
        int status = 0;
        pid_t done = 0;
        if (!pollFor(limit, [&] { return (done = waitpid(pid, &status, WNOHANG)) != 0; })) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            ADD_FAILURE() << "photonmap (pid " << pid << ") still ran after " << limit.count()
                          << " s: killed";
            return kTimedOut;
        }
        if (done != pid) {
            ADD_FAILURE() << "waitpid(" << pid << ") failed";
            return kTimedOut;
        }
        return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    }

  private:
    pid_t pid_ = -1;
};

}  // namespace pm::test
