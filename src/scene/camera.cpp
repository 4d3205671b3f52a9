#include "scene/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/sampling.h"

namespace pm {

Camera::Camera(const CameraDesc& desc) : desc_(desc) {
    forward_ = normalize(desc.lookAt - desc.position);
    // Right-handed: right = forward x up, so looking along +y with up +z puts +x on the right.
    // up of any scale: (0, 1e30, 0) would overflow the cross product's length.
    right_ = normalize(cross(forward_, normalizeAnyScale(desc.up)));
    up_ = cross(right_, forward_);
    // The field of view spans the shorter image axis (pbrt's convention).
    float tanHalf = std::tan(0.5f * desc.fovDeg * kPi / 180.0f);
    float w = static_cast<float>(desc.width), h = static_cast<float>(desc.height);
    float shorter = std::min(w, h);
    tanHalfX_ = tanHalf * w / shorter;
    tanHalfY_ = tanHalf * h / shorter;
    focalDistance_ =
        desc.focalDistance > 0 ? desc.focalDistance : dot(desc.lookAt - desc.position, forward_);
    // The pinhole ray of a film position, unit; a thin lens's rays through neighbouring pixels
    // diverge alike (they meet the plane of focus one pixel apart).
    auto ray = [&](float x, float y) {
        float sx = (2.0f * x / w - 1.0f) * tanHalfX_, sy = (1.0f - 2.0f * y / h) * tanHalfY_;
        return normalize(forward_ + right_ * sx + up_ * sy);
    };
    minAngleX_ = minAngleY_ = std::numeric_limits<float>::infinity();
    constexpr int kSamples = 512;
    for (int i = 0; i < kSamples; ++i) {
        const float x = float(i) / (kSamples - 1) * w, y = float(i) / (kSamples - 1) * h;
        const Vec3 d = ray(x, y);
        minAngleX_ = std::min(minAngleX_, length(ray(x + 1, y) - d));
        minAngleY_ = std::min(minAngleY_, length(ray(x, y + 1) - d));
    }
}

void Camera::footprint(Vec3 p, Vec3 n, int spp, Vec3& dpdx, Vec3& dpdy) const {
    dpdx = dpdy = Vec3(0, 0, 0);
    const Vec3 toP = p - desc_.position;
    const float dist = length(toP);
    if (!(dist > 0)) return;
    const Vec3 w = toP / dist;
    // The image's x and y axes turned perpendicular to the ray toward p.
    Vec3 ax = right_ - w * dot(right_, w);
    if (!(lengthSquared(ax) > 1e-12f)) ax = up_ - w * dot(up_, w);
    ax = normalize(ax);
    const Vec3 ay = cross(ax, w);
    const float scale = std::max(0.125f, 1.0f / std::sqrt(float(std::max(spp, 1))));
    // The offset rays from the eye through the plane dot(n, q) = dot(n, p).
    auto offset = [&](Vec3 d) {
        const float den = dot(n, d);
        const float t = dot(n, toP) / den;
        if (!(std::abs(den) > 0) || !std::isfinite(t) || t < 0) return Vec3(0, 0, 0);
        const Vec3 q = d * t - toP;
        return isFinite(q) ? q * scale : Vec3(0, 0, 0);
    };
    dpdx = offset(w + ax * minAngleX_);
    dpdy = offset(w + ay * minAngleY_);
}

Ray Camera::generateRay(float x, float y, float lensU, float lensV) const {
    float sx = (2.0f * x / static_cast<float>(desc_.width) - 1.0f) * tanHalfX_;
    float sy = (1.0f - 2.0f * y / static_cast<float>(desc_.height)) * tanHalfY_;
    Vec3 pinhole = forward_ + right_ * sx + up_ * sy;  // reaches the plane at distance 1
    Ray ray;
    ray.o = desc_.position;
    if (isPinhole()) {
        ray.d = normalize(pinhole);
        return ray;
    }
    // Thin lens (pbrt-v4 PerspectiveCamera): every ray through the pixel from the lens
    // meets the pinhole ray on the plane of focus.
    float lx, ly;
    sampleConcentricDisk(lensU, lensV, lx, ly);
    Vec3 focus = desc_.position + pinhole * focalDistance_;
    ray.o = desc_.position + (right_ * lx + up_ * ly) * desc_.lensRadius;
    ray.d = normalize(focus - ray.o);
    return ray;
}

std::optional<FilmPoint> Camera::project(Vec3 p, Vec2 margin) const {
    Vec3 v = p - desc_.position;
    float z = dot(v, forward_);
    if (!(z > 0)) return std::nullopt;
    // generateRay's screen coordinates, solved for x and y.
    float sx = dot(v, right_) / (z * tanHalfX_), sy = dot(v, up_) / (z * tanHalfY_);
    float w = static_cast<float>(desc_.width), h = static_cast<float>(desc_.height);
    FilmPoint fp{0.5f * (sx + 1.0f) * w, 0.5f * (1.0f - sy) * h, z / length(v)};
    if (!(fp.x >= -margin.x && fp.x < w + margin.x && fp.y >= -margin.y && fp.y < h + margin.y))
        return std::nullopt;
    return fp;
}

float Camera::pixelArea() const {
    // The image plane at distance 1 spans 2 tan(fov_x / 2) by 2 tan(fov_y / 2).
    return (2.0f * tanHalfX_ / static_cast<float>(desc_.width)) *
           (2.0f * tanHalfY_ / static_cast<float>(desc_.height));
}

}  // namespace pm
