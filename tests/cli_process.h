// Running the photonmap binary as a child process in tests that signal it (SIGINT, SIGTERM,
// SIGKILL): start it without waiting, then collect its exit status.
#pragma once

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace pm::test {

/// Starts `photonmap ARGS` (split at spaces) in `dir`, its stderr into `errFile`.
inline pid_t startCli(const std::string& args, const std::filesystem::path& dir,
                      const std::filesystem::path& errFile) {
    std::istringstream in(args);
    std::vector<std::string> words{PM_CLI_PATH};
    for (std::string w; in >> w;) words.push_back(w);
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    const std::string d = dir.string(), err = errFile.string();
    pid_t pid = fork();
    if (pid == 0) {  // only async-signal-safe calls before exec
        if (chdir(d.c_str()) != 0) _exit(127);
        int fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd < 0) _exit(127);
        dup2(fd, STDERR_FILENO);
        execv(argv[0], argv.data());
        _exit(127);
    }
    return pid;
}

/// Waits for the child: its exit code, or −signal if a signal ended it.
inline int waitCli(pid_t pid) {
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

}  // namespace pm::test
