// The parallel loops every pass runs on: oneTBB's, or in the ThreadSanitizer build the same
// loops on std::thread workers.
//
// Why two schedulers: Debian's oneTBB is not built with -fsanitize=thread, so TSan cannot see a
// task's spawn, steal and join, reports every task body as racing with the thread that spawned
// it, and suppressing oneTBB's frames also hides races between two of our task bodies. With
// PHOTONMAP_STD_THREADS (set by the PHOTONMAP_TSAN build) each loop forks plain std::threads
// and joins them: the same bodies, the same fork-join ordering, all of it visible to TSan.
// docs/reliability.md ("ThreadSanitizer") says what this checks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#if PHOTONMAP_STD_THREADS
#include <algorithm>
#include <exception>
#include <functional>
#include <thread>
#else
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_sort.h>
#include <tbb/partitioner.h>
#endif

namespace pm {

#if PHOTONMAP_STD_THREADS
namespace detail {

/// The threads a loop may use: tbb::global_control's max_allowed_parallelism, so --threads and
/// the tests' single-thread runs mean the same in this build.
size_t workerCount();

/// chunk(c) for every c in [0, chunks), claimed one at a time by workerCount() threads (the
/// caller among them). The first exception a chunk throws stops the claiming and is rethrown
/// here after every thread has joined, as tbb::parallel_for does.
void runChunks(size_t chunks, const std::function<void(size_t)>& chunk);

}  // namespace detail
#endif

/// f(i) for every i in [0, n), in parallel; the scheduler chooses how many indices a task takes.
template <class F>
void parallelFor(size_t n, const F& f) {
#if PHOTONMAP_STD_THREADS
    const size_t size = std::max<size_t>(1, n / (8 * detail::workerCount()));
    detail::runChunks((n + size - 1) / size, [&](size_t c) {
        for (size_t i = c * size, end = std::min(n, i + size); i < end; ++i) f(i);
    });
#else
    tbb::parallel_for(size_t{0}, n, f);
#endif
}

/// f(i) for every i in [0, n), each index its own task: for few items of very different cost
/// (camera tiles), where grouping them would leave a thread idle at the end.
template <class F>
void parallelForEachTask(size_t n, const F& f) {
#if PHOTONMAP_STD_THREADS
    detail::runChunks(n, f);
#else
    tbb::parallel_for(size_t{0}, n, f, tbb::simple_partitioner());
#endif
}

/// f(begin, end) on disjoint ranges that cover [0, n), none split below `grain` indices: for
/// bodies with per-range set-up (scratch buffers) worth sharing between indices.
template <class F>
void parallelForRanges(size_t n, size_t grain, const F& f) {
#if PHOTONMAP_STD_THREADS
    const size_t size = std::max<size_t>(grain, n / (8 * detail::workerCount()));
    detail::runChunks((n + size - 1) / size,
                      [&](size_t c) { f(c * size, std::min(n, (c + 1) * size)); });
#else
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, grain),
                      [&](const tbb::blocked_range<size_t>& r) { f(r.begin(), r.end()); });
#endif
}

/// f() and g(), possibly at the same time; returns when both have.
template <class F, class G>
void parallelInvoke(const F& f, const G& g) {
#if PHOTONMAP_STD_THREADS
    if (detail::workerCount() < 2) {
        f();
        g();
        return;
    }
    std::exception_ptr gFailed;
    std::thread other([&] {
        try {
            g();
        } catch (...) {
            gFailed = std::current_exception();
        }
    });
    try {
        f();
    } catch (...) {
        other.join();
        throw;
    }
    other.join();
    if (gFailed) std::rethrow_exception(gFailed);
#else
    tbb::parallel_invoke(f, g);
#endif
}

/// Sorts the keys ascending (keys are unique where callers need one order).
inline void parallelSort(std::span<uint64_t> keys) {
#if PHOTONMAP_STD_THREADS
    std::sort(keys.begin(), keys.end());  // oneTBB's sort is oneTBB's code, not ours to check
#else
    tbb::parallel_sort(keys.begin(), keys.end());
#endif
}

}  // namespace pm
