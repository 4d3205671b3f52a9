#include "render/progress.h"

#include <unistd.h>

#include <cstdio>

namespace pm {

Progress::Style Progress::defaultStyle(bool quiet) {
    if (quiet) return Style::Quiet;
    return isatty(STDERR_FILENO) ? Style::Bar : Style::Lines;
}

Progress::Progress(Style style, std::string label, int64_t total)
    : style_(style), label_(std::move(label)), total_(total > 0 ? total : 1) {
    start_ = lastDraw_ = std::chrono::steady_clock::now();
}

Progress::~Progress() { finish(); }

void Progress::advance(int64_t n) {
    int64_t done = done_ += n;
    if (style_ == Style::Quiet) return;
    auto now = std::chrono::steady_clock::now();
    std::unique_lock lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock() || finished_) return;
    if (now - lastDraw_ < std::chrono::milliseconds(200)) return;
    lastDraw_ = now;
    draw(done, false);
}

void Progress::setDetail(std::string detail) {
    std::lock_guard lock(mutex_);
    detail_ = std::move(detail);
}

void Progress::finish() {
    std::lock_guard lock(mutex_);
    if (finished_) return;
    finished_ = true;
    if (style_ != Style::Quiet) draw(done_, true);
}

void Progress::draw(int64_t done, bool final) {
    double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    double fraction = std::min(1.0, static_cast<double>(done) / static_cast<double>(total_));
    if (style_ == Style::Lines) {
        // One line per 10%, and the final one, so logs stay short.
        int decile = static_cast<int>(fraction * 10);
        if (!final && (decile <= lastPercentLine_ || decile >= 10)) return;
        lastPercentLine_ = decile;
        std::fprintf(stderr, "%s: %3d%% (%.1f s)%s%s\n", label_.c_str(),
                     static_cast<int>(fraction * 100), elapsed, detail_.empty() ? "" : ", ",
                     detail_.c_str());
        return;
    }
    constexpr int kWidth = 30;
    int filled = static_cast<int>(fraction * kWidth);
    char bar[kWidth + 1];
    for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
    bar[kWidth] = 0;
    double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
    if (final)
        std::fprintf(stderr, "\r%-16s [%s] 100%% %.1f s %s          \n", label_.c_str(), bar,
                     elapsed, detail_.c_str());
    else
        std::fprintf(stderr, "\r%-16s [%s] %3d%% %.1f s, ETA %.1f s %s   ", label_.c_str(), bar,
                     static_cast<int>(fraction * 100), elapsed, eta, detail_.c_str());
    std::fflush(stderr);
}

}  // namespace pm
