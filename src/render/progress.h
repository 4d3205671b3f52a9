// Progress of a long stage on stderr: a bar with ETA on a terminal, plain lines otherwise.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace pm {

class Progress {
  public:
    enum class Style { Quiet, Bar, Lines };
    /// Bar when stderr is a terminal, else Lines; Quiet if `quiet`.
    static Style defaultStyle(bool quiet);

    Progress(Style style, std::string label, int64_t total);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    /// Thread-safe: records `n` more units done, and redraws at most a few times per second.
    void advance(int64_t n);
    /// Thread-safe: text shown after the bar from the next redraw on (e.g. "pass 3/10").
    void setDetail(std::string detail);
    /// Prints the final state (once).
    void finish();

  private:
    void draw(int64_t done, bool final);

    Style style_;
    std::string label_;
    std::string detail_;
    int64_t total_;
    std::atomic<int64_t> done_{0};
    std::chrono::steady_clock::time_point start_;
    std::chrono::steady_clock::time_point lastDraw_;
    int lastPercentLine_ = -1;
    bool finished_ = false;
    std::mutex mutex_;
};

}  // namespace pm
