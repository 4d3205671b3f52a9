#include "app/interrupt.h"

#include <pthread.h>
#include <unistd.h>

#include <csignal>
#include <stdexcept>
#include <system_error>
#include <thread>

namespace pm::app {
namespace {

std::atomic<bool> gStarted{false};
std::atomic<bool> gInScope{false};
std::atomic<bool> gInterrupted{false};
std::atomic<int> gSignal{0};

sigset_t interruptSignals() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    return set;
}

/// Outside a scope: the signal's disposition as if it had not been blocked, in this thread (the
/// default ends the process by the signal, as a shell or mpirun expects; another handler runs).
void passOn(int signal) {
    sigset_t one;
    sigemptyset(&one);
    sigaddset(&one, signal);
    pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
    raise(signal);
    pthread_sigmask(SIG_BLOCK, &one, nullptr);
}

[[noreturn]] void watch(sigset_t signals) {
    for (;;) {
        int signal = 0;
        if (sigwait(&signals, &signal) != 0) continue;
        if (!gInScope.load()) {
            passOn(signal);
            continue;
        }
        // The second: at once, without waiting for the work in flight or writing anything.
        if (gInterrupted.load()) _exit(128 + signal);
        gSignal.store(signal);
        gInterrupted.store(true);  // after gSignal: whoever sees the flag sees the number
        const char msg[] =
            "\nphotonmap: interrupted: finishing the work in flight (Ctrl-C again to quit now)\n";
        const ssize_t ignored = write(STDERR_FILENO, msg, sizeof msg - 1);
        (void)ignored;
    }
}

}  // namespace

void startInterruptWatcher() {
    const sigset_t signals = interruptSignals();
    sigset_t previous;
    if (const int e = pthread_sigmask(SIG_BLOCK, &signals, &previous))
        throw std::system_error(e, std::generic_category(), "blocking SIGINT and SIGTERM");
    try {
        // Detached: it waits until the process ends, whichever way.
        std::thread(watch, signals).detach();
    } catch (...) {
        pthread_sigmask(SIG_SETMASK, &previous, nullptr);  // no thread would take them
        throw;
    }
    gStarted.store(true);
}

InterruptScope::InterruptScope() {
    if (!gStarted.load()) throw std::logic_error("InterruptScope without startInterruptWatcher()");
    gInScope.store(true);
}

InterruptScope::~InterruptScope() { gInScope.store(false); }

const std::atomic<bool>& interrupted() { return gInterrupted; }

int interruptSignal() { return gSignal.load(); }

}  // namespace pm::app
