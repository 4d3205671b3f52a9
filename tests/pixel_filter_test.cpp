// Pixel filters (src/scene/pixel_filter.h): each filter's integral against quadrature, its
// sampler against its pdf by χ², its weights' signs; and a black-and-white edge rendered with
// each filter by the path tracer, the light tracer and SPPM against the edge convolved with the
// filter.
#include "scene/pixel_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "chi_square.h"
#include "core/error.h"
#include "core/rng.h"
#include "io/scene_json.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace pm {
namespace {

std::vector<PixelFilterDesc> everyFilter() {
    std::vector<PixelFilterDesc> all;
    for (PixelFilterType t :
         {PixelFilterType::Box, PixelFilterType::Triangle, PixelFilterType::Gaussian,
          PixelFilterType::Mitchell, PixelFilterType::Sinc})
        all.push_back(PixelFilterDesc::defaults(t));
    // pbrt's parameters at other values: an anisotropic triangle (classroom's radius 1), a
    // narrow Gaussian, a sharper Mitchell, a two-lobe Lanczos.
    PixelFilterDesc t = PixelFilterDesc::defaults(PixelFilterType::Triangle);
    t.radius = {1, 1.5f};
    PixelFilterDesc g = PixelFilterDesc::defaults(PixelFilterType::Gaussian);
    g.radius = {1, 2};
    g.sigma = 0.3f;
    PixelFilterDesc m = PixelFilterDesc::defaults(PixelFilterType::Mitchell);
    m.b = 0;
    m.c = 0.5f;
    PixelFilterDesc s = PixelFilterDesc::defaults(PixelFilterType::Sinc);
    s.radius = {2, 2};
    s.tau = 2;
    all.insert(all.end(), {t, g, m, s});
    return all;
}

std::string name(const PixelFilterDesc& d) {
    return std::string(pixelFilterName(d.type)) + " r=(" + std::to_string(d.radius.x) + ", " +
           std::to_string(d.radius.y) + ")";
}

/// ∫ f(x, 0) dx over [−r, r] by the midpoint rule on 20000 points (error ~1e-8 of the integral
/// for these piecewise-smooth functions).
double axisIntegral(const PixelFilter& f, int axis) {
    const int n = 20000;
    const double r = f.radius()[axis], h = 2 * r / n;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        const float t = float(-r + (i + 0.5) * h);
        sum += f.evaluate(axis == 0 ? Vec2(t, 0) : Vec2(0, t));
    }
    return sum * h;
}

TEST(PixelFilter, IntegralsMatchQuadrature) {
    for (const PixelFilterDesc& d : everyFilter()) {
        const PixelFilter f(d);
        // Separable: ∫∫ f = ∫ f(x, 0) dx · ∫ f(0, y) dy / f(0, 0).
        const double q = axisIntegral(f, 0) * axisIntegral(f, 1) / f.evaluate({0, 0});
        EXPECT_NEAR(f.integral(), q, 2e-5 * q) << name(d);
    }
    // The closed forms pbrt-v4 states: box 4 r_x r_y, triangle r_x² r_y², Mitchell r_x r_y / 4.
    EXPECT_FLOAT_EQ(PixelFilter(PixelFilterDesc::defaults(PixelFilterType::Box)).integral(), 1);
    EXPECT_FLOAT_EQ(PixelFilter(PixelFilterDesc::defaults(PixelFilterType::Triangle)).integral(),
                    16);
    EXPECT_FLOAT_EQ(PixelFilter(PixelFilterDesc::defaults(PixelFilterType::Mitchell)).integral(),
                    1);
}

TEST(PixelFilter, SamplesFollowTheFilter) {
    for (const PixelFilterDesc& d : everyFilter()) {
        const PixelFilter f(d);
        const Vec2 r = f.radius();
        // 16 × 16 bins over the support; each expects n ∫ pdf over it, by the midpoint rule on
        // 48 × 48 points (exact for the tables, whose cells, 32 per pixel of radius, are whole
        // divisors of 48 per bin for these radii; the tent's error is ~1e-6).
        const int bins = 16, k = 48, n = 200000;
        std::vector<double> observed(bins * bins, 0), expected(bins * bins, 0);
        Rng rng(17, 18);
        double weights = 0;
        for (int i = 0; i < n; ++i) {
            const PixelFilter::Sample s = f.sample({rng.uniform(), rng.uniform()});
            ASSERT_LE(std::abs(s.offset.x), r.x);
            ASSERT_LE(std::abs(s.offset.y), r.y);
            ASSERT_EQ(std::abs(s.weight), 1.0f);
            weights += s.weight;
            const int bx = std::min(bins - 1, int((s.offset.x + r.x) / (2 * r.x) * bins));
            const int by = std::min(bins - 1, int((s.offset.y + r.y) / (2 * r.y) * bins));
            observed[size_t(by * bins + bx)] += 1;
        }
        const double cell = (2.0 * r.x / (bins * k)) * (2.0 * r.y / (bins * k));
        double total = 0;
        for (int b = 0; b < bins * bins; ++b)
            for (int i = 0; i < k; ++i)
                for (int j = 0; j < k; ++j) {
                    const float x = float(-r.x + (b % bins * k + i + 0.5) * 2 * r.x / (bins * k));
                    const float y = float(-r.y + (b / bins * k + j + 0.5) * 2 * r.y / (bins * k));
                    const double p = f.pdf({x, y}) * cell;
                    expected[size_t(b)] += n * p;
                    total += p;
                }
        EXPECT_NEAR(total, 1.0, 1e-5) << name(d) << ": the pdf integrates to 1";
        const test::ChiSquare c = test::chiSquare(observed, expected);
        EXPECT_GT(c.pValue, 1e-3) << name(d) << ": χ² " << c.statistic << " on " << c.dof
                                  << " degrees of freedom";
        // The mean weight is ∫f / ∫|f| = 1 / signedNormalization (σ ≤ 1/√n per sample).
        EXPECT_NEAR(weights / n, 1 / f.signedNormalization(), 4 / std::sqrt(double(n))) << name(d);
    }
}

TEST(PixelFilter, NamesAndBadParameters) {
    EXPECT_EQ(pixelFilterType("lanczos"), PixelFilterType::Sinc);
    EXPECT_EQ(pixelFilterType("gaussian"), PixelFilterType::Gaussian);
    EXPECT_FALSE(pixelFilterType("catmull-rom"));
    PixelFilterDesc d = PixelFilterDesc::defaults(PixelFilterType::Gaussian);
    EXPECT_EQ(d.radius, Vec2(1.5f, 1.5f));
    EXPECT_EQ(d.sigma, 0.5f);
    d.sigma = 0;
    EXPECT_EQ(pixelFilterProblem(d), "sigma must be a finite number > 0, got 0");
    d.sigma = 0.5f;
    d.radius.y = -1;
    EXPECT_EQ(pixelFilterProblem(d), "yradius must be in (0, 16] pixels, got -1");
    try {
        PixelFilter f(d);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(),
                     "pixel filter \"gaussian\": yradius must be in (0, 16] pixels, got -1");
    }
}

/// A white diffuse quad (ρ = 0.8) facing the camera, lit along its normal by E = π: radiance
/// 0.8 exactly where it is, 0 beyond its right edge at x = 0.1037 (a non-integral film column).
/// 32 × 8 pixels; the quad reaches past the image's other borders by more than any filter.
SceneDescription edgeScene(const PixelFilterDesc& filter, Integrator integrator) {
    SceneDescription d = parseScene(R"({
  "camera": {"position": [0, 0, 1], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov": 40,
             "width": 32, "height": 8},
  "render": {"spp": 256, "photons": 1000000, "photons_per_pass": 1000},
  "materials": {"white": {"diffuse": [0.8, 0.8, 0.8]}},
  "shapes": [{"type": "quad", "corner": [-2, -0.6, 0], "edge1": [2.1037, 0, 0],
              "edge2": [0, 1.2, 0], "material": "white"}],
  "lights": [{"type": "directional", "direction": [0, 0, -1], "irradiance": [3.14159265, 3.14159265, 3.14159265]}]
})",
                                    "edge.json", ".", nullptr);
    d.render.filter = filter;
    d.render.integrator = integrator;
    // SPPM's passes (every other integrator renders one image: "passes" would repeat it).
    if (integrator == Integrator::Sppm) d.render.passes = 1024;
    return d;
}

/// The column means of the image against 0.8 times the share of the filter (∫f) left of the
/// edge, at each pixel's centre.
void expectFilteredEdge(const PixelFilterDesc& d, Integrator integrator, double tolerance) {
    Scene scene(edgeScene(d, integrator));
    const Image image = render(scene, Progress::Style::Quiet).image;
    const PixelFilter& f = scene.filter();
    const float edge = scene.camera().project({0.1037f, 0, 0})->x;
    const double total = axisIntegral(f, 0);
    for (int x = 0; x < image.width; ++x) {
        // ∫ f(t, 0) dt for t < edge − centre, by the midpoint rule on 4000 points.
        const double r = f.radius().x, to = std::min<double>(r, edge - (x + 0.5));
        double left = 0;
        if (to > -r) {
            const int n = 4000;
            const double h = (to + r) / n;
            for (int i = 0; i < n; ++i) left += f.evaluate({float(-r + (i + 0.5) * h), 0}) * h;
        }
        double mean = 0;
        for (int y = 0; y < image.height; ++y) mean += image.at(x, y).g;
        mean /= image.height;
        EXPECT_NEAR(mean, 0.8 * left / total, tolerance) << name(d) << ", column " << x;
    }
}

TEST(PixelFilter, EdgeThroughEveryFilterIsTheConvolution) {
    // Path tracer: the radiance is exact at every sample (a delta light on a lone quad), so only
    // where the samples fall varies: 16 × 16 strata per pixel, of which one column of 16
    // straddles the edge, each 0 or 0.8 at random: σ ≈ 0.8 · 4/256 per pixel, /√8 over a column:
    // 0.0045; 0.02 allows 4σ and the ratio estimator's O(1/spp) bias for negative lobes.
    for (const PixelFilterDesc& d : everyFilter()) expectFilteredEdge(d, Integrator::Path, 0.02);
}

TEST(PixelFilter, LightTracerSplatsThroughTheFilter) {
    // ~45% of 10⁶ photons land on the quad's 2.5 m², ~85% of which is in view: ~1500 photons per
    // pixel column-mean, each of equal value: σ ≈ 0.8 / √1500 ≈ 0.02 per pixel, 0.007 per column
    // (Poisson); 0.03 allows 4σ.
    for (PixelFilterType t :
         {PixelFilterType::Box, PixelFilterType::Gaussian, PixelFilterType::Mitchell})
        expectFilteredEdge(PixelFilterDesc::defaults(t), Integrator::Light, 0.03);
}

TEST(PixelFilter, SppmCameraPathsThroughTheFilter) {
    // One filter-distributed camera path per pixel and pass, 1024 passes: σ ≈ 0.8 √(p(1−p)/1024)
    // ≤ 0.0125 per pixel, 0.0044 per column; 0.02 allows 4σ.
    for (PixelFilterType t : {PixelFilterType::Gaussian, PixelFilterType::Mitchell})
        expectFilteredEdge(PixelFilterDesc::defaults(t), Integrator::Sppm, 0.02);
}

}  // namespace
}  // namespace pm
