#include "material/layered.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/rng.h"
#include "core/sampling.h"
#include "material/fresnel.h"
#include "medium/phase_function.h"

namespace pm {
namespace {

constexpr Vec3 flipZ(Vec3 w) { return {w.x, w.y, -w.z}; }

/// The other transport mode: the walks of f join ω_i by sampling the coat from ω_i's side,
/// where the adjoint BSDF is the one to sample (f_radiance(a, b) = f_importance(b, a)).
TransportMode adjoint(TransportMode m) {
    return m == TransportMode::Radiance ? TransportMode::Importance : TransportMode::Radiance;
}

/// Different salts keep the numbers of f, pdf and sample at the same directions independent.
enum Salt : uint64_t { kSaltF = 0x6c61796572656466, kSaltPdf = 0x6c61796572656470 };

/// A generator whose numbers are a fixed function of two directions (pbrt-v4 seeds its layered
/// estimates with a hash of ω_o and ω_i likewise), each number below 1.
class WalkRng {
  public:
    WalkRng(uint64_t salt, Vec3 a, Vec3 b, float c = 0)
        : rng_(hashFloats(salt, {a.x, a.y, a.z}), hashFloats(salt, {b.x, b.y, b.z, c})) {}
    float operator()() { return rng_.uniform(); }
    Vec2 pair() {
        const float u1 = rng_.uniform();
        return {u1, rng_.uniform()};
    }

  private:
    Rng rng_;
};

/// A sample that carries something: pbrt-v4's `!bs || !bs->f || bs->pdf == 0 || bs->wi.z == 0`.
bool usable(const std::optional<LobeSample>& s) {
    return s && !s->weight.isBlack() && s->pdf > 0 && s->wi.z != 0;
}

/// pbrt-v4 keeps the slab at least the smallest float thick: the coat and the base are apart.
CoatSlab clamped(CoatSlab slab) {
    slab.thickness = std::max(slab.thickness, std::numeric_limits<float>::min());
    return slab;
}

/// Σ_{k<K} x^k: the bounces a walk of maxDepth events allows (K = maxDepth / 2 round trips).
RGB geometricSum(RGB x, int terms) {
    RGB sum;
    for (int c = 0; c < 3; ++c) {
        const float v = std::clamp(x[c], 0.0f, 1.0f);
        sum[c] = v >= 1 ? static_cast<float>(terms)
                        : (1 - std::pow(v, static_cast<float>(terms))) / (1 - v);
    }
    return sum;
}

/// What a rough or smooth interface reflects and transmits (importance: no η²) of the light
/// from a direction of cosine mu, from outside (index eta on the other side) or inside.
struct CoatAlbedo {
    float reflected, transmitted;
};
CoatAlbedo coatAlbedo(const CoatInterface& top, float mu, bool inside) {
    const float eta = inside ? 1 / top.eta : top.eta;
    if (top.smooth()) {
        const float fr = fresnelDielectric(mu, eta);
        return {fr, 1 - fr};
    }
    const Vec3 w{std::sqrt(std::max(0.0f, 1 - mu * mu)), 0.0f, mu};
    auto part = [&](LobeFlags events) {
        return DielectricLobe{top.distribution, eta, RGB(1.0f), events}
            .albedo(w, TransportMode::Importance)
            .r;
    };
    return {part(LobeFlags::Reflection), part(LobeFlags::Transmission)};
}

/// The cosine in the slab of light refracted from (or leaving toward) cosine mu outside.
float refractedCosine(float mu, float eta) {
    return std::sqrt(std::max(0.0f, 1 - (1 - mu * mu) / (eta * eta)));
}

/// One crossing of the slab at cosine mu for the albedo estimate: absorption only, the
/// scattered light counted as going on (exact without scattering).
RGB crossing(const CoatSlab& slab, float mu) {
    const float depth = slab.thickness / std::max(mu, 1e-4f);
    RGB t;
    for (int c = 0; c < 3; ++c) t[c] = std::exp(-(1 - slab.albedo[c]) * depth);
    return t;
}

/// The weight of CoatedMirrorLobe (its comment has the formula); τ = crossing's, which is the
/// unscattered fraction exp(−thickness / cos θ_t) for a non-scattering slab.
RGB mirrorChain(float mu, float eta, RGB r, RGB tau, int maxDepth) {
    const float fr = fresnelDielectric(mu, eta);
    const RGB tau2 = tau * tau;
    return r * tau2 * ((1 - fr) * (1 - fr)) * geometricSum(r * tau2 * fr, maxDepth / 2);
}

}  // namespace

// ---- CoatInterface ----

RGB CoatInterface::f(Vec3 wo, Vec3 wi, TransportMode mode) const {
    if (smooth() || wo.z == 0) return RGB(0.0f);
    if (wo.z > 0) return DielectricLobe{distribution, eta}.f(wo, wi, mode);
    return DielectricLobe{distribution, 1 / eta}.f(flipZ(wo), flipZ(wi), mode);
}

float CoatInterface::pdf(Vec3 wo, Vec3 wi, TransportMode mode, LobeFlags events) const {
    if (smooth() || wo.z == 0) return 0.0f;
    if (wo.z > 0) return DielectricLobe{distribution, eta, RGB(1.0f), events}.pdf(wo, wi, mode);
    return DielectricLobe{distribution, 1 / eta, RGB(1.0f), events}.pdf(flipZ(wo), flipZ(wi), mode);
}

std::optional<LobeSample> CoatInterface::sample(Vec3 wo, float uc, Vec2 u, TransportMode mode,
                                                LobeFlags events) const {
    if (wo.z == 0) return std::nullopt;
    const bool below = wo.z < 0;
    const float e = below ? 1 / eta : eta;
    const Vec3 w = below ? flipZ(wo) : wo;
    std::optional<LobeSample> s =
        smooth() ? SmoothDielectricLobe{RGB(1.0f), e, events}.sample(w, uc, u, mode)
                 : DielectricLobe{distribution, e, RGB(1.0f), events}.sample(w, uc, u, mode);
    if (s && below) s->wi = flipZ(s->wi);
    return s;
}

// ---- CoatSlab ----

float CoatSlab::transmittance(float dz, Vec3 w) const {
    if (std::abs(dz) <= std::numeric_limits<float>::min()) return 1.0f;
    return std::exp(-std::abs(dz / w.z));
}

// ---- LayeredLobe ----

template <class Base>
LobeFlags LayeredLobe<Base>::flags() const {
    const bool diffuse = slab.scatters() || any(base.flags(), LobeFlags::Diffuse);
    return LobeFlags::Reflection | (diffuse ? LobeFlags::Diffuse : LobeFlags::Glossy);
}

template <class Base>
RGB LayeredLobe<Base>::f(Vec3 wo, Vec3 wi, TransportMode mode) const {
    if (wo.z <= 0 || wi.z <= 0) return RGB(0.0f);
    // The walk enters through the top and leaves through it (exit height = thickness); the base
    // is the other interface. Every term below is one of pbrt-v4's (§14.3.2).
    const CoatSlab slab = clamped(this->slab);
    const float exitZ = slab.thickness;
    const bool baseSpecular = isSpecular(base.flags()), topSpecular = top.smooth();
    RGB sum;
    WalkRng r(kSaltF, wo, wi);
    const HenyeyGreenstein phase(slab.g);
    for (int s = 0; s < slab.nSamples; ++s) {
        const std::optional<LobeSample> wos =
            top.sample(wo, r(), r.pair(), mode, LobeFlags::Transmission);
        if (!usable(wos)) continue;
        // A virtual light at ω_i, its direction into the slab sampled from the adjoint coat.
        const std::optional<LobeSample> wis =
            top.sample(wi, r(), r.pair(), adjoint(mode), LobeFlags::Transmission);
        if (!usable(wis)) continue;
        const RGB wisRatio = wis->weight / std::abs(wis->wi.z);  // f / pdf
        RGB beta = wos->weight;
        float z = slab.thickness;
        Vec3 w = wos->wi;
        for (int depth = 0; depth < slab.maxDepth; ++depth) {
            if (depth > 3 && beta.maxComponent() < 0.25f) {  // Russian roulette
                const float q = std::max(0.0f, 1 - beta.maxComponent());
                if (r() < q) break;
                beta = beta / (1 - q);
            }
            if (!slab.scatters()) {
                z = z == slab.thickness ? 0.0f : slab.thickness;
                beta *= slab.transmittance(slab.thickness, w);
            } else {
                // A free flight of unit extinction along w (its height change |cos θ| × length).
                const float dz = -std::log1p(-r()) * std::abs(w.z);
                const float zp = w.z > 0 ? z + dz : z - dz;
                if (0 < zp && zp < slab.thickness) {
                    // Scattering in the slab: next-event estimation toward the coat along wis,
                    // then a new direction from the phase function.
                    const float pPhase = phase.p(-w, -wis->wi);
                    const float wt = topSpecular ? 1.0f : powerHeuristic(wis->pdf, pPhase);
                    sum += beta * slab.albedo * wisRatio *
                           (pPhase * wt * slab.transmittance(zp - exitZ, wis->wi));
                    const Vec2 u = r.pair();
                    const PhaseSample ps = phase.sample(-w, u.x, u.y);
                    if (!(ps.pdf > 0) || ps.wi.z == 0) continue;
                    beta *= slab.albedo;  // p / pdf = 1: HG is sampled exactly
                    w = ps.wi;
                    z = zp;
                    if (z < exitZ && w.z > 0 && !topSpecular) {
                        // ... and toward ω_i through the coat along the phase sample, MIS
                        // against the coat's sampling from ω_i of −w (layered.h: not pbrt-v4's
                        // pdf(−w → ω_i), which biases f up under a rough coat).
                        const RGB fExit = top.f(-w, wi, mode);
                        if (!fExit.isBlack()) {
                            const float exitPdf =
                                top.pdf(wi, -w, adjoint(mode), LobeFlags::Transmission);
                            sum += beta * fExit *
                                   (slab.transmittance(zp - exitZ, w) *
                                    powerHeuristic(ps.pdf, exitPdf));
                        }
                    }
                    continue;
                }
                z = std::clamp(zp, 0.0f, slab.thickness);
            }
            if (z == exitZ) {
                // Back down off the coat's underside.
                const std::optional<LobeSample> bs =
                    top.sample(-w, r(), r.pair(), mode, LobeFlags::Reflection);
                if (!usable(bs)) break;
                beta *= bs->weight;
                w = bs->wi;
                continue;
            }
            // At the base: next-event estimation toward ω_i along wis, then a bounce, then
            // toward ω_i along the bounce (the two strategies weighted by the power heuristic,
            // each against the other's density of the same interior direction).
            if (!baseSpecular) {
                const float wt =
                    topSpecular ? 1.0f : powerHeuristic(wis->pdf, base.pdf(-w, -wis->wi, mode));
                sum += beta * base.f(-w, -wis->wi, mode) * wisRatio *
                       (std::abs(wis->wi.z) * wt * slab.transmittance(slab.thickness, wis->wi));
            }
            const std::optional<LobeSample> bs = base.sample(-w, r(), r.pair(), mode);
            if (!usable(bs)) break;
            beta *= bs->weight;
            w = bs->wi;
            if (!topSpecular) {
                const RGB fExit = top.f(-w, wi, mode);
                if (!fExit.isBlack()) {
                    const float wt =
                        baseSpecular ? 1.0f
                                     : powerHeuristic(bs->pdf, top.pdf(wi, -w, adjoint(mode),
                                                                       LobeFlags::Transmission));
                    sum += beta * fExit * (slab.transmittance(slab.thickness, bs->wi) * wt);
                }
            }
        }
    }
    return sum / static_cast<float>(slab.nSamples);
}

template <class Base>
float LayeredLobe<Base>::pdf(Vec3 wo, Vec3 wi, TransportMode mode) const {
    if (wo.z <= 0 || wi.z <= 0) return 0.0f;
    WalkRng r(kSaltPdf, wi, wo);
    const bool baseSpecular = isSpecular(base.flags());
    float sum = 0;
    for (int s = 0; s < slab.nSamples; ++s) {
        // TRT: into the slab from both directions, joined at the base.
        const std::optional<LobeSample> wos =
            top.sample(wo, r(), r.pair(), mode, LobeFlags::Transmission);
        const std::optional<LobeSample> wis =
            top.sample(wi, r(), r.pair(), adjoint(mode), LobeFlags::Transmission);
        if (!usable(wos) || !usable(wis)) continue;
        if (top.smooth()) {
            sum += base.pdf(-wos->wi, -wis->wi, mode);
            continue;
        }
        const std::optional<LobeSample> rs = base.sample(-wos->wi, r(), r.pair(), mode);
        if (!usable(rs)) continue;
        if (baseSpecular) {
            sum += top.pdf(-rs->wi, wi, mode, LobeFlags::All);
            continue;
        }
        // Both rough: the base's density at the joint and the coat's density of leaving along
        // ω_i after the base's sample, by the power heuristic.
        const float rPdf = base.pdf(-wos->wi, -wis->wi, mode);
        sum += powerHeuristic(wis->pdf, rPdf) * rPdf;
        const float tPdf = top.pdf(-rs->wi, wi, mode, LobeFlags::All);
        sum += powerHeuristic(rs->pdf, tPdf) * tPdf;
    }
    // pbrt-v4: Lerp(0.1, 1/4π, estimate) = 0.9 / 4π + 0.1 × estimate.
    return 0.9f / (4 * kPi) + 0.1f * sum / static_cast<float>(slab.nSamples);
}

template <class Base>
std::optional<LobeSample> LayeredLobe<Base>::sample(Vec3 wo, float uc, Vec2 u,
                                                    TransportMode mode) const {
    if (wo.z <= 0) return std::nullopt;
    const CoatSlab slab = clamped(this->slab);
    std::optional<LobeSample> bs = top.sample(wo, uc, u, mode, LobeFlags::Transmission);
    if (!usable(bs)) return std::nullopt;
    bool specularPath = isSpecular(bs->flags);
    RGB beta = bs->weight;
    Vec3 w = bs->wi;
    float z = slab.thickness;
    WalkRng r(kSaltF ^ kSaltPdf, wo, Vec3(uc, u.x, u.y));
    const HenyeyGreenstein phase(slab.g);
    for (int depth = 0; depth < slab.maxDepth; ++depth) {
        if (depth > 3 && beta.maxComponent() < 0.25f) {  // Russian roulette
            const float q = std::max(0.0f, 1 - beta.maxComponent());
            if (r() < q) return std::nullopt;
            beta = beta / (1 - q);
        }
        if (w.z == 0) return std::nullopt;
        if (slab.scatters()) {
            const float dz = -std::log1p(-r()) * std::abs(w.z);
            const float zp = w.z > 0 ? z + dz : z - dz;
            if (zp == z) return std::nullopt;
            if (0 < zp && zp < slab.thickness) {
                const Vec2 v = r.pair();
                const PhaseSample ps = phase.sample(-w, v.x, v.y);
                if (!(ps.pdf > 0) || ps.wi.z == 0) return std::nullopt;
                beta *= slab.albedo;
                specularPath = false;
                w = ps.wi;
                z = zp;
                continue;
            }
            z = std::clamp(zp, 0.0f, slab.thickness);
        } else {
            z = z == slab.thickness ? 0.0f : slab.thickness;
            beta *= slab.transmittance(slab.thickness, w);
        }
        const float uc2 = r();
        const Vec2 u2 = r.pair();
        bs =
            z == 0 ? base.sample(-w, uc2, u2, mode) : top.sample(-w, uc2, u2, mode, LobeFlags::All);
        if (!usable(bs)) return std::nullopt;
        beta *= bs->weight;
        specularPath = specularPath && isSpecular(bs->flags);
        w = bs->wi;
        if (z != 0 && w.z > 0) {                    // through the coat: out
            if (specularPath) return std::nullopt;  // CoatedMirrorLobe's
            const float p = pdf(wo, w, mode);
            return LobeSample{w, beta, beta * (p / w.z), p, flags()};
        }
    }
    return std::nullopt;
}

template <class Base>
RGB LayeredLobe<Base>::albedo(Vec3 wo, TransportMode) const {
    if (wo.z <= 0) return RGB(0.0f);
    const CoatAlbedo in = coatAlbedo(top, wo.z, false);
    const float muT = refractedCosine(wo.z, top.eta);
    const int bounces = slab.maxDepth / 2;
    if constexpr (std::is_same_v<Base, LambertianLobe>) {
        // a = B R E Σ_k (R C)^k: light reaching the base, B = T(θ_o) t(θ_t), leaves it
        // cosine-distributed whatever its direction; of that, E leaves through the coat and C
        // comes back to the base, E = ∫ 2μ t(μ) T_in(μ) dμ, C = ∫ 2μ t(μ)² R_in(μ) dμ
        // (midpoint rule in μ², 4 cells each side of the critical angle).
        // cos²θ_c of total internal reflection from inside (sin θ_c = 1 / η).
        const float split = std::clamp(1 - 1 / (top.eta * top.eta), 0.0f, 1.0f);
        RGB leaves, returns;
        constexpr int kCells = 4;
        for (int side = 0; side < 2; ++side) {
            const float lo = side == 0 ? 0.0f : split, hi = side == 0 ? split : 1.0f;
            for (int i = 0; i < kCells; ++i) {
                const float s = lo + (hi - lo) * (static_cast<float>(i) + 0.5f) / kCells;
                const float mu = std::sqrt(s);
                const CoatAlbedo up = coatAlbedo(top, mu, true);
                const RGB t = crossing(slab, mu);
                const float weight = (hi - lo) / kCells;
                leaves += t * (up.transmitted * weight);
                returns += t * t * (up.reflected * weight);
            }
        }
        const RGB r = base.albedoValue;
        return crossing(slab, muT) * r * leaves * geometricSum(r * returns, bounces) *
               in.transmitted;
    } else {
        // A conductor keeps the light near the refracted direction: every crossing at θ_t.
        const Vec3 wt{std::sqrt(std::max(0.0f, 1 - muT * muT)), 0.0f, muT};
        const RGB r = base.albedo(wt, TransportMode::Importance);
        const CoatAlbedo up = coatAlbedo(top, muT, true);
        const RGB t2 = crossing(slab, muT) * crossing(slab, muT);
        RGB a = r * t2 * geometricSum(r * t2 * up.reflected, bounces) *
                (in.transmitted * up.transmitted);
        if (top.smooth() && isSpecular(base.flags())) {
            // Less what leaves unscattered: CoatedMirrorLobe's.
            CoatSlab clear = slab;
            clear.albedo = RGB(0.0f);
            a = a - mirrorChain(wo.z, top.eta, r, crossing(clear, muT), slab.maxDepth);
            for (int c = 0; c < 3; ++c) a[c] = std::max(a[c], 0.0f);
        }
        return a;
    }
}

template struct LayeredLobe<LambertianLobe>;
template struct LayeredLobe<ConductorLobe>;

// ---- CoatedMirrorLobe ----

RGB CoatedMirrorLobe::albedo(Vec3 wo, TransportMode) const {
    if (wo.z <= 0) return RGB(0.0f);
    const float muT = refractedCosine(wo.z, eta);
    const RGB r = fresnelConductor(muT, conductorEta, conductorK);
    CoatSlab clear = slab;
    clear.albedo = RGB(0.0f);  // the unscattered fraction
    return mirrorChain(wo.z, eta, r, crossing(clear, muT), slab.maxDepth);
}

std::optional<LobeSample> CoatedMirrorLobe::sample(Vec3 wo, float, Vec2, TransportMode mode) const {
    if (wo.z <= 0) return std::nullopt;
    return LobeSample{mirrorLocal(wo), albedo(wo, mode), RGB(0.0f), 1.0f, flags()};
}

SpecularBranches CoatedMirrorLobe::branches(Vec3 wo, TransportMode mode) const {
    if (wo.z <= 0) return {};
    return {{{mirrorLocal(wo), albedo(wo, mode), flags()}}, 1};
}

}  // namespace pm
