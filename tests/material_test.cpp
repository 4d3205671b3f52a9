// Jensen's material as a BSDF (src/material/): the seed's Russian roulette over its lobes, the
// Phong lobe's density and sampler, Fresnel, Snell, the mixture sampler and the geometric-normal
// rule.
#include "material/material.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/rng.h"
#include "core/sampling.h"
#include "material/fresnel.h"

namespace pm {
namespace {

const Vec3 kUp{0, 0, 1};

/// The BSDF of m at a point of normal +z seen from wo (outside).
Bsdf bsdfOf(const JensenModel& j, Vec3 wo, TransportMode mode = TransportMode::Importance) {
    Bsdf b(Frame(kUp), kUp, wo, mode);
    Material{"", j}.addLobes(b, true, TextureContext{}, TextureSet{});
    return b;
}

/// A Jensen material with d + s + g <= 1 per channel: a random total split at two sorted cuts.
JensenModel randomMaterial(Rng& rng) {
    JensenModel m;
    for (int ch = 0; ch < 3; ++ch) {
        float total = rng.uniform();
        float cut[2] = {rng.uniform(), rng.uniform()};
        std::sort(cut, cut + 2);
        m.diffuse.value[ch] = total * cut[0];
        m.specular.value[ch] = total * (cut[1] - cut[0]);
        m.glossy.value[ch] = total * (1 - cut[1]);
    }
    m.exponent.value = 20;
    return m;
}

/// Which of d, s, g an event is.
int kindOf(LobeFlags f) {
    return any(f, LobeFlags::Diffuse) ? 0 : any(f, LobeFlags::Specular) ? 1 : 2;
}

TEST(Material, RouletteProbabilitiesFollowTheSeed) {
    // ξ swept over [0, 1) in N equal steps: the fraction of steps that end in each event is
    // P_d, P_s, P_g within 1 / N (seed: P_r = max_c(d + s + g), split by the channel sums).
    Rng rng(7, 1);
    const int n = 100000;
    for (int trial = 0; trial < 20; ++trial) {
        JensenModel m = randomMaterial(rng);
        Bsdf b = bsdfOf(m, kUp);
        int events[3] = {0, 0, 0};
        for (int i = 0; i < n; ++i) {
            RGB power(1.0f);
            if (auto s = b.scatter((i + 0.5f) / n, Vec2(0.5f, 0.5f), power))
                ++events[kindOf(s->flags)];
        }
        RGB all = m.diffuse.value + m.specular.value + m.glossy.value;
        float pr = all.maxComponent(), sum = all.sum();
        EXPECT_NEAR(events[0] / double(n), m.diffuse.value.sum() / sum * pr, 2.0 / n);
        EXPECT_NEAR(events[1] / double(n), m.specular.value.sum() / sum * pr, 2.0 / n);
        EXPECT_NEAR(events[2] / double(n), m.glossy.value.sum() / sum * pr, 2.0 / n);
    }
}

TEST(Material, MeanSurvivingPowerEqualsCoefficients) {
    // For each event X = 1{event} · c / P: E[X] = c, Var[X] = c² (1/P − 1). With N draws the
    // mean's standard deviation is √(Var / N); we allow 5 of them. Diffuse and mirror only
    // (the glossy lobe's weight depends on the direction: the next test).
    Rng rng(11, 2);
    const int n = 400000;
    for (int trial = 0; trial < 5; ++trial) {
        JensenModel m = randomMaterial(rng);
        m.glossy = RGB(0.0f);
        Bsdf b = bsdfOf(m, normalize(Vec3{0.3f, 0.2f, 0.9f}));
        RGB sum[2];
        int count[2] = {0, 0};
        for (int i = 0; i < n; ++i) {
            RGB power(1.0f);
            float xi = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
            if (auto s = b.scatter(xi, Vec2(u1, u2), power)) {
                sum[kindOf(s->flags)] += power;
                ++count[kindOf(s->flags)];
            }
        }
        const RGB coef[2] = {m.diffuse.value, m.specular.value};
        for (int k = 0; k < 2; ++k)
            for (int ch = 0; ch < 3; ++ch) {
                const double p = count[k] / double(n);
                const double sigma = p > 0 ? coef[k][ch] * std::sqrt((1 / p - 1) / n) : 0.0;
                EXPECT_NEAR(sum[k][ch] / n, coef[k][ch], 5 * sigma + 1e-7)
                    << "trial " << trial << " event " << k << " channel " << ch;
            }
    }
}

/// ∫ lobe cos θ dω over the hemisphere by the midpoint rule in (cos θ, φ): the lobe albedo
/// per unit g for viewing direction wo (deterministic reference for the sampled estimates).
double lobeAlbedo(const PhongLobe& lobe, Vec3 wo) {
    const int nu = 2000, nphi = 800;
    double sum = 0;
    for (int i = 0; i < nu; ++i) {
        float c = (static_cast<float>(i) + 0.5f) / nu;  // cos θ; dω = d(cos θ) dφ
        float s = std::sqrt(1 - c * c);
        for (int j = 0; j < nphi; ++j) {
            float phi = 2 * kPi * (static_cast<float>(j) + 0.5f) / nphi;
            Vec3 wi{s * std::cos(phi), s * std::sin(phi), c};
            sum += lobe.lobe(wo, wi) * c;
        }
    }
    return sum * (1.0 / nu) * (2 * kPi / nphi);
}

TEST(Material, PhongPdfIntegratesToOneAndSamplesItsMoments) {
    const Vec3 wo = normalize(Vec3{0.6f, 0.1f, 0.8f});
    for (float exponent : {1.0f, 20.0f, 200.0f}) {
        const PhongLobe lobe{RGB(0.5f), exponent};
        Rng rng(3, static_cast<uint64_t>(exponent));
        const int count = 200000;
        // ∫ pdf dω = E[4π pdf(w)] for uniform w; tolerance 5 sample standard deviations.
        double sum = 0, sum2 = 0;
        for (int i = 0; i < count; ++i) {
            double x = 4 * kPi *
                       lobe.pdf(wo, sampleUniformSphere(rng.uniform(), rng.uniform()),
                                TransportMode::Radiance);
            sum += x;
            sum2 += x * x;
        }
        double mean = sum / count, sigma = std::sqrt((sum2 / count - mean * mean) / count);
        EXPECT_NEAR(mean, 1.0, 5 * sigma) << "n = " << exponent;

        // Samples lie on wo's side, unit, and weigh f cos θ / pdf.
        for (int i = 0; i < count; ++i) {
            auto s =
                lobe.sample(wo, 0.5f, Vec2(rng.uniform(), rng.uniform()), TransportMode::Radiance);
            if (!s) continue;
            ASSERT_NEAR(length(s->wi), 1.0f, 1e-4f);
            ASSERT_GT(s->wi.z, 0.0f);
            if (s->pdf > 1e-3f) {
                float ratio = s->f.r * s->wi.z / s->pdf;
                ASSERT_NEAR(ratio, s->weight.r, 1e-4f * ratio + 1e-6f);
            }
        }
    }
}

TEST(Material, GlossyRouletteKeepsMeanPowerAtCoefficientTimesAlbedo) {
    // A photon surviving as glossy carries g / P_g · (n+2)/(n+1) cos θ; its mean over roulette
    // and lobe is g · albedo(wo). At normal incidence the lobe albedo is exactly 1; at 60° part
    // of the lobe is below the surface. X ≤ (g / P_g)(n+2)/(n+1): Var ≤ E[X²] ≤ max X · E[X];
    // 5 σ.
    JensenModel m;
    m.diffuse = RGB(0.3f, 0.2f, 0.1f);
    m.glossy = RGB(0.2f, 0.4f, 0.3f);
    m.exponent = 20;
    Rng rng(5, 9);
    const int count = 400000;
    for (Vec3 wo : {Vec3{0, 0, 1}, normalize(Vec3{std::sqrt(3.0f), 0, 1})}) {
        Bsdf b = bsdfOf(m, wo);
        const float pg =
            m.glossy.value.sum() / (m.diffuse.value + m.glossy.value).sum() * 0.6f;  // P_r = 0.6
        RGB sum;
        for (int i = 0; i < count; ++i) {
            RGB power(1.0f);
            float xi = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
            auto s = b.scatter(xi, Vec2(u1, u2), power);
            if (s && any(s->flags, LobeFlags::Glossy)) sum += power;
        }
        const double albedo = lobeAlbedo(PhongLobe{m.glossy.value, m.exponent.value}, wo);
        if (wo.z == 1) {
            EXPECT_NEAR(albedo, 1.0, 1e-3);  // the quadrature itself
        }
        for (int ch = 0; ch < 3; ++ch) {
            double expected = m.glossy.value[ch] * albedo;
            double maxX = m.glossy.value[ch] / pg * (22.0 / 21.0);
            double sigma = std::sqrt(maxX * expected / count);
            EXPECT_NEAR(sum[ch] / count, expected, 5 * sigma) << "wo.z " << wo.z << " ch " << ch;
        }
        if (wo.z < 1) {
            EXPECT_LT(albedo, 0.95);  // the grazing-angle loss is real
        }
    }
}

TEST(Material, FresnelSplitsTheDielectricIntoReflectionAndRefraction) {
    JensenModel glass;
    glass.transmission = RGB(1.0f);
    glass.ior = 1.5f;
    // Normal incidence: F = ((n - 1) / (n + 1))^2 = 0.04.
    Bsdf::BranchList branches;
    Bsdf b = bsdfOf(glass, kUp);
    ASSERT_EQ(b.specularBranches(branches), 2);
    EXPECT_NEAR(branches[0].weight.g, 0.04f, 1e-5f);
    EXPECT_NEAR(branches[1].weight.g, 0.96f, 1e-5f);
    EXPECT_NEAR(branches[1].wi.z, -1.0f, 1e-6f);
    // Radiance entering the glass is divided by η², the power of a photon is not.
    Bsdf r = bsdfOf(glass, kUp, TransportMode::Radiance);
    ASSERT_EQ(r.specularBranches(branches), 2);
    EXPECT_NEAR(branches[1].weight.g, 0.96f / 2.25f, 1e-5f);
    // Beyond the critical angle from inside, everything reflects.
    Bsdf inside(Frame(kUp), kUp, normalize(Vec3{1, 0, 0.2f}), TransportMode::Importance);
    Material{"", glass}.addLobes(inside, false, TextureContext{}, TextureSet{});
    ASSERT_EQ(inside.specularBranches(branches), 1);
    EXPECT_FLOAT_EQ(branches[0].weight.r, 1.0f);
    EXPECT_NEAR(fresnelDielectric(0.2f, 1 / 1.5f), 1.0f, 0.0f);
}

TEST(Material, RefractionObeysSnell) {
    Vec3 n{0, 0, 1};
    Vec3 wi = normalize(Vec3{1, 0, 1});  // 45 degrees
    Vec3 wt;
    ASSERT_TRUE(refract(wi, n, 1.5f, wt));
    float sinT = std::sqrt(wt.x * wt.x + wt.y * wt.y);
    EXPECT_NEAR(sinT, std::sin(0.78539816f) / 1.5f, 1e-5f);
    EXPECT_LT(wt.z, 0.0f);
    EXPECT_LT(wt.x, 0.0f);
}

TEST(Material, MixtureSampleWeightIsFCosOverPdfAndPdfIntegratesToOne) {
    // Diffuse + glossy: every sample's weight is the mixture's f cos θ / pdf, and the mixture
    // pdf over the sphere integrates to 1 less what the Phong lobe puts below the surface
    // (counted exactly by the lobe's own pdf). 5 σ of the uniform-sphere estimate.
    JensenModel m;
    m.diffuse = RGB(0.4f, 0.3f, 0.2f);
    m.glossy = RGB(0.3f, 0.3f, 0.5f);
    m.exponent = 10;
    const Vec3 wo = normalize(Vec3{0.5f, -0.2f, 0.8f});
    Bsdf b = bsdfOf(m, wo, TransportMode::Radiance);
    Rng rng(21, 4);
    const int count = 200000;
    double sum = 0, sum2 = 0, below = 0;
    const float pd = m.diffuse.value.average() / (m.diffuse.value + m.glossy.value).average();
    const PhongLobe phong{m.glossy.value, m.exponent.value};
    for (int i = 0; i < count; ++i) {
        Vec3 w = sampleUniformSphere(rng.uniform(), rng.uniform());
        double x = 4 * kPi * b.pdf(w);
        sum += x;
        sum2 += x * x;
        if (w.z <= 0) below += 4 * kPi * (1 - pd) * phong.pdf(wo, w, TransportMode::Radiance);
    }
    const double mean = sum / count, sigma = std::sqrt((sum2 / count - mean * mean) / count);
    EXPECT_NEAR(mean, 1.0 - below / count, 5 * sigma);
    for (int i = 0; i < 1000; ++i) {
        auto s = b.sample(LobeFlags::NonDelta, rng.uniform(), rng.uniform(),
                          Vec2(rng.uniform(), rng.uniform()));
        if (!s) continue;
        RGB expected = b.f(s->wi) * (s->wi.z / b.pdf(s->wi));
        for (int ch = 0; ch < 3; ++ch)
            ASSERT_NEAR(s->weight[ch], expected[ch], 1e-4f * expected[ch] + 1e-6f);
    }
}

TEST(Material, ShadingNormalNeverLetsLightThroughTheSurface) {
    // A shading normal tilted 30° from the geometric one: a direction above the shading
    // normal's horizon but below the true surface gets no reflection, and none is sampled.
    JensenModel m;
    m.diffuse = RGB(0.8f);
    const Vec3 ns = normalize(Vec3{0.5f, 0, 0.866f});
    const Vec3 wo = normalize(Vec3{0.3f, 0.4f, 0.5f});
    Bsdf b(Frame(ns), kUp, wo, TransportMode::Radiance);
    Material{"", m}.addLobes(b, true, TextureContext{}, TextureSet{});
    const Vec3 leak = normalize(Vec3{0.9f, 0, -0.2f});  // above ns, below ng
    ASSERT_GT(dot(leak, ns), 0.0f);
    EXPECT_TRUE(b.f(leak).isBlack());
    Rng rng(2, 2);
    for (int i = 0; i < 10000; ++i) {
        auto s = b.sample(LobeFlags::All, rng.uniform(), rng.uniform(),
                          Vec2(rng.uniform(), rng.uniform()));
        if (s) {
            ASSERT_GT(s->wi.z, 0.0f);
        }
    }
}

TEST(Material, MixPicksItsSecondComponentWithProbabilityAmount) {
    // pbrt-v4's mix: per hit, materials[1] with probability `amount` by a hash of the hit, the
    // same answer for the same hit. Over 20000 distinct hits the fraction is binomial: 5σ.
    std::vector<Material> all(4);
    all[0].model = JensenModel{};
    all[1].model = ConductorModel{};
    MixModel inner;
    inner.materials = {0, 1};
    inner.amount.value = 0.3f;
    all[2].model = inner;
    MixModel outer;  // a mix of a mix and a material: followed until it is not a mix
    outer.materials = {2, 0};
    outer.amount.value = 0.5f;
    all[3].model = outer;
    Rng rng(17, 3);
    const int n = 20000;
    int second = 0, nested = 0;
    for (int i = 0; i < n; ++i) {
        TextureContext ctx;
        ctx.p = Vec3(rng.uniform(), rng.uniform(), rng.uniform());
        ctx.wo = sampleCosineHemisphere(rng.uniform(), rng.uniform());
        const Material& m = resolveMaterial(all, 2, ctx, TextureSet{});
        second += &m == &all[1];
        EXPECT_EQ(&m, &resolveMaterial(all, 2, ctx, TextureSet{}));  // deterministic
        nested += &resolveMaterial(all, 3, ctx, TextureSet{}) == &all[1];
    }
    const double sigma = std::sqrt(0.3 * 0.7 / n), sigmaNested = std::sqrt(0.15 * 0.85 / n);
    EXPECT_NEAR(double(second) / n, 0.3, 5 * sigma);
    EXPECT_NEAR(double(nested) / n, 0.5 * 0.3, 5 * sigmaNested);
    // amount 0 and 1 pick one side at every hit.
    inner.amount.value = 0;
    all[2].model = inner;
    EXPECT_EQ(&resolveMaterial(all, 2, TextureContext{}, TextureSet{}), &all[0]);
    inner.amount.value = 1;
    all[2].model = inner;
    EXPECT_EQ(&resolveMaterial(all, 2, TextureContext{}, TextureSet{}), &all[1]);
}

}  // namespace
}  // namespace pm
