// What a scene file says about a surface, and the BSDF it makes at a hit (src/material/bsdf.h).
// One of these models:
// - Jensen's material, the JSON default: RGB coefficients for diffuse (Lambertian) reflection d,
//   perfect specular reflection s, smooth dielectric transmission t with index of refraction
//   `ior`, and glossy reflection g (normalised modified Phong with an exponent); each
//   coefficient and the exponent may be a texture (texture/texture.h);
// - pbrt-v4's conductor, dielectric, thindielectric, diffusetransmission, coateddiffuse,
//   coatedconductor and mix, with pbrt's parameters and defaults (its materials.cpp GetBxDF),
//   texturable where pbrt's are.
// Any of them may bump its shading normal (a displacement texture or a normal map).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/rgb.h"
#include "material/bsdf.h"
#include "texture/texture.h"

namespace pm {

struct JensenModel {
    RGBParam diffuse;           ///< d: Lambertian albedo per channel
    RGBParam specular;          ///< s: mirror reflectance per channel
    RGBParam transmission;      ///< t: transmittance of the smooth dielectric per channel
    float ior = 1.0f;           ///< index of refraction inside the surface (for t)
    RGBParam glossy;            ///< g: glossy reflectance scale per channel
    FloatParam exponent{1.0f};  ///< n: the Phong exponent of the glossy lobe (> 0)
};

/// Microfacet roughness along the surface's u and v (pbrt's uroughness, vroughness), mapped to
/// α by √r when `remap` (pbrt's remaproughness).
struct Roughness {
    FloatParam u, v;
    bool remap = true;

    /// The same roughness along u and v at every hit (one constant, or one texture).
    bool isotropic() const {
        return u.texture == v.texture && (u.texture >= 0 || u.value == v.value);
    }
};

/// pbrt-v4's "conductor": complex index η + i k per channel, or (when `reflectance` is set) the
/// conductor of η = 1 reflecting it at normal incidence.
struct ConductorModel {
    RGBParam eta;
    RGBParam k;
    std::optional<RGBParam> reflectance;
    Roughness roughness;
};

/// pbrt-v4's "dielectric": index `eta` inside (relative to the side the geometric normal points
/// to); smooth (delta) when effectively smooth or eta = 1. `tint` scales both events (1 in
/// pbrt-v4; pbrt-v3's glass has Kr = Kt).
struct DielectricModel {
    float eta = 1.5f;
    Roughness roughness;
    RGB tint{1.0f};
};

/// pbrt-v4's "thindielectric".
struct ThinDielectricModel {
    float eta = 1.5f;
};

/// pbrt-v4's "diffusetransmission": Lambertian reflection and transmission, each × scale and
/// clamped to [0, 1].
struct DiffuseTransmissionModel {
    RGBParam reflectance{RGB(0.25f)};
    RGBParam transmittance{RGB(0.25f)};
    float scale = 1.0f;
};

/// The coat of pbrt-v4's coateddiffuse and coatedconductor (layered.h): a dielectric of index
/// `eta` and `roughness` over a slab of `thickness`, scattering `albedo` and HG `g`, estimated
/// by walks of at most `maxDepth` events, `nSamples` per estimate.
struct CoatModel {
    float eta = 1.5f;
    Roughness roughness;
    FloatParam thickness{0.01f};
    RGBParam albedo{RGB(0.0f)};
    FloatParam g{0.0f};
    int maxDepth = 10;
    int nSamples = 1;
};

/// pbrt-v4's "coateddiffuse": the coat over a Lambertian base of `reflectance`.
struct CoatedDiffuseModel {
    CoatModel coat;
    RGBParam reflectance{RGB(0.5f)};
};

/// pbrt-v4's "coatedconductor": the coat (`interface.*`) over a conductor (`conductor.*`, or
/// `reflectance`), whose η and k are taken relative to the coat's index.
struct CoatedConductorModel {
    CoatModel coat;
    ConductorModel conductor;
};

/// pbrt-v4's "mix": at each hit materials[1] with probability `amount`, else materials[0]
/// (indices into the scene's materials), decided by a hash of the point and direction.
struct MixModel {
    std::array<int, 2> materials{-1, -1};
    FloatParam amount{0.5f};
};

using MaterialModel =
    std::variant<JensenModel, ConductorModel, DielectricModel, ThinDielectricModel,
                 DiffuseTransmissionModel, MixModel, CoatedDiffuseModel, CoatedConductorModel>;

struct Material {
    std::string name;
    MaterialModel model;

    /// Bump mapping: a float texture of the displacement along the normal, in scene units
    /// (pbrt-v4's `displacement`); a constant displaces nothing.
    FloatParam displacement{0.0f};
    /// A tangent-space normal map: TextureSet::image index, or -1 (pbrt-v4's `normalmap`).
    int normalMap = -1;

    /// Jensen's coefficients, or nullptr for another model.
    const JensenModel* jensen() const { return std::get_if<JensenModel>(&model); }
    JensenModel* jensen() { return std::get_if<JensenModel>(&model); }

    /// A delta lobe may appear at some hit: the surface can make caustics (the caustic pass's
    /// projection maps aim at it). `all`: the scene's materials, which a mix names.
    bool mayBeSpecular(const std::vector<Material>& all) const;
    /// The largest albedo per channel of its non-delta lobes (the constant parameters; 1 for a
    /// textured one): what a photon path keeps per stored bounce, for the memory estimate.
    float storingAlbedoBound(const std::vector<Material>& all) const;
    /// Its lobes depend on the azimuth about the normal (anisotropic roughness): the shading
    /// frame must follow the surface's ∂p/∂u. (A mix: resolve it first.)
    bool anisotropic() const;
    /// The shading normal is perturbed at each hit (bump or normal map).
    bool bumped() const { return !displacement.isConstant() || normalMap >= 0; }

    /// Adds the lobes this material has at a hit to `bsdf`, its parameters looked up in
    /// `textures` at `ctx`. `front`: wo is on the side the geometric normal points to, outside
    /// the dielectric. A mix has no lobes of its own: resolve it first (resolveMaterial).
    void addLobes(Bsdf& bsdf, bool front, const TextureContext& ctx,
                  const TextureSet& textures) const;
};

/// The material a hit on materials[index] shows at ctx: itself, or for a mix the component its
/// amount picks (pbrt-v4's MixMaterial::ChooseMaterial: materials[1] when a hash of (p, wo, the
/// mix) in [0, 1) falls below the amount), followed until it is not a mix.
const Material& resolveMaterial(const std::vector<Material>& materials, int index,
                                const TextureContext& ctx, const TextureSet& textures);

}  // namespace pm
