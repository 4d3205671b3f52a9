#include "scene/pixel_filter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/sampling.h"

namespace pm {
namespace {

constexpr float kMaxRadius = 16;  ///< pixels; the tables hold 32 cells per pixel of radius

float gaussian(float x, float sigma) {
    return std::exp(-x * x / (2 * sigma * sigma)) / (std::sqrt(2 * kPi) * sigma);
}

/// Mitchell & Netravali's cubic on |x| ≤ 2 (pbrt-v4 MitchellFilter::Mitchell1D).
float mitchell(float x, float b, float c) {
    x = std::abs(x);
    if (x <= 1)
        return ((12 - 9 * b - 6 * c) * x * x * x + (-18 + 12 * b + 6 * c) * x * x + (6 - 2 * b)) /
               6;
    if (x <= 2)
        return ((-b - 6 * c) * x * x * x + (6 * b + 30 * c) * x * x + (-12 * b - 48 * c) * x +
                (8 * b + 24 * c)) /
               6;
    return 0;
}

float sinc(float x) {
    x *= kPi;
    return std::abs(x) < 1e-5f ? 1 - x * x / 6 : std::sin(x) / x;
}

bool tabulated(PixelFilterType t) {
    return t != PixelFilterType::Box && t != PixelFilterType::Triangle;
}

}  // namespace

PixelFilterDesc PixelFilterDesc::defaults(PixelFilterType type) {
    PixelFilterDesc d;
    d.type = type;
    switch (type) {
        case PixelFilterType::Box:
            d.radius = {0.5f, 0.5f};
            break;
        case PixelFilterType::Triangle:
        case PixelFilterType::Mitchell:
            d.radius = {2, 2};
            break;
        case PixelFilterType::Gaussian:
            d.radius = {1.5f, 1.5f};
            break;
        case PixelFilterType::Sinc:
            d.radius = {4, 4};
            break;
    }
    return d;
}

std::optional<PixelFilterType> pixelFilterType(std::string_view name) {
    if (name == "box") return PixelFilterType::Box;
    if (name == "triangle") return PixelFilterType::Triangle;
    if (name == "gaussian") return PixelFilterType::Gaussian;
    if (name == "mitchell") return PixelFilterType::Mitchell;
    if (name == "sinc" || name == "lanczos") return PixelFilterType::Sinc;
    return std::nullopt;
}

const char* pixelFilterName(PixelFilterType type) {
    switch (type) {
        case PixelFilterType::Box:
            return "box";
        case PixelFilterType::Triangle:
            return "triangle";
        case PixelFilterType::Gaussian:
            return "gaussian";
        case PixelFilterType::Mitchell:
            return "mitchell";
        case PixelFilterType::Sinc:
            return "sinc";
    }
    return "box";
}

const char* pixelFilterNames() { return "box, triangle, gaussian, mitchell, sinc (or lanczos)"; }

std::string pixelFilterProblem(const PixelFilterDesc& d) {
    auto number = [](float v) {
        char text[32];
        std::snprintf(text, sizeof text, "%g", double(v));
        return std::string(text);
    };
    for (int axis = 0; axis < 2; ++axis) {
        const float r = d.radius[axis];
        if (!(r > 0 && r <= kMaxRadius))
            return std::string(axis == 0 ? "xradius" : "yradius") + " must be in (0, " +
                   number(kMaxRadius) + "] pixels, got " + number(r);
    }
    if (d.type == PixelFilterType::Gaussian && !(d.sigma > 0 && std::isfinite(d.sigma)))
        return "sigma must be a finite number > 0, got " + number(d.sigma);
    if (d.type == PixelFilterType::Mitchell && !(std::isfinite(d.b) && std::isfinite(d.c)))
        return "B and C must be finite numbers";
    if (d.type == PixelFilterType::Sinc && !(d.tau > 0 && std::isfinite(d.tau)))
        return "tau must be a finite number > 0, got " + number(d.tau);
    return "";
}

PixelFilter::PixelFilter(const PixelFilterDesc& desc) : desc_(desc) {
    if (std::string problem = pixelFilterProblem(desc_); !problem.empty())
        throw Error("pixel filter \"" + std::string(pixelFilterName(desc_.type)) +
                    "\": " + problem);
    for (int axis = 0; axis < 2; ++axis) {
        const float r = desc_.radius[axis];
        switch (desc_.type) {
            case PixelFilterType::Box:
                integral_[axis] = 2 * r;
                break;
            case PixelFilterType::Triangle:
                integral_[axis] = r * r;
                break;
            case PixelFilterType::Gaussian:
                // ∫ (g − g(r)) over [−r, r] = erf(r / σ√2) − 2 r g(r).
                integral_[axis] = std::erf(r / (desc_.sigma * std::sqrt(2.0f))) -
                                  2 * r * gaussian(r, desc_.sigma);
                break;
            case PixelFilterType::Mitchell:
                integral_[axis] = r / 2;  // the cubic over [−2, 2] integrates to 1, scaled by r/2
                break;
            case PixelFilterType::Sinc: {
                // Composite Simpson over [−r, r]: the window has no simple antiderivative.
                const int n = 4096;
                const double h = 2.0 * r / n;
                double sum = evaluate1D(-r, axis) + evaluate1D(r, axis);
                for (int i = 1; i < n; ++i)
                    sum += (i % 2 ? 4 : 2) * double(evaluate1D(float(-r + i * h), axis));
                integral_[axis] = float(sum * h / 3);
                break;
            }
        }
        if (!tabulated(desc_.type)) continue;
        // pbrt-v4's FilterSampler: f at the centres of 32 cells per pixel of radius.
        const int cells = std::max(1, int(32 * r));
        std::vector<float> f(static_cast<size_t>(cells));
        sign_[axis].resize(size_t(cells));
        double absSum = 0, sum = 0;
        for (int i = 0; i < cells; ++i) {
            f[size_t(i)] = evaluate1D(-r + 2 * r * (float(i) + 0.5f) / float(cells), axis);
            sign_[axis][size_t(i)] = f[size_t(i)] < 0 ? -1.0f : 1.0f;
            absSum += std::abs(f[size_t(i)]);
            sum += f[size_t(i)];
        }
        table_[axis] = PiecewiseConstant1D(f);
        signedNormalization_ *= sum > 0 ? float(absSum / sum) : 1.0f;
    }
}

float PixelFilter::evaluate1D(float x, int axis) const {
    const float r = desc_.radius[axis];
    // Half-open for the box, so that a splat on a pixel border lands in one pixel.
    if (desc_.type == PixelFilterType::Box) return x >= -r && x < r ? 1.0f : 0.0f;
    if (!(std::abs(x) <= r)) return 0.0f;
    switch (desc_.type) {
        case PixelFilterType::Box:
            return 1;
        case PixelFilterType::Triangle:
            return r - std::abs(x);
        case PixelFilterType::Gaussian:
            return std::max(0.0f, gaussian(x, desc_.sigma) - gaussian(r, desc_.sigma));
        case PixelFilterType::Mitchell:
            return mitchell(2 * x / r, desc_.b, desc_.c);
        case PixelFilterType::Sinc:
            return sinc(x) * sinc(x / desc_.tau);  // pbrt-v4 WindowedSinc
    }
    return 0;
}

float PixelFilter::sample1D(float u, int axis, float& sign) const {
    const float r = desc_.radius[axis];
    sign = 1;
    switch (desc_.type) {
        case PixelFilterType::Box:
            return -r + 2 * r * u;
        case PixelFilterType::Triangle:
            // The tent's inverse CDF, one half each side of the centre.
            return u < 0.5f ? -r + r * std::sqrt(2 * u) : r - r * std::sqrt(2 * (1 - u));
        default: {
            size_t cell = 0;
            const float t = table_[axis].sample(u, nullptr, &cell);
            sign = sign_[axis][cell];
            return -r + 2 * r * t;
        }
    }
}

float PixelFilter::pdf1D(float x, int axis) const {
    const float r = desc_.radius[axis];
    if (!(std::abs(x) <= r)) return 0.0f;
    switch (desc_.type) {
        case PixelFilterType::Box:
            return 1 / (2 * r);
        case PixelFilterType::Triangle:
            return (r - std::abs(x)) / (r * r);
        default:
            return table_[axis].pdf((x + r) / (2 * r)) / (2 * r);
    }
}

PixelFilter::Sample PixelFilter::sample(Vec2 u) const {
    float sx = 1, sy = 1;
    const float x = sample1D(u.x, 0, sx), y = sample1D(u.y, 1, sy);
    return {{x, y}, sx * sy};
}

float PixelFilter::pdf(Vec2 p) const { return pdf1D(p.x, 0) * pdf1D(p.y, 1); }

}  // namespace pm
