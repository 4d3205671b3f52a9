// SIGINT and SIGTERM for the command line: while a render runs, the first asks it to finish the
// work in flight and write what it has, a second ends the process at once with 128 + its number;
// at any other time they do what they would do if photonmap did not watch them.
//
// Why a thread in sigwait and no signal handler: a handler runs in whichever thread the kernel
// picks, and under ThreadSanitizer not even then: TSan's own handler only queues the signal in
// that thread and calls ours when the thread next enters an intercepted function. A oneTBB worker
// asleep in a futex never does, so both signals of a Ctrl-C, Ctrl-C could wait there for ever
// while the render ran on (docs/reliability.md, "Signals"). Instead main() blocks the two signals
// before any thread exists, every later thread inherits that mask, and one thread takes them
// with sigwait: the kernel can hand them to no other, and what follows is plain code on a plain
// thread, under any load, scheduler or sanitizer. (A child process would inherit the blocked
// mask too; photonmap starts none.)
#pragma once

#include <atomic>

namespace pm::app {

/// Blocks SIGINT and SIGTERM in the calling thread, and so in every thread created after it, and
/// starts the thread that takes them. Call it first in main(), before anything starts a thread
/// (MPI_Init, oneTBB, Embree). Throws std::system_error if it cannot.
void startInterruptWatcher();

/// While one exists, the first SIGINT or SIGTERM sets interrupted() and prints that the work in
/// flight is being finished; the second ends the process at once with 128 + its number. Outside
/// any, a signal takes its disposition as if never blocked (by default it ends the process).
class InterruptScope {
  public:
    InterruptScope();  ///< throws std::logic_error unless startInterruptWatcher() ran
    ~InterruptScope();
    InterruptScope(const InterruptScope&) = delete;
    InterruptScope& operator=(const InterruptScope&) = delete;
};

/// Set by the first signal in a scope: the cancel flag the library's renders read.
const std::atomic<bool>& interrupted();

/// That first signal's number, once interrupted() is set.
int interruptSignal();

}  // namespace pm::app
