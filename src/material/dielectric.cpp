#include "material/dielectric.h"

#include <array>
#include <cmath>
#include <cstddef>

#include "material/fresnel.h"

namespace pm {
namespace {

/// What single scattering reflects and transmits (importance mode, no tint) of the light
/// arriving from ω_o, E_R and E_T, on a grid of nodes μ_i = i / 15, α_j = j / 15 and, for light
/// entering a denser medium, η_k = 1 + 2k / 7 (leaving: 1 / η_k), computed once, at first use
/// (0.1 s), as the mirror albedo table (microfacet.cpp): with ω_m of density D_ω, the reflected
/// direction carries F G / G1(ω_o) where it is above the surface, the refracted one
/// (1 − F) G / G1(ω_o) where it is below; the midpoint rule on 16 × 8 cells with
/// u₁ = 1 − (1 − t)³.
class DielectricAlbedoTable {
  public:
    static constexpr int kSide = 16, kEta = 8;
    static constexpr int kU = 16, kV = 8;
    struct Entry {
        float reflected = 0, transmitted = 0;
    };

    DielectricAlbedoTable() {
        for (int side = 0; side < 2; ++side)
            for (int k = 0; k < kEta; ++k) {
                const float n = 1 + 2.0f * static_cast<float>(k) / (kEta - 1);
                const float eta = side == 0 ? n : 1 / n;
                for (int j = 0; j < kSide; ++j)
                    for (int i = 0; i < kSide; ++i) {
                        const float mu = std::max(static_cast<float>(i) / (kSide - 1), 1.75e-3f);
                        const float alpha = static_cast<float>(j) / (kSide - 1);
                        e_[index(side, k, j, i)] = integrate(mu, alpha, eta);
                    }
            }
    }
    /// Trilinear in (μ, α, η), each clamped to the table.
    Entry lookup(float mu, float alpha, float eta) const {
        const int side = eta >= 1 ? 0 : 1;
        const float n = side == 0 ? eta : 1 / eta;
        float w[3];
        int c[3];
        const float x[3] = {std::clamp(mu, 0.0f, 1.0f), std::clamp(alpha, 0.0f, 1.0f),
                            std::clamp((n - 1) / 2, 0.0f, 1.0f)};
        for (int d = 0; d < 3; ++d) {
            const int nodes = d == 2 ? kEta : kSide;
            const float y = x[d] * (nodes - 1);
            c[d] = std::min(static_cast<int>(y), nodes - 2);
            w[d] = y - static_cast<float>(c[d]);
        }
        Entry r;
        for (int corner = 0; corner < 8; ++corner) {
            float weight = 1;
            int at[3];
            for (int d = 0; d < 3; ++d) {
                const int bit = (corner >> d) & 1;
                at[d] = c[d] + bit;
                weight *= bit ? w[d] : 1 - w[d];
            }
            const Entry& e = e_[index(side, at[2], at[1], at[0])];
            r.reflected += weight * e.reflected;
            r.transmitted += weight * e.transmitted;
        }
        return r;
    }

  private:
    static std::size_t index(int side, int k, int j, int i) {
        auto z = [](int n) { return static_cast<std::size_t>(n); };
        return ((z(side) * kEta + z(k)) * kSide + z(j)) * kSide + z(i);
    }
    static Entry integrate(float mu, float alpha, float eta) {
        const Vec3 wo{std::sqrt(1 - mu * mu), 0.0f, mu};
        if (alpha == 0) {  // a smooth interface
            const float fr = fresnelDielectric(mu, eta);
            return {fr, 1 - fr};
        }
        const TrowbridgeReitz d(alpha, alpha);
        const float g1 = d.G1(wo);
        double er = 0, et = 0;
        for (int a = 0; a < kU; ++a) {
            const double t = (a + 0.5) / kU, s = 1 - t;
            const float u1 = static_cast<float>(1 - s * s * s);
            const double weight = 3 * s * s / g1;
            for (int b = 0; b < kV; ++b) {
                const Vec3 wm =
                    d.sampleVisibleNormal(wo, Vec2(u1, (static_cast<float>(b) + 0.5f) / kV));
                const float fr = fresnelDielectric(dot(wo, wm), eta);
                const Vec3 wr = reflect(wo, wm);
                if (wr.z > 0) er += weight * fr * d.G(wo, wr);
                Vec3 wt;
                if (fr < 1 && refract(wo, wm, eta, wt) && wt.z < 0)
                    et += weight * (1 - fr) * d.G(wo, normalize(wt));
            }
        }
        return {static_cast<float>(er / (kU * kV)), static_cast<float>(et / (kU * kV))};
    }

    std::array<Entry, std::size_t{2} * kEta * kSide * kSide> e_{};
};

}  // namespace

bool DielectricLobe::halfVector(Vec3 wo, Vec3 wi, Vec3& wm, float& etap) const {
    if (wo.z <= 0 || wi.z == 0) return false;
    etap = wi.z > 0 ? 1.0f : eta;
    wm = wi * etap + wo;
    if (lengthSquared(wm) == 0) return false;
    wm = normalize(wm);
    if (wm.z < 0) wm = -wm;
    // Facets seen from behind by either direction reflect and transmit nothing.
    return dot(wm, wi) * wi.z >= 0 && dot(wm, wo) >= 0;
}

RGB DielectricLobe::f(Vec3 wo, Vec3 wi, TransportMode mode) const {
    Vec3 wm;
    float etap;
    if (!halfVector(wo, wi, wm, etap) ||
        !any(events, wi.z > 0 ? LobeFlags::Reflection : LobeFlags::Transmission))
        return RGB(0.0f);
    const float fr = fresnelDielectric(dot(wo, wm), eta);
    const float dg = distribution.D(wm) * distribution.G(wo, wi);
    if (wi.z > 0) return t * (dg * fr / (4 * wo.z * wi.z));
    const float wiM = dot(wi, wm), woM = dot(wo, wm);
    const float denom = (wiM + woM / etap) * (wiM + woM / etap);
    float ft = dg * (1 - fr) * std::abs(wiM * woM / (wo.z * wi.z * denom));
    if (mode == TransportMode::Radiance) ft /= etap * etap;
    return t * ft;
}

float DielectricLobe::pdf(Vec3 wo, Vec3 wi, TransportMode) const {
    Vec3 wm;
    float etap;
    if (!halfVector(wo, wi, wm, etap)) return 0.0f;
    const float woM = dot(wo, wm);
    const float fr = fresnelDielectric(woM, eta);
    const float pr = any(events, LobeFlags::Reflection) ? fr : 0.0f;
    const float pt = any(events, LobeFlags::Transmission) ? 1 - fr : 0.0f;
    if (!(pr + pt > 0)) return 0.0f;
    const float visible = distribution.visibleD(wo, wm);
    if (wi.z > 0) return pr / (pr + pt) * visible / (4 * woM);
    const float wiM = dot(wi, wm);
    const float denom = (wiM + woM / etap) * (wiM + woM / etap);
    return pt / (pr + pt) * visible * std::abs(wiM) / denom;
}

std::optional<LobeSample> DielectricLobe::sample(Vec3 wo, float uc, Vec2 u,
                                                 TransportMode mode) const {
    if (wo.z <= 0) return std::nullopt;
    const Vec3 wm = distribution.sampleVisibleNormal(wo, u);
    const float fr = fresnelDielectric(dot(wo, wm), eta);
    const float pr = any(events, LobeFlags::Reflection) ? fr : 0.0f;
    const float pt = any(events, LobeFlags::Transmission) ? 1 - fr : 0.0f;
    if (!(pr + pt > 0)) return std::nullopt;
    Vec3 wi;
    LobeFlags event;
    if (uc * (pr + pt) < pr) {
        wi = normalize(reflect(wo, wm));
        if (wi.z <= 0) return std::nullopt;
        event = LobeFlags::Glossy | LobeFlags::Reflection;
    } else {
        if (!refract(wo, wm, eta, wi)) return std::nullopt;
        wi = normalize(wi);
        if (wi.z >= 0) return std::nullopt;
        event = LobeFlags::Glossy | LobeFlags::Transmission;
    }
    const float p = pdf(wo, wi, mode);
    if (!(p > 0)) return std::nullopt;
    const RGB value = f(wo, wi, mode);
    return LobeSample{wi, value * (std::abs(wi.z) / p), value, p, event};
}

RGB DielectricLobe::albedo(Vec3 wo, TransportMode mode) const {
    if (wo.z <= 0) return RGB(0.0f);
    static const DielectricAlbedoTable table;
    const float ax = distribution.alphaX(), ay = distribution.alphaY();
    const auto e = table.lookup(wo.z, std::sqrt((ax * ax + ay * ay) * 0.5f), eta);
    const float s = mode == TransportMode::Radiance ? 1 / (eta * eta) : 1.0f;
    const float r = any(events, LobeFlags::Reflection) ? e.reflected : 0.0f;
    return t * (r + (any(events, LobeFlags::Transmission) ? e.transmitted * s : 0.0f));
}

}  // namespace pm
