// PCG32 (O'Neill 2014): small, fast, and seekable into independent streams, so that every
// photon and pixel sample derives its random numbers from (seed, stream) and not from a thread.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <initializer_list>
#include <span>

namespace pm {

class Rng {
  public:
    Rng() : Rng(0, 0) {}
    /// Stream `stream` of generator `seed`: distinct streams are statistically independent.
    Rng(uint64_t seed, uint64_t stream) {
        inc_ = (stream << 1u) | 1u;
        state_ = 0;
        nextU32();
        state_ += seed;
        nextU32();
    }

    uint32_t nextU32() {
        uint64_t old = state_;
        state_ = old * 6364136223846793005ULL + inc_;
        auto xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
        auto rot = static_cast<uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((-rot) & 31u));
    }
    /// Uniform float in [0, 1): 24 random mantissa bits, never 1. The prefix first, if set.
    float uniform() {
        if (next_ < count_) [[unlikely]]
            return prefix_[next_++];
        return static_cast<float>(nextU32() >> 8) * 0x1p-24f;
    }

    static constexpr int kMaxPrefix = 16;
    /// The next values uniform() returns are `values` (at most kMaxPrefix, each in [0, 1)),
    /// then the stream's own: a sample's first dimensions from a low-discrepancy set
    /// (core/sobol.h), the rest of its path random.
    void setPrefix(std::span<const float> values) {
        count_ = static_cast<uint8_t>(std::min<size_t>(values.size(), kMaxPrefix));
        std::copy_n(values.begin(), count_, prefix_);
        next_ = 0;
    }

  private:
    uint64_t state_;
    uint64_t inc_;
    uint8_t next_ = 0, count_ = 0;
    float prefix_[kMaxPrefix]{};
};

/// Mixes several integers into one well-spread 64-bit stream id (splitmix64 finaliser).
constexpr uint64_t mixBits(uint64_t v) {
    v ^= v >> 31;
    v *= 0x7fb5d329728ea185ULL;
    v ^= v >> 27;
    v *= 0x81dadef397d4ab9dULL;
    v ^= v >> 33;
    return v;
}
constexpr uint64_t streamId(uint64_t a, uint64_t b) {
    return mixBits(a * 0x9E3779B97F4A7C15ULL + b);
}

/// A hash of the bits of some floats, from `h`: random numbers that must be a fixed function of
/// directions or points (a layered BSDF's estimates) seed a generator with it.
inline uint64_t hashFloats(uint64_t h, std::initializer_list<float> values) {
    for (float v : values) h = streamId(h, std::bit_cast<uint32_t>(v));
    return h;
}

}  // namespace pm
