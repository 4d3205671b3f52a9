// The BSDF at one surface point seen from one direction: a shading frame and a short list of
// lobes, each with eval, sample, pdf and its albedo toward wo (design.md: "one question per
// hit"). The photon tracer's Russian roulette reads the lobes' albedos; the camera pass, final
// gathering, SPPM, the path tracer and the light tracer ask the same value, so none can
// disagree about a surface.
#pragma once

#include <array>
#include <optional>
#include <type_traits>
#include <variant>

#include "core/frame.h"
#include "core/vec2.h"
#include "material/conductor.h"
#include "material/dielectric.h"
#include "material/lambertian.h"
#include "material/layered.h"
#include "material/lobe.h"
#include "material/phong.h"
#include "material/specular.h"
#include "material/thin_dielectric.h"

namespace pm {

using Lobe = std::variant<LambertianLobe, MirrorLobe, SmoothDielectricLobe, PhongLobe,
                          ConductorLobe, DielectricLobe, ThinDielectricLobe, CoatedDiffuseLobe,
                          CoatedConductorLobe, CoatedMirrorLobe>;

/// True if a lobe (or event) of flags `lobe` is among the kinds (diffuse, glossy, specular)
/// that `filter` names.
constexpr bool matches(LobeFlags lobe, LobeFlags filter) {
    return any(lobe, filter & (LobeFlags::Diffuse | LobeFlags::Glossy | LobeFlags::Specular));
}

class Bsdf {
  public:
    static constexpr int kMaxLobes = 4;
    /// Room for every branch of the delta lobes (at most 2 per lobe).
    using BranchList = std::array<SpecularBranch, static_cast<std::size_t>(2 * kMaxLobes)>;

    Bsdf() = default;
    /// `shading`: the frame of the shading normal; `ng`: the unit geometric normal on the side
    /// of wo; `wo`: unit direction toward the viewer (camera paths) or toward where the photon
    /// came from (photon paths), as `mode` says.
    Bsdf(const Frame& shading, Vec3 ng, Vec3 wo, TransportMode mode)
        : frame_(shading), ng_(ng), woLocal_(shading.toLocal(wo)), mode_(mode) {}

    /// Adds a lobe (at most kMaxLobes) and its albedo toward wo. Black lobes are dropped.
    /// (A template on the lobe's type: no dispatch for what is known where the lobe is made.)
    template <class L>
    void add(const L& lobe) {
        if (count_ == kMaxLobes) return;
        const RGB albedo = lobe.albedo(woLocal_, mode_);
        if (albedo.isBlack()) return;
        Entry& e = slots_.entry[count_++];
        e.lobe = lobe;
        e.flags = lobe.flags();
        e.albedo = albedo;
        flags_ = flags_ | e.flags;
        albedoSum_ += albedo;
        nonDeltaTransmission_ =
            nonDeltaTransmission_ || (!isSpecular(e.flags) && isTransmission(e.flags));
        if constexpr (requires { L::kEstimatedPdf; }) estimatedPdf_ = true;
    }

    int size() const { return count_; }
    /// The union of the lobes' flags.
    LobeFlags flags() const { return flags_; }
    bool has(LobeFlags kinds) const { return matches(flags_, kinds); }
    /// A lobe's f and pdf are estimates by random walks (layered): costly to evaluate.
    bool estimated() const { return estimatedPdf_; }
    /// A non-delta lobe transmits: light from behind reaches wo diffusely or glossily, so
    /// photons from both sides count in a radiance estimate.
    bool transmitsNonDelta() const { return nonDeltaTransmission_; }
    /// Σ of the albedos toward wo of the lobes of the kinds in `filter`.
    RGB albedo(LobeFlags filter = LobeFlags::All) const;
    /// The non-delta lobe of the kinds in `filter` when it is the only one and Lambertian
    /// reflection, else nullptr: where irradiance alone decides the reflected radiance
    /// (precomputed irradiance, guided gathering).
    const LambertianLobe* soleLambertian(LobeFlags filter = LobeFlags::NonDelta) const;

    /// f(wo, wi) of the non-delta lobes in `filter` (world wi, unit). Reflection lobes answer
    /// only for wi on wo's side of the geometric normal, transmission lobes only for the other
    /// side: a shading normal never lets light leak through a surface.
    RGB f(Vec3 wi, LobeFlags filter = LobeFlags::NonDelta) const;
    /// The solid-angle density with which sample(filter, ...) returns wi (its non-delta part).
    float pdf(Vec3 wi, LobeFlags filter = LobeFlags::NonDelta) const;
    /// One direction from the lobes in `filter`, the lobe chosen by uLobe in proportion to its
    /// mean albedo. A non-delta sample's weight is the mixture's f |cos θ| / pdf (one-sample
    /// MIS), or with a lobe whose pdf is an estimate (layered) the lobe's own weight over its
    /// choice, which is unbiased for any pdf (the pdf is then the mixture's, for MIS alone); a
    /// delta one's is the event's weight over its probability. World wi; nullopt if nothing is
    /// sampled or the direction falls on the wrong side of the geometric normal.
    std::optional<LobeSample> sample(LobeFlags filter, float uLobe, float uc, Vec2 u) const;
    /// Every branch of the delta lobes, world wi, weights not divided by any probability.
    /// Returns their number (at most 2 per lobe).
    int specularBranches(BranchList& out) const;

    /// A photon's scattering by the seed's Russian roulette, extended to every lobe:
    /// P_r = max_c Σ_j a_jc over the lobes' albedos a_j toward wo; lobe j is chosen with
    /// P_j = P_r Σ_c a_jc / Σ_jc a_jc by ξ; the survivor's power is scaled per channel by
    /// a_j / P_j (the seed's P_refl = P_inc · s / P_s), and by w / a_j for the sampled weight w
    /// of a lobe whose albedo depends on the direction sampled (w = a_j for Lambertian and
    /// delta lobes, so exactly the seed's factor there). nullopt: absorbed.
    std::optional<LobeSample> scatter(float xi, Vec2 u, RGB& power) const;

    Vec3 toLocal(Vec3 w) const { return frame_.toLocal(w); }
    Vec3 toWorld(Vec3 w) const { return frame_.toWorld(w); }

  private:
    struct Entry {
        Lobe lobe;
        LobeFlags flags;
        RGB albedo;  ///< toward wo, in mode_
    };
    /// Whether wi (world) on its side of the geometric normal is an event `lobeFlags` can have.
    /// (Inline: a Vec3 passed to a call goes through the stack, a stall at every sample.)
    bool sideAllowed(LobeFlags lobeFlags, Vec3 wi) const {
        // ng is on wo's side: wi on the same side is reflection, on the other transmission.
        const float side = dot(wi, ng_);
        return side > 0 ? any(lobeFlags, LobeFlags::Reflection)
                        : side < 0 && any(lobeFlags, LobeFlags::Transmission);
    }
    /// Mean albedo of the lobes in `filter`: the normaliser of their selection probabilities.
    float selectionTotal(LobeFlags filter) const;
    /// Samples lobe i and turns the sample into world space with the geometric check.
    std::optional<LobeSample> sampleLobe(int i, float uc, Vec2 u) const;

    Frame frame_{Vec3(0, 0, 1)};
    Vec3 ng_{0, 0, 1};
    Vec3 woLocal_{0, 0, 1};
    TransportMode mode_ = TransportMode::Radiance;
    /// The lobes, left uninitialised beyond count_: a BSDF is built at every hit, and a photon
    /// path's hits meet one or two lobes. (Entry is trivially copyable and destructible.)
    union Slots {
        // Not = default: that would be deleted, Entry's members having default constructors.
        Slots() {}  // NOLINT(modernize-use-equals-default)
        Entry entry[kMaxLobes];
    } slots_;
    RGB albedoSum_;  ///< Σ of the lobes' albedos
    int count_ = 0;
    LobeFlags flags_ = LobeFlags::None;
    bool nonDeltaTransmission_ = false;
    bool estimatedPdf_ = false;  ///< a lobe's pdf is an estimate, not its sampler's density
    const Entry& entry(int i) const { return slots_.entry[i]; }
};

static_assert(std::is_trivially_copyable_v<Lobe> && std::is_trivially_destructible_v<Lobe>,
              "Bsdf keeps its lobes in raw slots");

}  // namespace pm
