#include "scene/emission_image.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/sampling.h"

namespace pm {
namespace {

constexpr int kMinSide = 8;            ///< cells per side of one triangle, at least
constexpr int kMaxSide = 256;          ///< and at most
constexpr double kMaxCells = 1 << 20;  ///< over the whole light

/// Barycentric coordinates of (a, b) ∈ [0, 1]² by the square-root warp, which maps equal
/// areas of the square to equal areas of the triangle.
void warp(float a, float b, float& b1, float& b2) {
    const float s = std::sqrt(a);
    b1 = s * (1 - b);
    b2 = s * b;
}

/// Throws pm::Error for an empty image or one with a NaN or infinite texel.
void checkImage(const Image& im) {
    if (im.width < 1 || im.height < 1) throw Error("the emission image is empty");
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x)
            if (!im.at(x, y).isFinite())
                throw Error("the emission image has a NaN or infinite value at pixel (" +
                            std::to_string(x) + ", " + std::to_string(y) + ")");
}

/// The sphere's v = (π − θ) / π at cos θ = z.
float sphereV(float z) { return 1 - std::acos(std::clamp(z, -1.0f, 1.0f)) / kPi; }

}  // namespace

EmissionImage::EmissionImage(std::shared_ptr<const Image> image, RGB scale,
                             const std::vector<EmitterTriangle>& triangles)
    : image_(std::move(image)), scale_(scale) {
    const Image& im = *image_;
    checkImage(im);
    // About four cells per texel of each triangle's footprint in the image (a midpoint rule
    // on the bilinear radiance then errs by well under 1% of Φ), at least 8 × 8.
    double total = 0;
    for (const EmitterTriangle& t : triangles) {
        const Vec2 d1 = t.uv[1] - t.uv[0], d2 = t.uv[2] - t.uv[0];
        const double texels =
            0.5 * std::abs(double(d1.x) * d2.y - double(d1.y) * d2.x) * im.width * im.height;
        side_.push_back(std::clamp(int(std::ceil(2 * std::sqrt(texels))), kMinSide, kMaxSide));
        total += double(side_.back()) * side_.back();
        triangleArea_.push_back(0.5f * length(cross(t.e1, t.e2)));
    }
    if (total > kMaxCells)
        for (int& s : side_) s = std::max(1, int(s * std::sqrt(kMaxCells / total)));
    std::vector<float> weights;
    double sum[3] = {0, 0, 0};
    for (size_t i = 0; i < triangles.size(); ++i) {
        firstCell_.push_back(weights.size());
        const int s = side_[i];
        const float cellArea = triangleArea_[i] / float(s * s);
        for (int j = 0; j < s; ++j)
            for (int k = 0; k < s; ++k) {
                float b1, b2;
                warp((float(k) + 0.5f) / float(s), (float(j) + 0.5f) / float(s), b1, b2);
                const RGB L = radiance(triangles[i].uvAt(b1, b2));
                for (int c = 0; c < 3; ++c) sum[c] += double(L[c]) * cellArea;
                weights.push_back(L.average() * cellArea);
            }
    }
    firstCell_.push_back(weights.size());
    integral_ = RGB(float(sum[0]), float(sum[1]), float(sum[2]));
    cells_ = PiecewiseConstant1D(weights);
}

RGB EmissionImage::radiance(Vec2 uv) const {
    // pbrt-v4's Image::Bilerp at (u, 1 − v): texel centres at (i + ½) / n, clamped borders.
    const Image& im = *image_;
    const float x = uv.x * float(im.width) - 0.5f, y = (1 - uv.y) * float(im.height) - 0.5f;
    const float fx = std::floor(x), fy = std::floor(y);
    const float dx = x - fx, dy = y - fy;
    auto texel = [&](float px, float py) {
        const int ix = std::clamp(int(px), 0, im.width - 1);
        const int iy = std::clamp(int(py), 0, im.height - 1);
        return im.at(ix, iy);
    };
    const RGB v = texel(fx, fy) * ((1 - dx) * (1 - dy)) + texel(fx + 1, fy) * (dx * (1 - dy)) +
                  texel(fx, fy + 1) * ((1 - dx) * dy) + texel(fx + 1, fy + 1) * (dx * dy);
    return RGB(std::max(0.0f, v.r), std::max(0.0f, v.g), std::max(0.0f, v.b)) * scale_;
}

EmissionImage::EmissionImage(std::shared_ptr<const Image> image, RGB scale, float radius)
    : image_(std::move(image)), scale_(scale) {
    checkImage(*image_);
    columns_ = std::clamp(2 * image_->width, 16, 1024);
    rows_ = std::clamp(2 * image_->height, 8, 512);
    // Equal steps of cos θ are cells of equal area (Archimedes): 4π r² / (columns · rows).
    cellArea_ = 4 * kPi * radius * radius / float(columns_ * rows_);
    std::vector<float> weights;
    weights.reserve(size_t(columns_) * size_t(rows_));
    double sum[3] = {0, 0, 0};
    for (int j = 0; j < rows_; ++j) {
        const float v = sphereV(-1 + 2 * (float(j) + 0.5f) / float(rows_));
        for (int k = 0; k < columns_; ++k) {
            const RGB L = radiance(Vec2((float(k) + 0.5f) / float(columns_), v));
            for (int c = 0; c < 3; ++c) sum[c] += double(L[c]) * cellArea_;
            weights.push_back(L.average());
        }
    }
    integral_ = RGB(float(sum[0]), float(sum[1]), float(sum[2]));
    cells_ = PiecewiseConstant1D(weights);
}

EmissionImage::SpherePoint EmissionImage::sampleSphere(float u1, float u2) const {
    const size_t cell = cells_.sampleDiscrete(u1);
    const size_t column = cell % size_t(columns_), row = cell / size_t(columns_);
    const float z = -1 + 2 * (float(row) + u2) / float(rows_);
    return {Vec2((float(column) + u1) / float(columns_), sphereV(z)),
            cells_.cellProbability(cell) / cellArea_};
}

EmissionImage::Point EmissionImage::sample(float u1, float u2) const {
    const size_t cell = cells_.sampleDiscrete(u1);
    const size_t t =
        size_t(std::upper_bound(firstCell_.begin(), firstCell_.end(), cell) - firstCell_.begin()) -
        1;
    const int s = side_[t];
    const size_t local = cell - firstCell_[t];
    const size_t column = local % size_t(s), row = local / size_t(s);
    const float a = (float(column) + u1) / float(s);
    const float b = (float(row) + u2) / float(s);
    Point p{t, 0, 0, 0};
    warp(a, b, p.b1, p.b2);
    p.pdfArea = cells_.cellProbability(cell) * float(s * s) / triangleArea_[t];
    return p;
}

}  // namespace pm
