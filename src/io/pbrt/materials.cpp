#include "io/pbrt/materials.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "io/pbrt/image_texture.h"
#include "io/pbrt/spectrum.h"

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

/// Index of refraction: a float, a constant spectrum, or a named glass (approximated by 1.5).
float eta(const ParameterDictionary& d, const std::string& name, float def) {
    const Parameter* p = d.find(name);
    if (p && p->type == "spectrum" && !p->strings.empty()) {
        p->used = true;
        d.diagnostics().approximated(
            p->loc, "named spectrum \"" + p->strings[0] + "\" for '" + name +
                        "': dispersion is not rendered, approximated by an index of 1.5");
        return 1.5f;
    }
    float e = d.getFloatOrSpectrum(name).value_or(def);
    if (!(e > 0)) throw Error(p->loc, "'" + name + "' must be > 0");
    return e;
}

/// Microfacet α of a (possibly anisotropic) roughness, as pbrt's remaproughness (α = √r).
float alphaOf(const ParameterDictionary& d, const Textures& tex, const std::string& prefix,
              const FileLoc& loc) {
    float r = number(d, prefix + "roughness", 0, tex);
    float u = number(d, prefix + "uroughness", r, tex),
          v = number(d, prefix + "vroughness", r, tex);
    if (u < 0 || v < 0) throw Error(loc, "roughness must be >= 0");
    if (u != v) d.diagnostics().approximated(loc, "anisotropic roughness: the mean is used");
    float rough = 0.5f * (u + v);
    return d.getBool("remaproughness", true) ? std::sqrt(rough) : rough;
}

float dielectricF0(float eta) { return (eta - 1) * (eta - 1) / ((eta + 1) * (eta + 1)); }

/// Conductor reflectance at normal incidence: `reflectance` (a texture too), named metal
/// spectra, or eta/k.
RGBParam conductorF0(const ParameterDictionary& d, const Textures& tex, const std::string& prefix,
                     const FileLoc& loc) {
    if (d.has(prefix + "reflectance")) {
        d.markUsed(prefix + "eta");
        d.markUsed(prefix + "k");
        return colourParam(d, prefix + "reflectance", RGB(1), tex);
    }
    const Parameter* e = d.find(prefix + "eta");
    const Parameter* k = d.find(prefix + "k");
    std::string named = "metal-Cu-eta";  // pbrt's default conductor is copper
    if (e && e->type == "spectrum" && !e->strings.empty()) named = e->strings[0];
    if (!e || (e->type == "spectrum" && !e->strings.empty()) ||
        (k && k->type == "spectrum" && !k->strings.empty())) {
        d.markUsed(prefix + "eta");
        d.markUsed(prefix + "k");
        if (std::optional<RGB> f0 = namedMetalReflectance(named)) return *f0;
        d.diagnostics().approximated(
            e ? e->loc : loc, "unknown metal spectrum \"" + named + "\": reflectance 0.8 is used");
        return RGB(0.8f);
    }
    auto value = [&](const std::string& name, float def) {
        const Parameter* p = d.find(name);
        if (p && p->type == "float") return RGB(d.getFloat(name, def));
        return d.getSpectrum(name, SpectrumUse::Unbounded).value_or(RGB(def));
    };
    return conductorReflectance(value(prefix + "eta", 1), value(prefix + "k", 0));
}

/// Mirror if α is 0, else the glossy lobe of matching width (approximated).
void setConductor(Material& m, const RGBParam& f0, float alpha, const ParameterDictionary& d,
                  const FileLoc& loc) {
    if (alpha == 0) {
        m.specular = f0;
        return;
    }
    m.glossy = f0;
    m.exponent = phongExponentFromAlpha(alpha);
    d.diagnostics().approximated(loc, "rough conductor (alpha " + std::to_string(alpha) +
                                          ") approximated by a Phong lobe of exponent " +
                                          std::to_string(m.exponent.value));
}

/// pbrt-v3's materials (matte, mirror, glass, metal, plastic, uber, substrate), which
/// pbrt-v3 scenes still use: false for other names.
bool v3Material(const std::string& type, Material& m, const ParameterDictionary& d, Textures& tex,
                const FileLoc& loc) {
    auto glossyOrMirror = [&](const RGBParam& ks, float alpha, bool toGlossy) {
        if (alpha == 0 || !toGlossy) {
            m.specular = ks;
        } else {
            m.glossy = ks;
            m.exponent = phongExponentFromAlpha(alpha);
        }
    };
    if (type == "matte") {
        m.diffuse = colourParam(d, "Kd", RGB(0.5f), tex);
        d.markUsed("sigma");
    } else if (type == "mirror") {
        m.specular = colourParam(d, "Kr", RGB(0.9f), tex);
    } else if (type == "glass") {
        m.transmission = colourParam(d, "Kt", RGB(1), tex);
        m.ior = d.has("index") ? eta(d, "index", 1.5f) : eta(d, "eta", 1.5f);
        d.markUsed("Kr");  // Fresnel decides the reflection
        if (alphaOf(d, tex, "", loc) > 0)
            d.diagnostics().approximated(loc, "rough glass rendered smooth");
    } else if (type == "metal") {
        float alpha = d.has("roughness") || d.has("uroughness") || d.has("vroughness")
                          ? alphaOf(d, tex, "", loc)
                          : std::sqrt(0.01f);  // v3's default roughness
        setConductor(m, conductorF0(d, tex, "", loc), alpha, d, loc);
    } else if (type == "plastic" || type == "uber" || type == "substrate") {
        const bool substrate = type == "substrate";
        m.diffuse = colourParam(d, "Kd", RGB(substrate ? 0.5f : 0.25f), tex);
        float alpha = d.has("roughness") || d.has("uroughness") || d.has("vroughness")
                          ? alphaOf(d, tex, "", loc)
                          : std::sqrt(0.1f);
        glossyOrMirror(colourParam(d, "Ks", RGB(substrate ? 0.5f : 0.25f), tex), alpha, true);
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
                                        Textures& tex, const FileLoc& loc) {
    if (type == "interface" || type.empty() || type == "none") return std::nullopt;
    Material m;
    const Diagnostics& diag = d.diagnostics();
    if (type == "diffuse") {
        m.diffuse = colourParam(d, "reflectance", RGB(0.5f), tex);
    } else if (type == "conductor") {
        setConductor(m, conductorF0(d, tex, "", loc), alphaOf(d, tex, "", loc), d, loc);
    } else if (type == "dielectric") {
        m.transmission = RGB(1);
        m.ior = eta(d, "eta", 1.5f);
        if (alphaOf(d, tex, "", loc) > 0)
            diag.approximated(loc, "rough dielectric rendered as a smooth one");
    } else if (type == "thindielectric") {
        // A thin sheet: light passes straight through; the interreflections between its two
        // faces raise the reflectance to R + T²R/(1 − R²) = 2R / (1 + R) (normal incidence).
        float r = dielectricF0(eta(d, "eta", 1.5f));
        m.specular = RGB(2 * r / (1 + r));
        m.transmission = RGB(1) - m.specular.value;
        m.ior = 1;
        diag.approximated(loc,
                          "thin dielectric: its reflectance at normal incidence is used at "
                          "every angle");
    } else if (type == "coateddiffuse") {
        float f0 = dielectricF0(eta(d, "eta", 1.5f));
        float alpha = alphaOf(d, tex, "", loc);
        m.diffuse = scaled(colourParam(d, "reflectance", RGB(0.5f), tex), 1 - f0, tex);
        if (alpha == 0) {
            m.specular = RGB(f0);
        } else {
            m.glossy = RGB(f0);
            m.exponent = phongExponentFromAlpha(alpha);
        }
        for (const char* p : {"thickness", "albedo", "g", "maxdepth", "nsamples"}) d.markUsed(p);
        diag.approximated(loc, "coateddiffuse approximated by diffuse × (1 − F0) plus a " +
                                   std::string(alpha == 0 ? "mirror" : "glossy") +
                                   " coat of F0 = " + std::to_string(f0));
    } else if (type == "coatedconductor") {
        setConductor(m, conductorF0(d, tex, "conductor.", loc), alphaOf(d, tex, "conductor.", loc),
                     d, loc);
        for (const char* p :
             {"interface.eta", "interface.roughness", "interface.uroughness",
              "interface.vroughness", "thickness", "albedo", "g", "maxdepth", "nsamples"})
            d.markUsed(p);
        diag.approximated(loc, "coatedconductor rendered as its conductor without the coat");
    } else if (type == "diffusetransmission") {
        m.diffuse = colourParam(d, "reflectance", RGB(0.25f), tex);
        d.markUsed("transmittance");
        diag.approximated(loc, "diffusetransmission: its diffuse transmission is not rendered");
    } else if (v3Material(type, m, d, tex, loc)) {
        diag.approximated(loc, "pbrt-v3 material \"" + type + "\" mapped onto the nearest v4 one");
    } else {
        diag.ignored(loc, "material \"" + type + "\" is not supported: grey diffuse 0.5 instead");
        d.markAllUsed();  // one message for the material, not one per parameter
        m.diffuse = RGB(0.5f);
        return m;
    }
    // The coefficients must not reflect more than arrives (plastic's Kd + Ks may); textured
    // ones are scaled down at each hit where they do (Material::addLobes).
    const bool constant = m.diffuse.isConstant() && m.specular.isConstant() &&
                          m.transmission.isConstant() && m.glossy.isConstant();
    float most = 0;
    for (int c = 0; c < 3; ++c)
        most = std::max(most, m.diffuse.value[c] + m.specular.value[c] + m.transmission.value[c] +
                                  m.glossy.value[c]);
    if (constant && most > 1) {
        m.diffuse.value *= 1 / most;
        m.specular.value *= 1 / most;
        m.transmission.value *= 1 / most;
        m.glossy.value *= 1 / most;
        diag.approximated(
            loc, "material reflects " + std::to_string(most) + " of the light: scaled down to 1");
    }
    return m;
}

}  // namespace pm::pbrt
