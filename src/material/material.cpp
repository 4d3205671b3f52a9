#include "material/material.h"

#include <algorithm>
#include <bit>

#include "core/rng.h"
#include "material/fresnel.h"
#include "material/microfacet.h"

namespace pm {
namespace {

/// The distribution of a roughness at a hit (pbrt-v4: u along ∂p/∂u is α_x).
TrowbridgeReitz distributionOf(const Roughness& r, const TextureContext& ctx,
                               const TextureSet& textures) {
    float u = textures.evaluate(r.u, ctx), v = textures.evaluate(r.v, ctx);
    if (r.remap) {
        u = TrowbridgeReitz::roughnessToAlpha(u);
        v = TrowbridgeReitz::roughnessToAlpha(v);
    }
    return {u, v};
}

/// Whether some hit may see the roughness effectively smooth: a texture may be anywhere.
bool maybeSmooth(const Roughness& r) {
    if (r.u.texture >= 0 || r.v.texture >= 0) return true;
    const float u = r.remap ? TrowbridgeReitz::roughnessToAlpha(r.u.value) : r.u.value;
    const float v = r.remap ? TrowbridgeReitz::roughnessToAlpha(r.v.value) : r.v.value;
    return TrowbridgeReitz(u, v).effectivelySmooth();
}

RGB clamp01(RGB c) {
    return {std::clamp(c.r, 0.0f, 1.0f), std::clamp(c.g, 0.0f, 1.0f), std::clamp(c.b, 0.0f, 1.0f)};
}

/// The conductor's complex index at a hit: η and k, or η = 1 and the k reflecting
/// `reflectance` at normal incidence (pbrt-v4).
void conductorIndex(const ConductorModel& m, const TextureContext& ctx, const TextureSet& textures,
                    RGB& eta, RGB& k) {
    if (m.reflectance) {
        const RGB r = textures.evaluate(*m.reflectance, ctx);
        eta = RGB(1.0f);
        k = {conductorKFromReflectance(r.r), conductorKFromReflectance(r.g),
             conductorKFromReflectance(r.b)};
    } else {
        eta = textures.evaluate(m.eta, ctx);
        k = textures.evaluate(m.k, ctx);
    }
}

/// A coated material's coat and slab at a hit, and the coat's reflection lobe (layered.h).
struct Coat {
    CoatInterface top;
    CoatSlab slab;
};
Coat addCoat(Bsdf& bsdf, const CoatModel& c, const TextureContext& ctx,
             const TextureSet& textures) {
    const Coat coat{
        {distributionOf(c.roughness, ctx, textures), c.eta},
        {std::max(textures.evaluate(c.thickness, ctx), 0.0f),
         clamp01(textures.evaluate(c.albedo, ctx)),
         std::clamp(textures.evaluate(c.g, ctx), -0.99f, 0.99f), c.maxDepth, c.nSamples}};
    if (coat.top.smooth())
        bsdf.add(SmoothDielectricLobe{RGB(1.0f), c.eta, LobeFlags::Reflection});
    else
        bsdf.add(DielectricLobe{coat.top.distribution, c.eta, RGB(1.0f), LobeFlags::Reflection});
    return coat;
}

/// A uniform number in [0, 1) from the bits of (p, wo) and the mix's index: the same hit seen
/// the same way picks the same component in every pass and integrator.
float hashUniform(Vec3 p, Vec3 wo, int mix) {
    uint64_t h = static_cast<uint64_t>(mix);
    for (float v : {p.x, p.y, p.z, wo.x, wo.y, wo.z}) h = streamId(h, std::bit_cast<uint32_t>(v));
    return static_cast<float>(h >> 40) * 0x1p-24f;
}

}  // namespace

bool Material::mayBeSpecular(const std::vector<Material>& all) const {
    struct Visitor {
        const std::vector<Material>& all;
        bool operator()(const JensenModel& m) const {
            return !m.specular.isConstant() || !m.specular.value.isBlack() ||
                   !m.transmission.isConstant() || !m.transmission.value.isBlack();
        }
        bool operator()(const ConductorModel& m) const { return maybeSmooth(m.roughness); }
        bool operator()(const DielectricModel& m) const {
            return m.eta == 1 || maybeSmooth(m.roughness);
        }
        bool operator()(const ThinDielectricModel&) const { return true; }
        bool operator()(const DiffuseTransmissionModel&) const { return false; }
        bool operator()(const CoatedDiffuseModel& m) const { return maybeSmooth(m.coat.roughness); }
        bool operator()(const CoatedConductorModel& m) const {
            return maybeSmooth(m.coat.roughness);
        }
        bool operator()(const MixModel& m) const {
            for (int i : m.materials)
                if (all[static_cast<size_t>(i)].mayBeSpecular(all)) return true;
            return false;
        }
    };
    return std::visit(Visitor{all}, model);
}

float Material::storingAlbedoBound(const std::vector<Material>& all) const {
    struct Visitor {
        const std::vector<Material>& all;
        static float bound(const RGBParam& p, float scale) {
            return p.texture >= 0 ? 1.0f : std::min(1.0f, p.value.maxComponent() * scale);
        }
        float operator()(const JensenModel& m) const {
            // A textured coefficient may reach 1 somewhere.
            auto most = [](const RGBParam& p, int c) { return p.isConstant() ? p.value[c] : 1.0f; };
            float a = 0;
            for (int c = 0; c < 3; ++c) a = std::max(a, most(m.diffuse, c) + most(m.glossy, c));
            return a;
        }
        float operator()(const ConductorModel& m) const {
            return maybeSmooth(m.roughness) ? 0.0f : 1.0f;
        }
        float operator()(const DielectricModel& m) const {
            return maybeSmooth(m.roughness) || m.eta == 1 ? 0.0f : m.tint.maxComponent();
        }
        float operator()(const ThinDielectricModel&) const { return 0.0f; }
        float operator()(const DiffuseTransmissionModel& m) const {
            return std::min(1.0f, bound(m.reflectance, m.scale) + bound(m.transmittance, m.scale));
        }
        // The base's reflectance and a rough coat's reflection (F0 = 0.04 at η = 1.5, more at
        // grazing angles: 0.1 as a typical figure).
        float operator()(const CoatedDiffuseModel& m) const {
            return std::min(1.0f, bound(m.reflectance, 1) + 0.1f);
        }
        float operator()(const CoatedConductorModel&) const { return 1.0f; }
        float operator()(const MixModel& m) const {
            float a = 0;
            for (int i : m.materials)
                a = std::max(a, all[static_cast<size_t>(i)].storingAlbedoBound(all));
            return a;
        }
    };
    return std::visit(Visitor{all}, model);
}

bool Material::anisotropic() const {
    if (const auto* c = std::get_if<ConductorModel>(&model)) return !c->roughness.isotropic();
    if (const auto* d = std::get_if<DielectricModel>(&model)) return !d->roughness.isotropic();
    if (const auto* c = std::get_if<CoatedDiffuseModel>(&model))
        return !c->coat.roughness.isotropic();
    if (const auto* c = std::get_if<CoatedConductorModel>(&model))
        return !c->coat.roughness.isotropic() || !c->conductor.roughness.isotropic();
    return false;
}

void Material::addLobes(Bsdf& bsdf, bool front, const TextureContext& ctx,
                        const TextureSet& textures) const {
    struct Visitor {
        Bsdf& bsdf;
        bool front;
        const TextureContext& ctx;
        const TextureSet& textures;
        void operator()(const JensenModel& m) const {
            RGB d = m.diffuse.value, s = m.specular.value, t = m.transmission.value,
                g = m.glossy.value;
            float n = m.exponent.value;
            if (!textures.empty()) {
                // Textured coefficients are reflectances (clamped to [0, 1], as pbrt-v4's
                // albedo spectra), and together they must not reflect more than arrives: where
                // a texel makes d + s + t + g exceed 1 in a channel, all four are scaled down.
                d = clamp01(textures.evaluate(m.diffuse, ctx));
                s = clamp01(textures.evaluate(m.specular, ctx));
                t = clamp01(textures.evaluate(m.transmission, ctx));
                g = clamp01(textures.evaluate(m.glossy, ctx));
                n = std::max(textures.evaluate(m.exponent, ctx), 1e-3f);
                const float most = (d + s + t + g).maxComponent();
                if (most > 1) {
                    const float k = 1 / most;
                    d *= k;
                    s *= k;
                    t *= k;
                    g *= k;
                }
            }
            // Only the lobes it has: a black one would cost its albedo for nothing (Fresnel's).
            if (!d.isBlack()) bsdf.add(LambertianLobe{d});
            if (!s.isBlack()) bsdf.add(MirrorLobe{s});
            if (!t.isBlack()) bsdf.add(SmoothDielectricLobe{t, front ? m.ior : 1.0f / m.ior});
            if (!g.isBlack()) bsdf.add(PhongLobe{g, n});
        }
        void operator()(const ConductorModel& m) const {
            RGB eta, k;
            conductorIndex(m, ctx, textures, eta, k);
            bsdf.add(ConductorLobe{distributionOf(m.roughness, ctx, textures), eta, k});
        }
        // Coated materials are two-sided (pbrt-v4's twoSided = true): `front` does not matter.
        void operator()(const CoatedDiffuseModel& m) const {
            const Coat c = addCoat(bsdf, m.coat, ctx, textures);
            bsdf.add(CoatedDiffuseLobe{
                c.top, LambertianLobe{clamp01(textures.evaluate(m.reflectance, ctx))}, c.slab});
        }
        void operator()(const CoatedConductorModel& m) const {
            const Coat c = addCoat(bsdf, m.coat, ctx, textures);
            RGB eta, k;
            conductorIndex(m.conductor, ctx, textures, eta, k);
            // pbrt-v4: the conductor lies in the coat, its index relative to the coat's.
            const ConductorLobe base{distributionOf(m.conductor.roughness, ctx, textures),
                                     eta / m.coat.eta, k / m.coat.eta};
            const bool mirror = c.top.smooth() && base.distribution.effectivelySmooth();
            if (mirror) bsdf.add(CoatedMirrorLobe{m.coat.eta, base.eta, base.k, c.slab});
            if (!mirror || c.slab.scatters()) bsdf.add(CoatedConductorLobe{c.top, base, c.slab});
        }
        void operator()(const DielectricModel& m) const {
            const float eta = front ? m.eta : 1.0f / m.eta;
            const TrowbridgeReitz d = distributionOf(m.roughness, ctx, textures);
            if (m.eta == 1 || d.effectivelySmooth())
                bsdf.add(SmoothDielectricLobe{m.tint, eta});
            else
                bsdf.add(DielectricLobe{d, eta, m.tint});
        }
        void operator()(const ThinDielectricModel& m) const { bsdf.add(ThinDielectricLobe{m.eta}); }
        void operator()(const DiffuseTransmissionModel& m) const {
            bsdf.add(LambertianLobe{clamp01(textures.evaluate(m.reflectance, ctx) * m.scale)});
            bsdf.add(
                LambertianLobe{clamp01(textures.evaluate(m.transmittance, ctx) * m.scale), true});
        }
        void operator()(const MixModel&) const {}  // resolved before (resolveMaterial)
    };
    std::visit(Visitor{bsdf, front, ctx, textures}, model);
}

const Material& resolveMaterial(const std::vector<Material>& materials, int index,
                                const TextureContext& ctx, const TextureSet& textures) {
    const Material* m = &materials[static_cast<size_t>(index)];
    while (const MixModel* mix = std::get_if<MixModel>(&m->model)) {
        const float amount = textures.evaluate(mix->amount, ctx);
        int next;
        if (amount <= 0)
            next = mix->materials[0];
        else if (amount >= 1)
            next = mix->materials[1];
        else
            next =
                hashUniform(ctx.p, ctx.wo, index) < amount ? mix->materials[1] : mix->materials[0];
        index = next;
        m = &materials[static_cast<size_t>(index)];
    }
    return *m;
}

}  // namespace pm
