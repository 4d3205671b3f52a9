#include "texture/noise.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace pm {
namespace {

/// Ken Perlin's permutation of 0 … 255 from his reference implementation (the table pbrt
/// uses too, so that noise textures match pbrt-v4's renders).
constexpr std::array<unsigned char, 256> kPermutation = {
    151, 160, 137, 91,  90,  15,  131, 13,  201, 95,  96,  53,  194, 233, 7,   225, 140, 36,  103,
    30,  69,  142, 8,   99,  37,  240, 21,  10,  23,  190, 6,   148, 247, 120, 234, 75,  0,   26,
    197, 62,  94,  252, 219, 203, 117, 35,  11,  32,  57,  177, 33,  88,  237, 149, 56,  87,  174,
    20,  125, 136, 171, 168, 68,  175, 74,  165, 71,  134, 139, 48,  27,  166, 77,  146, 158, 231,
    83,  111, 229, 122, 60,  211, 133, 230, 220, 105, 92,  41,  55,  46,  245, 40,  244, 102, 143,
    54,  65,  25,  63,  161, 1,   216, 80,  73,  209, 76,  132, 187, 208, 89,  18,  169, 200, 196,
    135, 130, 116, 188, 159, 86,  164, 100, 109, 198, 173, 186, 3,   64,  52,  217, 226, 250, 124,
    123, 5,   202, 38,  147, 118, 126, 255, 82,  85,  212, 207, 206, 59,  227, 47,  16,  58,  17,
    182, 189, 28,  42,  223, 183, 170, 213, 119, 248, 152, 2,   44,  154, 163, 70,  221, 153, 101,
    155, 167, 43,  172, 9,   129, 22,  39,  253, 19,  98,  108, 110, 79,  113, 224, 232, 178, 185,
    112, 104, 218, 246, 97,  228, 251, 34,  242, 193, 238, 210, 144, 12,  191, 179, 162, 241, 81,
    51,  145, 235, 249, 14,  239, 107, 49,  192, 214, 31,  181, 199, 106, 157, 184, 84,  204, 176,
    115, 121, 50,  45,  127, 4,   150, 254, 138, 236, 205, 93,  222, 114, 67,  29,  24,  72,  243,
    141, 128, 195, 78,  66,  215, 61,  156, 180};

int perm(int i) { return kPermutation[size_t(i & 255)]; }

/// The dot product of lattice point (x, y, z)'s gradient, one of the 12 cube-edge directions
/// (Perlin 2002), with the offset (dx, dy, dz) from it.
float gradient(int x, int y, int z, float dx, float dy, float dz) {
    const int h = perm(perm(perm(x) + y) + z) & 15;
    const float u = h < 8 || h == 12 || h == 13 ? dx : dy;
    const float v = h < 4 || h == 12 || h == 13 ? dy : dz;
    return ((h & 1) ? -u : u) + ((h & 2) ? -v : v);
}

/// Perlin's quintic fade 6t⁵ − 15t⁴ + 10t³.
float fade(float t) { return t * t * t * (t * (t * 6 - 15) + 10); }

float lerp(float t, float a, float b) { return a + t * (b - a); }

float smoothStep(float x, float a, float b) {
    const float t = std::clamp((x - a) / (b - a), 0.0f, 1.0f);
    return t * t * (3 - 2 * t);
}

/// Octaves the footprint resolves: −1 − log₂(max |∂p|²) / 2, in [0, maxOctaves].
float octaves(Vec3 dpdx, Vec3 dpdy, int maxOctaves) {
    const float len2 = std::max(lengthSquared(dpdx), lengthSquared(dpdy));
    return std::clamp(-1 - std::log2(len2) / 2, 0.0f, float(maxOctaves));
}

}  // namespace

float perlinNoise(float x, float y, float z) {
    // Kept within int range; the lattice repeats every 256 anyway.
    x = std::fmod(x, float(1 << 30));
    y = std::fmod(y, float(1 << 30));
    z = std::fmod(z, float(1 << 30));
    const float fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
    const int ix = int(fx), iy = int(fy), iz = int(fz);
    const float dx = x - fx, dy = y - fy, dz = z - fz;
    const float wx = fade(dx), wy = fade(dy), wz = fade(dz);
    auto g = [&](int i, int j, int k) {
        return gradient(ix + i, iy + j, iz + k, dx - float(i), dy - float(j), dz - float(k));
    };
    const float y0 = lerp(wy, lerp(wx, g(0, 0, 0), g(1, 0, 0)), lerp(wx, g(0, 1, 0), g(1, 1, 0)));
    const float y1 = lerp(wy, lerp(wx, g(0, 0, 1), g(1, 0, 1)), lerp(wx, g(0, 1, 1), g(1, 1, 1)));
    return lerp(wz, y0, y1);
}

float fbm(Vec3 p, Vec3 dpdx, Vec3 dpdy, float omega, int maxOctaves) {
    const float n = octaves(dpdx, dpdy, maxOctaves);
    const int whole = int(std::floor(n));
    float sum = 0, lambda = 1, o = 1;
    for (int i = 0; i < whole; ++i) {
        sum += o * perlinNoise(p * lambda);
        lambda *= 1.99f;
        o *= omega;
    }
    return sum + o * smoothStep(n - float(whole), 0.3f, 0.7f) * perlinNoise(p * lambda);
}

float turbulence(Vec3 p, Vec3 dpdx, Vec3 dpdy, float omega, int maxOctaves) {
    const float n = octaves(dpdx, dpdy, maxOctaves);
    const int whole = int(std::floor(n));
    float sum = 0, lambda = 1, o = 1;
    for (int i = 0; i < whole; ++i) {
        sum += o * std::abs(perlinNoise(p * lambda));
        lambda *= 1.99f;
        o *= omega;
    }
    sum +=
        o * lerp(smoothStep(n - float(whole), 0.3f, 0.7f), 0.2f, std::abs(perlinNoise(p * lambda)));
    for (int i = whole; i < maxOctaves; ++i) {
        sum += o * 0.2f;
        o *= omega;
    }
    return sum;
}

}  // namespace pm
