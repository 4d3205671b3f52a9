#include "core/parallel.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <functional>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "core/rng.h"

namespace pm {
namespace {

// Counts how often each index of [0, n) was visited.
std::vector<int> visits(size_t n, void (*loop)(size_t, const std::function<void(size_t)>&)) {
    std::vector<std::atomic<int>> counts(n);
    loop(n, [&](size_t i) { counts[i].fetch_add(1, std::memory_order_relaxed); });
    std::vector<int> out(n);
    for (size_t i = 0; i < n; ++i) out[i] = counts[i].load();
    return out;
}

void forLoop(size_t n, const std::function<void(size_t)>& f) { parallelFor(n, f); }
void eachTaskLoop(size_t n, const std::function<void(size_t)>& f) { parallelForEachTask(n, f); }

TEST(Parallel, ForVisitsEveryIndexOnce) {
    for (size_t n : {size_t{0}, size_t{1}, size_t{7}, size_t{100003}})
        EXPECT_EQ(visits(n, forLoop), std::vector<int>(n, 1)) << "n = " << n;
}

TEST(Parallel, ForEachTaskVisitsEveryIndexOnce) {
    for (size_t n : {size_t{0}, size_t{1}, size_t{5}, size_t{2000}})
        EXPECT_EQ(visits(n, eachTaskLoop), std::vector<int>(n, 1)) << "n = " << n;
}

TEST(Parallel, RangesCoverEveryIndexOnceAndStopSplittingAtTheGrain) {
    const size_t n = 100000, grain = 1024;
    std::mutex m;
    std::vector<std::pair<size_t, size_t>> ranges;
    parallelForRanges(n, grain, [&](size_t b, size_t e) {
        const std::lock_guard lock(m);
        ranges.emplace_back(b, e);
    });
    std::sort(ranges.begin(), ranges.end());
    ASSERT_FALSE(ranges.empty());
    EXPECT_EQ(ranges.front().first, 0u);
    EXPECT_EQ(ranges.back().second, n);
    for (size_t k = 0; k < ranges.size(); ++k) {
        EXPECT_LT(ranges[k].first, ranges[k].second);
        if (k > 0) {
            EXPECT_EQ(ranges[k].first, ranges[k - 1].second);  // disjoint, no gap
        }
    }
    // A range of `grain` or fewer is not split, so halving never goes below grain / 2.
    EXPECT_LE(ranges.size(), 2 * n / grain + 1);
}

TEST(Parallel, InvokeRunsBoth) {
    std::atomic<int> ran{0};
    parallelInvoke([&] { ran += 1; }, [&] { ran += 2; });
    EXPECT_EQ(ran.load(), 3);
}

TEST(Parallel, ExceptionsReachTheCaller) {
    EXPECT_THROW(parallelFor(10000,
                             [](size_t i) {
                                 if (i == 4321) throw std::runtime_error("body");
                             }),
                 std::runtime_error);
    EXPECT_THROW(parallelForEachTask(50,
                                     [](size_t i) {
                                         if (i == 49) throw std::runtime_error("tile");
                                     }),
                 std::runtime_error);
    EXPECT_THROW(parallelInvoke([] {}, [] { throw std::runtime_error("second"); }),
                 std::runtime_error);
    EXPECT_THROW(parallelInvoke([] { throw std::runtime_error("first"); }, [] {}),
                 std::runtime_error);
}

TEST(Parallel, SortSortsAndKeepsTheKeys) {
    std::vector<uint64_t> keys(200000);
    Rng rng(3, 0);
    for (uint64_t& k : keys) k = uint64_t{rng.nextU32()} << 32 | rng.nextU32();
    std::vector<uint64_t> expected = keys;
    std::sort(expected.begin(), expected.end());
    parallelSort(keys);
    EXPECT_EQ(keys, expected);
}

// --threads 1 (a global_control) runs every body on the calling thread.
TEST(Parallel, OneThreadRunsEverythingOnTheCaller) {
    const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    std::mutex m;
    std::set<std::thread::id> seen;
    auto record = [&] {
        const std::lock_guard lock(m);
        seen.insert(std::this_thread::get_id());
    };
    parallelFor(10000, [&](size_t) { record(); });
    parallelForEachTask(100, [&](size_t) { record(); });
    parallelForRanges(10000, 10, [&](size_t, size_t) { record(); });
    parallelInvoke(record, record);
    EXPECT_EQ(seen, std::set<std::thread::id>{std::this_thread::get_id()});
}

#if defined(__SANITIZE_THREAD__)
constexpr bool kThreadSanitizer = true;
#else
constexpr bool kThreadSanitizer = false;
#endif

// The point of the TSan build's std::thread loops: a race between two task bodies is reported
// (with oneTBB's hand-offs suppressed it was not). Every body increments one plain int.
TEST(Parallel, ThreadSanitizerReportsARaceBetweenTwoBodies) {
    if (!kThreadSanitizer) GTEST_SKIP() << "only the ThreadSanitizer build can see the race";
    GTEST_FLAG_SET(death_test_style, "threadsafe");  // re-run the binary: no fork of threads
    EXPECT_EXIT(
        {
            const tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
            int counter = 0;
            parallelFor(64, [&](size_t) {
                ++counter;                                                  // the race
                std::this_thread::sleep_for(std::chrono::milliseconds(1));  // both threads run
            });
            std::exit(counter > 0 ? 0 : 1);
        },
        testing::ExitedWithCode(66), "ThreadSanitizer: data race");  // TSan's exit code
}

}  // namespace
}  // namespace pm
