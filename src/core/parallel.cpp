#include "core/parallel.h"

#if PHOTONMAP_STD_THREADS

#include <tbb/global_control.h>

#include <atomic>
#include <mutex>
#include <vector>

namespace pm::detail {

size_t workerCount() {
    return std::max<size_t>(
        1, tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

void runChunks(size_t chunks, const std::function<void(size_t)>& chunk) {
    std::atomic<size_t> next{0};
    std::mutex failedMutex;
    std::exception_ptr failed;
    auto work = [&] {
        for (size_t c; (c = next.fetch_add(1, std::memory_order_relaxed)) < chunks;) {
            try {
                chunk(c);
            } catch (...) {
                const std::lock_guard lock(failedMutex);
                if (!failed) failed = std::current_exception();
                next.store(chunks, std::memory_order_relaxed);  // no new chunks; running ones end
            }
        }
    };
    std::vector<std::thread> threads;
    const size_t helpers = std::min(workerCount(), chunks) - (chunks > 0 ? 1 : 0);
    threads.reserve(helpers);
    for (size_t t = 0; t < helpers; ++t) threads.emplace_back(work);
    work();
    for (std::thread& t : threads) t.join();
    if (failed) std::rethrow_exception(failed);
}

}  // namespace pm::detail

#endif
