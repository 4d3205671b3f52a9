// Environment images (src/scene/environment_map.h): the sampler against its pdf by χ² over the
// sphere, for both mappings and a rotation; the pdf's normalisation; ∫L dω; which texel a world
// direction sees; bad images.
#include "scene/environment_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "chi_square.h"
#include "core/error.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "io/pbrt/transform.h"

namespace pm {
namespace {

Image randomImage(int w, int h, uint64_t seed) {
    Image image(w, h);
    Rng rng(seed, 1);
    for (RGB& p : image.pixels) {
        // A quarter of the texels black: the sampler must never pick them.
        const float k = rng.uniform() < 0.25f ? 0.0f : 1.0f;
        p = RGB(k * rng.uniform() * 4, k * rng.uniform(), k * rng.uniform() * 2);
    }
    return image;
}

Affine3 rotation(double angleDeg, Vec3 axis) {
    return pbrt::Transform::rotate(angleDeg, axis).affine();
}

struct SphereBins {
    static constexpr int nz = 12, nphi = 24;
    static int of(Vec3 d) {
        const int iz = std::min(nz - 1, std::max(0, int((d.z + 1) * 0.5f * nz)));
        float phi = std::atan2(d.y, d.x);
        if (phi < 0) phi += 2 * kPi;
        const int ip = std::min(nphi - 1, int(phi / (2 * kPi) * nphi));
        return iz * nphi + ip;
    }
    /// ∫ pdf dω over each bin by the midpoint rule on k × k points uniform in (z, φ), each of
    /// solid angle dz dφ.
    template <typename Pdf>
    static std::vector<double> integrate(const Pdf& pdf, int k) {
        std::vector<double> out(nz * nphi, 0);
        const double dz = 2.0 / (nz * k), dphi = 2 * kPi / (nphi * k);
        for (int b = 0; b < nz * nphi; ++b)
            for (int i = 0; i < k; ++i)
                for (int j = 0; j < k; ++j) {
                    const double z = -1 + (b / nphi * k + i + 0.5) * dz;
                    const double phi = (b % nphi * k + j + 0.5) * dphi;
                    const double r = std::sqrt(std::max(0.0, 1 - z * z));
                    const Vec3 d(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
                    out[size_t(b)] += pdf(d) * dz * dphi;
                }
        return out;
    }
};

void expectSamplerMatchesPdf(const EnvironmentMap& map) {
    const int n = 300000;
    std::vector<double> observed(SphereBins::nz * SphereBins::nphi, 0);
    Rng rng(21, 22);
    int mismatched = 0;
    for (int i = 0; i < n; ++i) {
        const EnvironmentMap::Sample s = map.sample({rng.uniform(), rng.uniform()});
        ASSERT_GT(s.pdf, 0);
        ASSERT_NEAR(length(s.wi), 1.0f, 1e-5f);
        ASSERT_FALSE(s.radiance.isBlack()) << "a black texel was sampled";
        // The pdf of the sampled direction is the one sample() reported, but for directions
        // that round onto a neighbouring texel at a border.
        mismatched += std::abs(map.pdf(s.wi) - s.pdf) > 1e-4f * s.pdf;
        observed[size_t(SphereBins::of(s.wi))] += 1;
    }
    EXPECT_LT(mismatched, n / 1000);
    // 64 × 64 points per bin: bins straddle texel borders, where the midpoint rule errs by
    // ~ (border points / all points) · jump / 2 ≈ 0.2% of a bin's count, against its ~3% noise;
    // and the thin wedges of an equirectangular image's polar texels need a fine grid to be
    // seen at all.
    std::vector<double> expected = SphereBins::integrate([&](Vec3 d) { return map.pdf(d); }, 64);
    double total = 0;
    for (double& e : expected) {
        total += e;
        e *= n;
    }
    EXPECT_NEAR(total, 1.0, 2e-3) << "the pdf integrates to 1 over the sphere";
    const test::ChiSquare c = test::chiSquare(observed, expected);
    EXPECT_GT(c.pValue, 1e-3) << "χ² " << c.statistic << " on " << c.dof << " degrees of freedom";
}

TEST(EnvironmentMap, EqualAreaSamplerMatchesItsPdf) {
    expectSamplerMatchesPdf(EnvironmentMap(randomImage(8, 8, 1), EnvironmentMapping::EqualArea,
                                           rotation(30, {1, 2, 3})));
}

TEST(EnvironmentMap, EquirectangularSamplerMatchesItsPdf) {
    expectSamplerMatchesPdf(EnvironmentMap(
        randomImage(16, 8, 2), EnvironmentMapping::Equirectangular, rotation(-50, {0, 1, 1})));
}

TEST(EnvironmentMap, IntegralOfAConstantImageIs4PiL) {
    for (EnvironmentMapping m :
         {EnvironmentMapping::EqualArea, EnvironmentMapping::Equirectangular}) {
        Image image(m == EnvironmentMapping::EqualArea ? 4 : 64,
                    m == EnvironmentMapping::EqualArea ? 4 : 32);
        for (RGB& p : image.pixels) p = RGB(1, 2, 3);
        const EnvironmentMap map(image, m, Affine3());
        EXPECT_NEAR(map.integral().r, 4 * kPi, 1e-4f);
        EXPECT_NEAR(map.integral().b, 12 * kPi, 1e-4f);
        // Uniform: every direction has pdf 1 / 4π, and sampling returns it.
        EXPECT_NEAR(map.pdf(normalize(Vec3(1, -2, 0.5f))), 1 / (4 * kPi), 1e-6f);
        EXPECT_NEAR(map.sample({0.3f, 0.7f}).pdf, 1 / (4 * kPi), 1e-6f);
    }
}

TEST(EnvironmentMap, RotationTurnsTheImage) {
    // The equal-area square's centre texel is +z of the light's space; rotated 90° about +x,
    // +z goes to −y (right-handed).
    Image image(9, 9);
    image.at(4, 4) = RGB(5);
    const EnvironmentMap map(image, EnvironmentMapping::EqualArea, rotation(90, {1, 0, 0}));
    EXPECT_EQ(map.radiance({0, -1, 0}), RGB(5));
    EXPECT_EQ(map.radiance({0, 0, 1}), RGB(0));
    // Every sample lands in that texel, around −y.
    const EnvironmentMap::Sample s = map.sample({0.1f, 0.9f});
    EXPECT_GT(-s.wi.y, 0.95f);  // the texel spans 4π/81 sr: its corners lie ~16° off its centre
    EXPECT_NEAR(s.pdf, 81 / (4 * kPi), 1e-3f);

    // Equirectangular: the top row is +y, the middle of the image −z, three quarters across +x.
    Image latlong(8, 4);
    latlong.at(6, 1) = RGB(1);  // u ∈ [0.75, 0.875), v ∈ [0.25, 0.5): +x, a little +z, above
    const EnvironmentMap ll(latlong, EnvironmentMapping::Equirectangular, Affine3());
    EXPECT_EQ(ll.radiance(normalize(Vec3(1, 0.3f, 0.2f))), RGB(1));
    EXPECT_EQ(ll.radiance(normalize(Vec3(1, 0.3f, -0.2f))), RGB(0));  // u < 0.75
    EXPECT_EQ(ll.radiance(normalize(Vec3(-1, 0.3f, 0.2f))), RGB(0));
}

TEST(EnvironmentMap, BadImagesAreRefused) {
    auto message = [](Image image, EnvironmentMapping m) {
        try {
            EnvironmentMap map(std::move(image), m, Affine3());
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message(Image(4, 2), EnvironmentMapping::EqualArea),
              "an equal-area environment image must be square, this one is 4x2");
    EXPECT_EQ(message(Image(), EnvironmentMapping::Equirectangular),
              "the environment image is empty");
    Image nan(2, 1);
    nan.at(1, 0).g = std::nanf("");
    EXPECT_EQ(message(nan, EnvironmentMapping::Equirectangular),
              "the environment image has a NaN or infinite value at pixel (1, 0)");
}

}  // namespace
}  // namespace pm
