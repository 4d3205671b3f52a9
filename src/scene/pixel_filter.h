// Pixel reconstruction filters as pbrt-v4 defines them (filters.h): box, triangle, Gaussian,
// Mitchell–Netravali and Lanczos (windowed sinc), separable products f(x, y) = f₁(x) f₂(y)
// of offsets from the pixel's centre, in pixels. Camera samples are placed by filter importance
// sampling (pbrt-v4's FilterSampler): offsets drawn with density ∝ |f|, exactly for the box and
// triangle, from a table of f at 32 cells per pixel of radius for the others (pbrt's resolution;
// separable, so one table per axis), each sample weighted by the sign of f there. A pixel is
// Σ w L / Σ w over its samples, as pbrt-v4's RGBFilm (so a box filter is the plain mean, and
// negative lobes subtract); a splat at a film point adds f / ∫f to each pixel within reach.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/piecewise_constant.h"
#include "core/vec2.h"

namespace pm {

enum class PixelFilterType { Box, Triangle, Gaussian, Mitchell, Sinc };

/// A filter by pbrt-v4's parameters (names in the comments).
struct PixelFilterDesc {
    PixelFilterType type = PixelFilterType::Box;
    Vec2 radius{0.5f, 0.5f};  ///< "xradius", "yradius", pixels
    float sigma = 0.5f;       ///< Gaussian: "sigma", pixels
    float b = 1.0f / 3.0f;    ///< Mitchell: "B"
    float c = 1.0f / 3.0f;    ///< Mitchell: "C"
    float tau = 3.0f;         ///< sinc: "tau", lobes of the Lanczos window

    /// The filter of this type with pbrt-v4's defaults: radius 0.5 (box), 2 (triangle),
    /// 1.5 with σ = 0.5 (Gaussian), 2 with B = C = 1/3 (Mitchell), 4 with τ = 3 (sinc).
    static PixelFilterDesc defaults(PixelFilterType type);
    bool operator==(const PixelFilterDesc&) const = default;
};

/// "box", "triangle", "gaussian", "mitchell", "sinc" (pbrt-v4's names; "lanczos" is taken for
/// "sinc"), or nullopt.
std::optional<PixelFilterType> pixelFilterType(std::string_view name);
/// pbrt-v4's name of the type.
const char* pixelFilterName(PixelFilterType type);
/// The names pixelFilterType accepts, for messages: "box, triangle, gaussian, mitchell, sinc".
const char* pixelFilterNames();
/// Empty if the parameters make a filter, else what is wrong with them ("xradius must be a
/// finite number > 0, got 0").
std::string pixelFilterProblem(const PixelFilterDesc& desc);

class PixelFilter {
  public:
    /// Throws pm::Error (without a place) with pixelFilterProblem's message for bad parameters.
    explicit PixelFilter(const PixelFilterDesc& desc = {});

    const PixelFilterDesc& desc() const { return desc_; }
    Vec2 radius() const { return desc_.radius; }
    /// f at offset p from the pixel's centre (0 beyond the radius).
    float evaluate(Vec2 p) const { return evaluate1D(p.x, 0) * evaluate1D(p.y, 1); }
    /// ∫∫ f over its support (closed forms; the sinc's by quadrature).
    float integral() const { return integral_[0] * integral_[1]; }

    struct Sample {
        Vec2 offset;   ///< from the pixel's centre, pixels
        float weight;  ///< +1 or −1: the sign of f there
    };
    /// An offset with density pdf(offset) for u ∈ [0, 1)², continuous and monotone in each
    /// coordinate (stratified u stay stratified).
    Sample sample(Vec2 u) const;
    /// The density of sample()'s offsets: |f| / ∫|f| (of the table where there is one).
    float pdf(Vec2 p) const;
    /// E[w L] over sample() is ∫ f L / ∫|f| (∫ of the table): this ratio ∫|f| / ∫ f turns a mean
    /// of weighted samples into the filtered value without dividing by Σ w (1 for filters
    /// without negative lobes).
    float signedNormalization() const { return signedNormalization_; }

  private:
    float evaluate1D(float x, int axis) const;
    float sample1D(float u, int axis, float& sign) const;
    float pdf1D(float x, int axis) const;

    PixelFilterDesc desc_;
    float integral_[2] = {1, 1};
    /// Tabulated filters: |f| per cell over [−r, r] and the sign of each cell, per axis.
    PiecewiseConstant1D table_[2];
    std::vector<float> sign_[2];
    float signedNormalization_ = 1;
};

}  // namespace pm
