#include "material/microfacet.h"

#include <array>
#include <cstddef>

namespace pm {
namespace {

/// E(μ, α) of the isotropic distribution, and the mean cosine of the facets that reflect, on a
/// kSide × kSide grid of nodes μ_i = i / (kSide − 1), α_j = j / (kSide − 1), computed once, at
/// first use. With ω_m of density D_ω (sampleVisibleNormal of u) and ω_i its mirror direction,
/// f |cos θ_i| / p = (D G / 4 cos θ_o) / (D_ω / 4 (ω_o · ω_m)) is G / G1(ω_o) where ω_i is
/// above the surface and 0 where it is not, so E = ∫ G / G1 du over the unit square. The
/// integral by the midpoint rule on kU × kV cells with u₁ = 1 − (1 − t)³ (weight 3 (1 − t)²):
/// GGX's long tail of steep facets, those that reflect below the horizon, lies at u₁ → 1.
/// Against 4096 × 256 cells its error is below 2·10⁻⁴ for every α and μ.
class AlbedoTable {
  public:
    static constexpr int kSide = 32;
    static constexpr int kU = 64, kV = 16;

    AlbedoTable() {
        for (int j = 0; j < kSide; ++j) {
            const float alpha = static_cast<float>(j) / (kSide - 1);
            for (int i = 0; i < kSide; ++i) {
                // μ = 0 exactly has no visible normals: its limit, taken at a grazing 0.1°.
                const float mu = std::max(static_cast<float>(i) / (kSide - 1), 1.75e-3f);
                const std::size_t k = index(i, j);
                if (j == 0) {
                    e_[k] = {1.0f, mu};  // a mirror: every facet is the macro-surface
                    continue;
                }
                e_[k] = integrate(mu, alpha);
            }
        }
    }
    /// Bilinear in (μ, α), both clamped to [0, 1].
    MirrorAlbedo lookup(float mu, float alpha) const {
        const float x = std::clamp(mu, 0.0f, 1.0f) * (kSide - 1);
        const float y = std::clamp(alpha, 0.0f, 1.0f) * (kSide - 1);
        const int i = std::min(static_cast<int>(x), kSide - 2);
        const int j = std::min(static_cast<int>(y), kSide - 2);
        const float fx = x - static_cast<float>(i), fy = y - static_cast<float>(j);
        auto at = [&](int a, int b) { return e_[index(a, b)]; };
        auto mix = [&](float MirrorAlbedo::*field) {
            return (1 - fy) * ((1 - fx) * at(i, j).*field + fx * at(i + 1, j).*field) +
                   fy * ((1 - fx) * at(i, j + 1).*field + fx * at(i + 1, j + 1).*field);
        };
        return {mix(&MirrorAlbedo::albedo), mix(&MirrorAlbedo::facetCosine)};
    }

  private:
    /// The node of μ_i, α_j.
    static std::size_t index(int i, int j) {
        return static_cast<std::size_t>(j) * kSide + static_cast<std::size_t>(i);
    }
    static MirrorAlbedo integrate(float mu, float alpha) {
        const TrowbridgeReitz d(alpha, alpha);
        const Vec3 wo{std::sqrt(1 - mu * mu), 0.0f, mu};
        const float g1 = d.G1(wo);
        double e = 0, cosine = 0;
        for (int a = 0; a < kU; ++a) {
            const double t = (a + 0.5) / kU, s = 1 - t;
            const float u1 = static_cast<float>(1 - s * s * s);
            const double weight = 3 * s * s;
            for (int b = 0; b < kV; ++b) {
                const Vec3 wm =
                    d.sampleVisibleNormal(wo, Vec2(u1, (static_cast<float>(b) + 0.5f) / kV));
                const Vec3 wi = reflect(wo, wm);
                if (!(wi.z > 0)) continue;
                const double x = weight * d.G(wo, wi) / g1;
                e += x;
                cosine += x * dot(wo, wm);
            }
        }
        return {static_cast<float>(e / (kU * kV)), static_cast<float>(e > 0 ? cosine / e : mu)};
    }

    std::array<MirrorAlbedo, std::size_t{kSide} * kSide> e_{};
};

}  // namespace

Vec3 TrowbridgeReitz::sampleVisibleNormal(Vec3 w, Vec2 u) const {
    // The view direction in the stretched configuration (α = 1), on the upper side.
    Vec3 wh = normalize(Vec3{alphaX_ * w.x, alphaY_ * w.y, w.z});
    if (wh.z < 0) wh = -wh;
    // A frame around it: t1 horizontal, t2 completing it.
    const Vec3 t1 = wh.z < 0.99999f ? normalize(cross(Vec3{0, 0, 1}, wh)) : Vec3{1, 0, 0};
    const Vec3 t2 = cross(wh, t1);
    // A uniform point on the unit disk (polar map), its far half squeezed toward the horizon
    // by (1 + cos θ_h) / 2: the disk as the visible hemisphere of normals projects onto it.
    const float r = std::sqrt(u.x), phi = 2 * kPi * u.y;
    const float px = r * std::cos(phi);
    float py = r * std::sin(phi);
    const float h = std::sqrt(std::max(0.0f, 1 - px * px)), s = (1 + wh.z) / 2;
    py = (1 - s) * h + s * py;
    const float pz = std::sqrt(std::max(0.0f, 1 - px * px - py * py));
    const Vec3 nh = t1 * px + t2 * py + wh * pz;
    // Unstretched back to the roughness α_x, α_y.
    return normalize(Vec3{alphaX_ * nh.x, alphaY_ * nh.y, std::max(1e-6f, nh.z)});
}

MirrorAlbedo TrowbridgeReitz::mirrorAlbedo(Vec3 w) const {
    static const AlbedoTable table;
    return table.lookup(std::abs(w.z), std::sqrt((alphaX_ * alphaX_ + alphaY_ * alphaY_) * 0.5f));
}

}  // namespace pm
