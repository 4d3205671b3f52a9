#include "io/pbrt/materials.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "io/pbrt/image_texture.h"
#include "io/pbrt/spectrum.h"
#include "material/microfacet.h"

namespace pm::pbrt {
namespace {

/// A colour where the approximation needs one value: a texture by its whole-surface value.
RGB colour(const ParameterDictionary& d, const std::string& name, RGB def, const Textures& tex) {
    RGBParam p = colourParam(d, name, def, tex);
    if (p.isConstant()) return p.value;
    d.diagnostics().approximated(d.find(name)->loc, "'" + name +
                                                        "' texture: this material's approximation "
                                                        "takes its value over the whole surface");
    return wholeSurfaceValue(p, *tex.set);
}

/// A float where the approximation needs one value (roughness into a Phong exponent).
float number(const ParameterDictionary& d, const std::string& name, float def,
             const Textures& tex) {
    FloatParam p = floatParam(d, name, def, tex);
    if (p.isConstant()) return p.value;
    d.diagnostics().approximated(d.find(name)->loc, "'" + name +
                                                        "' texture: this material's approximation "
                                                        "takes its value over the whole surface");
    return wholeSurfaceValue(p, *tex.set);
}

/// Index of refraction: a float, a constant spectrum, or a named glass (its index at 550 nm:
/// pbrt-v4 renders the dispersion, which one index per path cannot).
float eta(const ParameterDictionary& d, const std::string& name, float def) {
    const Parameter* p = d.find(name);
    if (p && p->type == "spectrum" && !p->strings.empty()) {
        p->used = true;
        if (std::optional<float> glass = namedGlassIndex(p->strings[0])) {
            d.diagnostics().approximated(p->loc, "named spectrum \"" + p->strings[0] + "\" for '" +
                                                     name + "': its index at 550 nm, " +
                                                     std::to_string(*glass) +
                                                     " (dispersion is not rendered)");
            return *glass;
        }
        d.diagnostics().approximated(p->loc, "unknown spectrum \"" + p->strings[0] + "\" for '" +
                                                 name + "': approximated by an index of 1.5");
        return 1.5f;
    }
    float e = d.getFloatOrSpectrum(name).value_or(def);
    if (!(e > 0)) throw Error(p->loc, "'" + name + "' must be > 0");
    return e;
}

/// pbrt's "roughness" (both), "uroughness", "vroughness" and "remaproughness".
Roughness roughnessOf(const ParameterDictionary& d, const Textures& tex,
                      const std::string& prefix) {
    auto read = [&](const std::string& name, FloatParam def) {
        if (!d.has(name)) return def;
        FloatParam r = floatParam(d, name, def.value, tex);
        if (r.value < 0) throw Error(d.find(name)->loc, "'" + name + "' must be >= 0");
        return r;
    };
    const FloatParam both = read(prefix + "roughness", FloatParam{0});
    Roughness r;
    r.u = read(prefix + "uroughness", both);
    r.v = read(prefix + "vroughness", both);
    r.remap = d.getBool("remaproughness", true);
    return r;
}

/// pbrt-v4's conductor parameters (after `prefix`): `reflectance` (unprefixed in pbrt-v4's
/// coatedconductor), or `eta` and `k` (rgb, constant or named metal spectra; copper by
/// default), and the roughness.
ConductorModel conductorOf(const ParameterDictionary& d, const Textures& tex,
                           const std::string& prefix, const FileLoc& loc) {
    ConductorModel c;
    const std::string eta = prefix + "eta", k = prefix + "k", r = "reflectance";
    if (d.has(r)) {
        if (d.has(eta) || d.has(k))
            throw Error(loc, "conductor: both '" + r + "' and '" + eta + "'/'" + k +
                                 "' given (pbrt-v4 takes one or the other)");
        c.reflectance = colourParam(d, r, RGB(1), tex);
    } else {
        auto spectrum = [&](const std::string& name, const char* copper) {
            if (d.getTexture(name))
                return colourParam(d, name, RGB(1), tex, SpectrumUse::Unbounded);
            const Parameter* p = d.find(name);
            if (p && p->type == "float") return RGBParam{RGB(d.getFloat(name, 1))};
            return RGBParam{
                d.getSpectrum(name, SpectrumUse::Unbounded).value_or(*namedSpectrumRgb(copper))};
        };
        c.eta = spectrum(eta, "metal-Cu-eta");
        c.k = spectrum(k, "metal-Cu-k");
    }
    c.roughness = roughnessOf(d, tex, prefix);
    return c;
}

/// The coat of pbrt-v4's coateddiffuse (`eta`, `roughness`...) or coatedconductor
/// (`interface.eta`, `interface.roughness`...) and its slab.
CoatModel coatOf(const ParameterDictionary& d, const Textures& tex, const std::string& prefix) {
    CoatModel c;
    c.eta = eta(d, prefix + "eta", 1.5f);
    c.roughness = roughnessOf(d, tex, prefix);
    c.thickness = floatParam(d, "thickness", 0.01f, tex);
    if (!(c.thickness.value >= 0))
        throw Error(d.find("thickness")->loc, "'thickness' must be >= 0");
    c.albedo = colourParam(d, "albedo", RGB(0.0f), tex);
    c.g = floatParam(d, "g", 0.0f, tex);
    if (!(c.g.value > -1 && c.g.value < 1)) throw Error(d.find("g")->loc, "'g' must be in (-1, 1)");
    auto count = [&](const char* name, int def) {
        const int n = d.getInt(name, def);
        if (n < 1) throw Error(d.find(name)->loc, "'" + std::string(name) + "' must be >= 1");
        return n;
    };
    c.maxDepth = count("maxdepth", 10);
    c.nSamples = count("nsamples", 1);
    return c;
}

/// The mean microfacet α of pbrt's roughness parameters after `prefix` (a texture by its
/// whole-surface value), the roughness `def` when none is given: for the approximations that
/// need one lobe width.
float meanAlpha(const ParameterDictionary& d, const Textures& tex, const std::string& prefix,
                float def) {
    const Roughness r = roughnessOf(d, tex, prefix);  // checks the values
    float rough = def;
    if (d.has(prefix + "roughness") || d.has(prefix + "uroughness") ||
        d.has(prefix + "vroughness")) {
        const float both = number(d, prefix + "roughness", 0, tex);
        rough = 0.5f * (number(d, prefix + "uroughness", both, tex) +
                        number(d, prefix + "vroughness", both, tex));
    }
    return r.remap ? TrowbridgeReitz::roughnessToAlpha(rough) : rough;
}

/// pbrt-v3's materials that pbrt-v4 kept under other names or that map exactly: matte,
/// mirror, glass (constant Kr = Kt), metal. nullopt for the others.
std::optional<MaterialModel> v3Exact(const std::string& type, const ParameterDictionary& d,
                                     const Textures& tex, const FileLoc& loc) {
    if (type == "matte") {
        // Oren–Nayar's sigma = 0 is Lambertian.
        if (number(d, "sigma", 0, tex) != 0) return std::nullopt;
        JensenModel j;
        j.diffuse = colourParam(d, "Kd", RGB(0.5f), tex);
        return j;
    }
    if (type == "mirror") {
        // v3's mirror: FresnelNoOp, reflectance Kr at every angle.
        JensenModel j;
        j.specular = colourParam(d, "Kr", RGB(0.9f), tex);
        return j;
    }
    if (type == "glass") {
        // The tint of both events is one constant (a textured Kr or Kt is approximated).
        const RGBParam kr = colourParam(d, "Kr", RGB(1), tex),
                       kt = colourParam(d, "Kt", RGB(1), tex);
        if (!kr.isConstant() || !(kr == kt)) return std::nullopt;
        DielectricModel g;
        g.eta = d.has("index") ? eta(d, "index", 1.5f) : eta(d, "eta", 1.5f);
        g.roughness = roughnessOf(d, tex, "");
        g.tint = kt.value;
        return g;
    }
    if (type == "metal") {
        // v3's default roughness 0.01, remapped.
        ConductorModel c = conductorOf(d, tex, "", loc);
        if (!d.has("roughness") && !d.has("uroughness") && !d.has("vroughness"))
            c.roughness.u.value = c.roughness.v.value = 0.01f;
        return c;
    }
    return std::nullopt;
}

/// pbrt-v3's materials with no exact counterpart, onto Jensen's coefficients: plastic, uber,
/// substrate (and matte with sigma, glass with Kr != Kt). false for other names.
bool v3Approximate(const std::string& type, JensenModel& m, const ParameterDictionary& d,
                   const Textures& tex, const FileLoc& loc) {
    if (type == "matte") {
        m.diffuse = colourParam(d, "Kd", RGB(0.5f), tex);
    } else if (type == "glass") {
        m.transmission = colourParam(d, "Kt", RGB(1), tex);
        m.ior = d.has("index") ? eta(d, "index", 1.5f) : eta(d, "eta", 1.5f);
        d.markUsed("Kr");  // Fresnel decides the reflection
        meanAlpha(d, tex, "", 0);
    } else if (type == "plastic" || type == "uber" || type == "substrate") {
        const bool substrate = type == "substrate";
        m.diffuse = colourParam(d, "Kd", RGB(substrate ? 0.5f : 0.25f), tex);
        const float alpha = meanAlpha(d, tex, "", 0.1f);
        const RGBParam ks = colourParam(d, "Ks", RGB(substrate ? 0.5f : 0.25f), tex);
        if (alpha == 0) {
            m.specular = ks;
        } else {
            m.glossy = ks;
            m.exponent = phongExponentFromAlpha(alpha);
        }
        if (type == "uber") {
            const RGB kr = colour(d, "Kr", RGB(0), tex);
            if (!kr.isBlack()) {
                if (m.specular.isConstant())
                    m.specular.value += kr;
                else
                    d.diagnostics().approximated(loc,
                                                 "uber: 'Kr' beside a textured mirror 'Ks' "
                                                 "is ignored");
            }
            m.transmission = colourParam(d, "Kt", RGB(0), tex);
            m.ior = d.has("index") ? eta(d, "index", 1.5f) : eta(d, "eta", 1.5f);
            d.markUsed("opacity");
        }
    } else {
        return false;
    }
    return true;
}

}  // namespace

float phongExponentFromAlpha(float alpha) { return std::max(1.0f, 2.0f / (alpha * alpha) - 2.0f); }

std::optional<Material> convertMaterial(const std::string& type, const ParameterDictionary& d,
                                        const Textures& tex, const FileLoc& loc) {
    if (type == "interface" || type.empty() || type == "none") return std::nullopt;
    Material m;
    const Diagnostics& diag = d.diagnostics();
    if (type == "diffuse") {
        JensenModel j;
        j.diffuse = colourParam(d, "reflectance", RGB(0.5f), tex);
        m.model = j;
    } else if (type == "conductor") {
        m.model = conductorOf(d, tex, "", loc);
    } else if (type == "dielectric") {
        DielectricModel g;
        g.eta = eta(d, "eta", 1.5f);
        g.roughness = roughnessOf(d, tex, "");
        m.model = g;
    } else if (type == "thindielectric") {
        m.model = ThinDielectricModel{eta(d, "eta", 1.5f)};
    } else if (type == "diffusetransmission") {
        DiffuseTransmissionModel t;
        t.reflectance = colourParam(d, "reflectance", RGB(0.25f), tex);
        t.transmittance = colourParam(d, "transmittance", RGB(0.25f), tex);
        t.scale = d.getFloat("scale", 1);
        if (!(t.scale >= 0)) throw Error(d.find("scale")->loc, "'scale' must be >= 0");
        m.model = t;
    } else if (type == "coateddiffuse") {
        m.model =
            CoatedDiffuseModel{coatOf(d, tex, ""), colourParam(d, "reflectance", RGB(0.5f), tex)};
    } else if (type == "coatedconductor") {
        m.model = CoatedConductorModel{coatOf(d, tex, "interface."),
                                       conductorOf(d, tex, "conductor.", loc)};
    } else if (std::optional<MaterialModel> exact = v3Exact(type, d, tex, loc)) {
        m.model = *exact;
    } else if (JensenModel j; v3Approximate(type, j, d, tex, loc)) {
        diag.approximated(loc, "pbrt-v3 material \"" + type + "\" mapped onto the nearest v4 one");
        // The coefficients must not reflect more than arrives (plastic's Kd + Ks may); textured
        // ones are scaled down at each hit where they do (Material::addLobes).
        const bool constant = j.diffuse.isConstant() && j.specular.isConstant() &&
                              j.transmission.isConstant() && j.glossy.isConstant();
        float most = 0;
        for (int c = 0; c < 3; ++c)
            most = std::max(most, j.diffuse.value[c] + j.specular.value[c] +
                                      j.transmission.value[c] + j.glossy.value[c]);
        if (constant && most > 1) {
            j.diffuse.value *= 1 / most;
            j.specular.value *= 1 / most;
            j.transmission.value *= 1 / most;
            j.glossy.value *= 1 / most;
            diag.approximated(loc, "material reflects " + std::to_string(most) +
                                       " of the light: scaled down to 1");
        }
        m.model = j;
    } else {
        diag.ignored(loc, "material \"" + type + "\" is not supported: grey diffuse 0.5 instead");
        d.markAllUsed();  // one message for the material, not one per parameter
        JensenModel grey;
        grey.diffuse = RGB(0.5f);
        m.model = grey;
    }
    return m;
}

}  // namespace pm::pbrt
