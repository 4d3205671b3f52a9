#include "io/pbrt/materials.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "io/pbrt/image_texture.h"
#include "io/pbrt/spectrum.h"
#include "material/microfacet.h"

namespace pm::pbrt {
namespace {

/// A colour parameter that may be a value or a texture; `def` if absent. Textures are
/// constants here (addTexture reduces them), so the parameter is their value.
RGB colour(const ParameterDictionary& d, const std::string& name, RGB def, const Textures& tex) {
    if (std::optional<std::string> t = d.getTexture(name)) {
        if (auto it = tex.spectrum.find(*t); it != tex.spectrum.end()) return it->second;
        if (auto it = tex.floats.find(*t); it != tex.floats.end()) return RGB(it->second);
        throw Error(d.find(name)->loc, "undefined texture \"" + *t + "\"");
    }
    return d.getSpectrum(name, SpectrumUse::Reflectance).value_or(def);
}

/// A float parameter that may be a value or a float texture.
float number(const ParameterDictionary& d, const std::string& name, float def,
             const Textures& tex) {
    if (std::optional<std::string> t = d.getTexture(name)) {
        if (auto it = tex.floats.find(*t); it != tex.floats.end()) return it->second;
        throw Error(d.find(name)->loc, "undefined float texture \"" + *t + "\"");
    }
    return d.getFloat(name, def);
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
            if (std::optional<std::string> t = d.getTexture(name)) {
                if (auto it = tex.spectrum.find(*t); it != tex.spectrum.end())
                    return RGBParam{it->second};
                throw Error(d.find(name)->loc, "undefined texture \"" + *t + "\"");
            }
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

/// pbrt-v3's materials that pbrt-v4 kept under other names or that map exactly: matte,
/// mirror, glass (Kr = Kt), metal. nullopt for the others.
std::optional<MaterialModel> v3Exact(const std::string& type, const ParameterDictionary& d,
                                     const Textures& tex, const FileLoc& loc) {
    if (type == "matte") {
        // Oren–Nayar's sigma = 0 is Lambertian.
        if (number(d, "sigma", 0, tex) != 0) return std::nullopt;
        JensenModel j;
        j.diffuse = colour(d, "Kd", RGB(0.5f), tex);
        return j;
    }
    if (type == "mirror") {
        // v3's mirror: FresnelNoOp, reflectance Kr at every angle.
        JensenModel j;
        j.specular = colour(d, "Kr", RGB(0.9f), tex);
        return j;
    }
    if (type == "glass") {
        const RGB kr = colour(d, "Kr", RGB(1), tex), kt = colour(d, "Kt", RGB(1), tex);
        if (!(kr == kt)) return std::nullopt;
        DielectricModel g;
        g.eta = d.has("index") ? eta(d, "index", 1.5f) : eta(d, "eta", 1.5f);
        g.roughness = roughnessOf(d, tex, "");
        g.tint = kt;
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
                   const Textures& tex) {
    auto alphaOf = [&]() {
        const Roughness r = roughnessOf(d, tex, "");
        const bool given = d.has("roughness") || d.has("uroughness") || d.has("vroughness");
        const float rough = given ? 0.5f * (r.u.value + r.v.value) : 0.1f;
        return r.remap ? std::sqrt(rough) : rough;
    };
    if (type == "matte") {
        m.diffuse = colour(d, "Kd", RGB(0.5f), tex);
    } else if (type == "glass") {
        m.transmission = colour(d, "Kt", RGB(1), tex);
        m.ior = d.has("index") ? eta(d, "index", 1.5f) : eta(d, "eta", 1.5f);
        d.markUsed("Kr");
        alphaOf();
    } else if (type == "plastic" || type == "uber" || type == "substrate") {
        const bool substrate = type == "substrate";
        m.diffuse = colour(d, "Kd", RGB(substrate ? 0.5f : 0.25f), tex);
        const float alpha = alphaOf();
        const RGB ks = colour(d, "Ks", RGB(substrate ? 0.5f : 0.25f), tex);
        if (alpha == 0) {
            m.specular = ks;
        } else {
            m.glossy = ks;
            m.exponent = phongExponentFromAlpha(alpha);
        }
        if (type == "uber") {
            m.specular += colour(d, "Kr", RGB(0), tex);
            m.transmission = colour(d, "Kt", RGB(0), tex);
            m.ior = d.has("index") ? eta(d, "index", 1.5f) : eta(d, "eta", 1.5f);
            d.markUsed("opacity");
        }
    } else {
        return false;
    }
    return true;
}

}  // namespace

RGBParam colourParam(const ParameterDictionary& d, const std::string& name, RGB def,
                     const Textures& tex) {
    return RGBParam{colour(d, name, def, tex)};
}

FloatParam floatParam(const ParameterDictionary& d, const std::string& name, float def,
                      const Textures& tex) {
    return FloatParam{number(d, name, def, tex)};
}

float phongExponentFromAlpha(float alpha) { return std::max(1.0f, 2.0f / (alpha * alpha) - 2.0f); }

void addTexture(Textures& textures, const std::string& name, const std::string& kind,
                const std::string& cls, const ParameterDictionary& d, const FileLoc& loc,
                const PathResolver& resolve) {
    // "color" is pbrt-v3's name for "spectrum".
    if (kind != "spectrum" && kind != "float" && kind != "color")
        throw Error(loc, "texture type must be \"spectrum\" or \"float\", got \"" + kind + "\"");
    const bool isFloat = kind == "float";
    RGB value(0.5f);
    auto lookup = [&](const std::string& param, RGB def) {
        if (isFloat) {
            if (std::optional<std::string> t = d.getTexture(param)) {
                auto it = textures.floats.find(*t);
                if (it == textures.floats.end())
                    throw Error(d.find(param)->loc, "undefined float texture \"" + *t + "\"");
                return RGB(it->second);
            }
            return RGB(d.getFloat(param, def.r));
        }
        return colour(d, param, def, textures);
    };
    if (cls == "constant") {
        value = lookup("value", RGB(1));
    } else if (cls == "scale") {
        value = lookup("tex", RGB(1)) * lookup("scale", RGB(1));
    } else if (cls == "mix") {
        float amount =
            isFloat ? lookup("amount", RGB(0.5f)).r : number(d, "amount", 0.5f, textures);
        value = lookup("tex1", RGB(0)) * (1 - amount) + lookup("tex2", RGB(1)) * amount;
    } else if (cls == "imagemap") {
        if (!d.has("filename"))
            throw Error(loc, "imagemap texture \"" + name + "\" needs \"string filename\"");
        std::string file = d.getString("filename", "");
        // Where and how the image is looked up does not change its average.
        for (const char* p :
             {"filter", "wrap", "maxanisotropy", "uscale", "vscale", "udelta", "vdelta", "mapping"})
            d.markUsed(p);
        ImageTextureOptions opt;
        opt.encoding = d.has("encoding")
                           ? parseEncoding(d.getString("encoding", ""), d.find("encoding")->loc)
                           : defaultEncoding(file);
        opt.scale = d.getFloat("scale", 1);
        opt.invert = d.getBool("invert", false);
        try {
            value = averageImageTexture(resolve(file), opt);
        } catch (const Error& e) {
            throw Error(loc, "image texture \"" + file + "\": " + e.what());
        }
        // pbrt-v4 reads a float texture's first channel.
        if (isFloat) value = RGB(value.r);
        d.diagnostics().approximated(
            loc, "image texture \"" + file + "\" approximated by its average colour");
    } else {
        d.diagnostics().ignored(
            loc, "texture class \"" + cls + "\" is not supported: \"" + name + "\" is grey 0.5");
        d.markAllUsed();
    }
    if (isFloat)
        textures.floats[name] = value.average();
    else
        textures.spectrum[name] = value;
}

std::optional<Material> convertMaterial(const std::string& type, const ParameterDictionary& d,
                                        const Textures& tex, const FileLoc& loc) {
    if (type == "interface" || type.empty() || type == "none") return std::nullopt;
    Material m;
    const Diagnostics& diag = d.diagnostics();
    if (type == "diffuse") {
        JensenModel j;
        j.diffuse = colour(d, "reflectance", RGB(0.5f), tex);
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
    } else if (JensenModel j; v3Approximate(type, j, d, tex)) {
        diag.approximated(loc, "pbrt-v3 material \"" + type + "\" mapped onto the nearest v4 one");
        // The coefficients must not reflect more than arrives (plastic's Kd + Ks may).
        float most = 0;
        for (int c = 0; c < 3; ++c)
            most = std::max(most, j.diffuse[c] + j.specular[c] + j.transmission[c] + j.glossy[c]);
        if (most > 1) {
            j.diffuse *= 1 / most;
            j.specular *= 1 / most;
            j.transmission *= 1 / most;
            j.glossy *= 1 / most;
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
