#include "material/bsdf.h"

#include <algorithm>
#include <cmath>

namespace pm {

RGB Bsdf::albedo(LobeFlags filter) const {
    RGB a;
    for (int i = 0; i < count_; ++i)
        if (matches(entry(i).flags, filter)) a += entry(i).albedo;
    return a;
}

const LambertianLobe* Bsdf::soleLambertian(LobeFlags filter) const {
    const LambertianLobe* found = nullptr;
    for (int i = 0; i < count_; ++i) {
        if (isSpecular(entry(i).flags) || !matches(entry(i).flags, filter)) continue;
        const auto* l = std::get_if<LambertianLobe>(&entry(i).lobe);
        if (!l || l->transmission || found) return nullptr;
        found = l;
    }
    return found;
}

RGB Bsdf::f(Vec3 wi, LobeFlags filter) const {
    const Vec3 wiLocal = frame_.toLocal(wi);
    RGB sum;
    for (int i = 0; i < count_; ++i) {
        const Entry& e = entry(i);
        if (isSpecular(e.flags) || !matches(e.flags, filter) || !sideAllowed(e.flags, wi)) continue;
        sum += std::visit([&](const auto& l) { return l.f(woLocal_, wiLocal, mode_); }, e.lobe);
    }
    return sum;
}

float Bsdf::selectionTotal(LobeFlags filter) const {
    float total = 0;
    for (int i = 0; i < count_; ++i)
        if (matches(entry(i).flags, filter)) total += entry(i).albedo.average();
    return total;
}

float Bsdf::pdf(Vec3 wi, LobeFlags filter) const {
    const float total = selectionTotal(filter);
    if (!(total > 0)) return 0.0f;
    const Vec3 wiLocal = frame_.toLocal(wi);
    float p = 0;
    for (int i = 0; i < count_; ++i) {
        const Entry& e = entry(i);
        if (isSpecular(e.flags) || !matches(e.flags, filter)) continue;
        p += e.albedo.average() / total *
             std::visit([&](const auto& l) { return l.pdf(woLocal_, wiLocal, mode_); }, e.lobe);
    }
    return p;
}

// sampleLobe, sample and scatter return one named object on every path, so that it is built
// in the caller's slot (NRVO): a copy out of a stack temporary whose fields were just written
// one by one stalls store-to-load forwarding at every sample (docs/performance.md).
std::optional<LobeSample> Bsdf::sampleLobe(int i, float uc, Vec2 u) const {
    const Entry& e = entry(i);
    std::optional<LobeSample> s =
        std::visit([&](const auto& l) { return l.sample(woLocal_, uc, u, mode_); }, e.lobe);
    if (s) {
        s->wi = frame_.toWorld(s->wi);
        if (!sideAllowed(s->flags, s->wi)) s.reset();
    }
    return s;
}

std::optional<LobeSample> Bsdf::sample(LobeFlags filter, float uLobe, float uc, Vec2 u) const {
    std::optional<LobeSample> s;
    const float total = selectionTotal(filter);
    if (!(total > 0)) return s;
    // The lobe whose share of the total uLobe falls in (the last one with a share, should
    // rounding carry uLobe past the end).
    const float target = uLobe * total;
    int chosen = -1, nonDelta = 0;
    bool found = false;
    float below = 0;
    for (int i = 0; i < count_; ++i) {
        const Entry& e = entry(i);
        if (!matches(e.flags, filter)) continue;
        nonDelta += !isSpecular(e.flags);
        const float a = e.albedo.average();
        if (!found && a > 0) {
            chosen = i;
            found = below + a > target;
        }
        below += a;
    }
    const float prob = entry(chosen).albedo.average() / total;
    s = sampleLobe(chosen, uc, u);
    if (!s) return s;
    if (isSpecular(s->flags) || nonDelta == 1) {
        // The lobe alone could have produced wi: its own weight over its choice.
        s->weight = s->weight / prob;
        s->pdf *= prob;
    } else if (estimatedPdf_) {
        // f |cos| / pdf of the mixture would be biased by a pdf that is not a density.
        s->weight = s->weight / prob;
        s->pdf = pdf(s->wi, filter);
        s->f = f(s->wi, filter);
    } else {
        // A mixture of non-delta lobes: any of them could have produced wi (one-sample MIS).
        s->f = f(s->wi, filter);
        s->pdf = pdf(s->wi, filter);
        const float cosTheta = std::abs(dot(s->wi, frame_.n));
        s->weight = s->pdf > 0 ? s->f * (cosTheta / s->pdf) : RGB(0.0f);
    }
    return s;
}

int Bsdf::specularBranches(BranchList& out) const {
    int n = 0;
    for (int i = 0; i < count_; ++i) {
        const Entry& e = entry(i);
        if (!isSpecular(e.flags)) continue;
        const SpecularBranches b = std::visit(
            [&](const auto& l) -> SpecularBranches {
                if constexpr (requires { l.branches(woLocal_, mode_); })
                    return l.branches(woLocal_, mode_);
                else
                    return {};
            },
            e.lobe);
        for (int k = 0; k < b.count; ++k) {
            SpecularBranch br = b.branch[k];
            br.wi = frame_.toWorld(br.wi);
            if (!br.weight.isBlack() && sideAllowed(br.flags, br.wi)) out[size_t(n++)] = br;
        }
    }
    return n;
}

std::optional<LobeSample> Bsdf::scatter(float xi, Vec2 u, RGB& power) const {
    std::optional<LobeSample> s;
    const RGB& sum = albedoSum_;
    const float channelSums = sum.sum();
    const float pr = std::min(1.0f, sum.maxComponent());  // seed: P_r
    if (!(pr > 0) || !(channelSums > 0)) return s;
    float below = 0;
    for (int i = 0; i < count_; ++i) {
        const Entry& e = entry(i);
        const float pj = e.albedo.sum() / channelSums * pr;  // seed: P_d, P_s, P_t
        if (!(xi < below + pj)) {
            below += pj;
            continue;
        }
        // ξ rescaled within the lobe's share is uniform again: it picks reflection or
        // refraction of a dielectric.
        const float uc = std::min((xi - below) / pj, 1.0f - 0x1p-24f);
        s = sampleLobe(i, uc, u);
        // a_j / P_j · w / a_j = w / P_j per channel: for w = a_j the seed's factor exactly.
        if (s) power *= s->weight / pj;
        return s;
    }
    return s;  // ξ >= P_r: absorbed
}

}  // namespace pm
