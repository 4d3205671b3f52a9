#include "scene/environment_map.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/sampling.h"
#include "core/sphere_mapping.h"

namespace pm {

EnvironmentMap::EnvironmentMap(Image image, EnvironmentMapping mapping,
                               const Affine3& worldFromLight)
    : image_(std::move(image)), mapping_(mapping), worldFromLight_(worldFromLight) {
    const int w = image_.width, h = image_.height;
    if (w < 1 || h < 1 || image_.pixels.size() != size_t(w) * size_t(h))
        throw Error("the environment image is empty");
    if (mapping_ == EnvironmentMapping::EqualArea && w != h)
        throw Error("an equal-area environment image must be square, this one is " +
                    std::to_string(w) + "x" + std::to_string(h));
    for (int r = 0; r < 3; ++r) worldFromLight_.m[size_t(r)][3] = 0;
    std::vector<float> weights(image_.pixels.size());
    double sum[3] = {0, 0, 0};
    for (int y = 0; y < h; ++y) {
        const float omega = texelSolidAngle(y);
        for (int x = 0; x < w; ++x) {
            RGB& L = image_.at(x, y);
            if (!L.isFinite())
                throw Error("the environment image has a NaN or infinite value at pixel (" +
                            std::to_string(x) + ", " + std::to_string(y) + ")");
            L = RGB(std::max(L.r, 0.0f), std::max(L.g, 0.0f), std::max(L.b, 0.0f));
            for (int c = 0; c < 3; ++c) sum[c] += double(L[c]) * omega;
            weights[size_t(y) * size_t(w) + size_t(x)] = L.average() * omega;
        }
    }
    integral_ = RGB(float(sum[0]), float(sum[1]), float(sum[2]));
    distribution_ = PiecewiseConstant2D(weights, size_t(w), size_t(h));
}

float EnvironmentMap::texelSolidAngle(int y) const {
    const float n = float(image_.width) * float(image_.height);
    if (mapping_ == EnvironmentMapping::EqualArea) return 4 * kPi / n;
    // The band between the texel's two circles of latitude, shared by the row's texels.
    // cos θ₀ − cos θ₁ = 2 sin((θ₀ + θ₁)/2) sin((θ₁ − θ₀)/2), accurate at the poles.
    const float h = float(image_.height);
    const float band = 2 * std::sin(kPi * (float(y) + 0.5f) / h) * std::sin(kPi / (2 * h));
    return 2 * kPi * band / float(image_.width);
}

void EnvironmentMap::texelOf(Vec3 w, int& x, int& y) const {
    // The inverse of an orthogonal map is its transpose.
    const Vec3 wl = normalize(worldFromLight_.transposedVector(w));
    const Vec2 uv = mapping_ == EnvironmentMapping::EqualArea ? equalAreaSphereToSquare(wl)
                                                              : sphereToEquirectangular(wl);
    x = std::min(int(uv.x * float(image_.width)), image_.width - 1);
    y = std::min(int(uv.y * float(image_.height)), image_.height - 1);
}

RGB EnvironmentMap::radiance(Vec3 w) const {
    int x, y;
    texelOf(w, x, y);
    return image_.at(x, y);
}

EnvironmentMap::Sample EnvironmentMap::sample(Vec2 u) const {
    size_t column = 0, row = 0;
    const Vec2 s = distribution_.sample(u, nullptr, &column, &row);
    Vec3 wl;
    if (mapping_ == EnvironmentMapping::EqualArea) {
        wl = equalAreaSquareToSphere(s);  // uniform in the square is uniform in solid angle
    } else {
        // Uniform in solid angle within the texel: cos θ uniform between its two latitudes.
        const float h = float(image_.height);
        const float fy = std::clamp(s.y * h - float(row), 0.0f, 1.0f);
        const float cos0 = std::cos(kPi * float(row) / h);
        const float cos1 = std::cos(kPi * float(row + 1) / h);
        const float cosTheta = cos0 + fy * (cos1 - cos0);
        const float sinTheta = std::sqrt(std::max(0.0f, 1 - cosTheta * cosTheta));
        const float alpha = 2 * kPi * (s.x - 0.5f);
        wl = {sinTheta * std::sin(alpha), cosTheta, -sinTheta * std::cos(alpha)};
    }
    Sample out;
    out.wi = normalize(worldFromLight_.vector(wl));
    out.radiance = image_.at(int(column), int(row));
    // The texel's probability over its solid angle.
    const float n = float(image_.width) * float(image_.height);
    out.pdf = distribution_.cellPdf(column, row) / n / texelSolidAngle(int(row));
    return out;
}

float EnvironmentMap::pdf(Vec3 w) const {
    int x, y;
    texelOf(w, x, y);
    const float n = float(image_.width) * float(image_.height);
    return distribution_.cellPdf(size_t(x), size_t(y)) / n / texelSolidAngle(y);
}

}  // namespace pm
