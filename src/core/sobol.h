// Owen-scrambled Sobol' points for the first dimensions of a camera sample: each pair of
// dimensions is the (0, 2)-sequence (Sobol's first two dimensions) in the sample's index, with
// its own nested uniform scramble and index shuffle (Burley 2020, "Practical Hash-based Owen
// Scrambling"; the pairs padded together as pbrt-v4's PaddedSobolSampler). A pixel's first
// 2^m passes then put one point in every elementary interval of area 2^-m of each pair: the
// light sample of a pass's camera path is stratified over the passes, not independent.
#pragma once

#include <cstdint>
#include <span>

#include "core/rng.h"

namespace pm {

constexpr uint32_t reverseBits(uint32_t x) {
    x = (x << 16) | (x >> 16);
    x = ((x & 0x00ff00ffu) << 8) | ((x & 0xff00ff00u) >> 8);
    x = ((x & 0x0f0f0f0fu) << 4) | ((x & 0xf0f0f0f0u) >> 4);
    x = ((x & 0x33333333u) << 2) | ((x & 0xccccccccu) >> 2);
    x = ((x & 0x55555555u) << 1) | ((x & 0xaaaaaaaau) >> 1);
    return x;
}

/// A nested uniform (Owen) scramble of x's bits, most significant first, by `seed`: Laine and
/// Karras's hash, which permutes each bit by the bits above it, applied in reversed bit order
/// (Burley 2020, listing 2).
constexpr uint32_t owenScramble(uint32_t x, uint32_t seed) {
    x = reverseBits(x);
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return reverseBits(x);
}

/// Sobol's second dimension of point i (the first is reverseBits(i)): with it, a (0, 2)-sequence
/// in base 2.
constexpr uint32_t sobolSecond(uint32_t i) {
    uint32_t r = 0;
    for (uint32_t v = 1u << 31; i != 0; i >>= 1, v ^= v >> 1)
        if ((i & 1u) != 0) r ^= v;
    return r;
}

/// out[d] in [0, 1) for every d: dimensions 2k and 2k + 1 of point `index` of the padded,
/// scrambled sequence of `seed` (one seed per pixel).
inline void paddedSobol(uint64_t seed, uint32_t index, std::span<float> out) {
    for (size_t d = 0; d < out.size(); d += 2) {
        const uint64_t h = streamId(seed, d);
        // The index shuffled per pair, so that the pairs' points are not matched one to one.
        const uint32_t i = owenScramble(index, static_cast<uint32_t>(h));
        const uint64_t scramble = mixBits(h);
        out[d] =
            static_cast<float>(owenScramble(reverseBits(i), static_cast<uint32_t>(scramble)) >> 8) *
            0x1p-24f;
        if (d + 1 < out.size())
            out[d + 1] =
                static_cast<float>(
                    owenScramble(sobolSecond(i), static_cast<uint32_t>(scramble >> 32)) >> 8) *
                0x1p-24f;
    }
}

}  // namespace pm
