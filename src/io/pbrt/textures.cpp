#include "io/pbrt/textures.h"

#include <cmath>
#include <optional>
#include <type_traits>

#include "core/error.h"
#include "io/pbrt/image_texture.h"

namespace pm::pbrt {
namespace {

template <class T>
using Param = TextureParam<T>;

/// A texture parameter of type T: the float or spectrum overloads below, by T.
template <class T>
Param<T> param(const ParameterDictionary& d, const std::string& name, T def, const Textures& tex) {
    if constexpr (std::is_same_v<T, float>)
        return floatParam(d, name, def, tex);
    else
        return colourParam(d, name, def, tex, SpectrumUse::Unbounded);
}

/// A plain value of type T (bilerp's corners are no textures in pbrt-v4).
template <class T>
T value(const ParameterDictionary& d, const std::string& name, T def) {
    if constexpr (std::is_same_v<T, float>)
        return d.getFloat(name, def);
    else
        return d.getSpectrum(name, SpectrumUse::Unbounded).value_or(def);
}

/// The inverse of the texture's transform, which the non-uv mappings need.
Affine3 textureFromWorld(const Affine3& worldFromTexture, const FileLoc& loc) {
    std::optional<Affine3> inv = worldFromTexture.inverse();
    if (!inv) throw Error(loc, "the texture's transform is singular");
    return *inv;
}

/// pbrt-v4's TextureMapping2D::Create: "mapping" uv (uscale, vscale, udelta, vdelta),
/// spherical, cylindrical or planar (v1, v2, udelta, vdelta).
Mapping2D mapping2D(const ParameterDictionary& d, const Affine3& worldFromTexture) {
    const std::string type = d.getString("mapping", "uv");
    if (type == "uv")
        return UVMapping{d.getFloat("uscale", 1), d.getFloat("vscale", 1), d.getFloat("udelta", 0),
                         d.getFloat("vdelta", 0)};
    const FileLoc& at = d.find("mapping")->loc;
    if (type == "spherical") return SphericalMapping{textureFromWorld(worldFromTexture, at)};
    if (type == "cylindrical") return CylindricalMapping{textureFromWorld(worldFromTexture, at)};
    if (type == "planar") {
        PlanarMapping m;
        m.textureFromWorld = textureFromWorld(worldFromTexture, at);
        m.vs = d.getPoint3("v1").value_or(Vec3(1, 0, 0));
        m.vt = d.getPoint3("v2").value_or(Vec3(0, 1, 0));
        m.ds = d.getFloat("udelta", 0);
        m.dt = d.getFloat("vdelta", 0);
        return m;
    }
    throw Error(at, "unknown texture mapping \"" + type +
                        "\" (expected \"uv\", \"spherical\", \"cylindrical\" or \"planar\")");
}

WrapMode wrapMode(const ParameterDictionary& d) {
    const std::string w = d.getString("wrap", "repeat");
    if (w == "repeat") return WrapMode::Repeat;
    if (w == "black") return WrapMode::Black;
    if (w == "clamp") return WrapMode::Clamp;
    if (w == "octahedralsphere") return WrapMode::OctahedralSphere;
    throw Error(d.find("wrap")->loc, "unknown wrap mode \"" + w +
                                         "\" (expected \"repeat\", \"black\", \"clamp\" or "
                                         "\"octahedralsphere\")");
}

MipFilterOptions filterOptions(const ParameterDictionary& d) {
    MipFilterOptions o;
    const std::string f = d.getString("filter", "bilinear");  // pbrt-v4's default
    if (f == "point")
        o.filter = FilterFunction::Point;
    else if (f == "bilinear")
        o.filter = FilterFunction::Bilinear;
    else if (f == "trilinear")
        o.filter = FilterFunction::Trilinear;
    else if (f == "ewa" || f == "EWA")
        o.filter = FilterFunction::Ewa;
    else
        throw Error(d.find("filter")->loc,
                    "unknown filter \"" + f +
                        "\" (expected \"point\", \"bilinear\", \"trilinear\" or \"ewa\")");
    o.maxAnisotropy = d.getFloat("maxanisotropy", 8);
    if (!(o.maxAnisotropy >= 1))
        throw Error(d.find("maxanisotropy")->loc, "maxanisotropy must be >= 1");
    return o;
}

/// The texture of class `cls` and type T; nullopt for an unknown class.
template <class T, class Variant>
std::optional<Param<T>> make(Textures& tex, const std::string& name, const std::string& cls,
                             const ParameterDictionary& d, const FileLoc& loc,
                             const PathResolver& resolve, const Affine3& worldFromTexture) {
    TextureSet& set = *tex.set;
    auto add = [&](auto texture) { return Param<T>(T(0), set.add(Variant(std::move(texture)))); };
    if (cls == "constant") return param<T>(d, "value", T(1), tex);
    if (cls == "scale") {
        ScaleTexture<T> s{param<T>(d, "tex", T(1), tex), floatParam(d, "scale", 1, tex)};
        // A product of constants is a constant (pbrt-v4 folds it too).
        if (s.tex.isConstant() && s.scale.isConstant())
            return Param<T>(s.tex.value * s.scale.value);
        return add(s);
    }
    if (cls == "mix")
        return add(MixTexture<T>{param<T>(d, "tex1", T(0), tex), param<T>(d, "tex2", T(1), tex),
                                 floatParam(d, "amount", 0.5f, tex)});
    if (cls == "directionmix") {
        DirectionMixTexture<T> m{param<T>(d, "tex1", T(0), tex), param<T>(d, "tex2", T(1), tex)};
        const Vec3 dir = worldFromTexture.vector(d.getPoint3("dir").value_or(Vec3(0, 1, 0)));
        if (!(length(dir) > 0) || !isFinite(dir))
            throw Error(d.has("dir") ? d.find("dir")->loc : loc,
                        "directionmix: 'dir' must not be zero");
        m.dir = normalize(dir);
        return add(m);
    }
    if (cls == "checkerboard") {
        CheckerboardTexture<T> c;
        const int dim = d.getInt("dimension", 2);
        if (dim == 3)
            c.mapping3D = Mapping3D{textureFromWorld(worldFromTexture, loc)};
        else if (dim == 2)
            c.mapping = mapping2D(d, worldFromTexture);
        else
            throw Error(d.find("dimension")->loc,
                        "checkerboard 'dimension' must be 2 or 3, got " + std::to_string(dim));
        c.tex1 = param<T>(d, "tex1", T(1), tex);
        c.tex2 = param<T>(d, "tex2", T(0), tex);
        return add(c);
    }
    if (cls == "dots") {
        // pbrt-v4's Create passes "inside" and "outside" to the constructor's (outsideDot,
        // insideDot) in that order: its dots show "outside" and the rest "inside". Rendered as
        // pbrt-v4 renders the file.
        return add(DotsTexture<T>{mapping2D(d, worldFromTexture), param<T>(d, "outside", T(0), tex),
                                  param<T>(d, "inside", T(1), tex)});
    }
    if (cls == "bilerp")
        return add(BilerpTexture<T>{mapping2D(d, worldFromTexture), value<T>(d, "v00", T(0)),
                                    value<T>(d, "v01", T(1)), value<T>(d, "v10", T(0)),
                                    value<T>(d, "v11", T(1))});
    if (cls == "imagemap") {
        if (!d.has("filename"))
            throw Error(loc, "imagemap texture \"" + name + "\" needs \"string filename\"");
        const std::string file = d.getString("filename", "");
        const FileLoc& at = d.find("filename")->loc;
        ImageTexture<T> image;
        image.mapping = mapping2D(d, worldFromTexture);
        image.filter = filterOptions(d);
        image.wrap = wrapMode(d);
        image.scale = d.getFloat("scale", 1);
        image.invert = d.getBool("invert", false);
        const Parameter* given = d.find("encoding");
        const ColorEncoding requested =
            given ? parseEncoding(d.getString("encoding", ""), given->loc) : defaultEncoding(file);
        const ColorEncoding encoding = fileEncoding(file, requested);
        if (given && !(encoding == requested))
            d.diagnostics().ignored(given->loc, "\"encoding\" of \"" + file +
                                                    "\": pbrt-v4 decodes its 8-bit files other "
                                                    "than PNG from sRGB");
        try {
            image.image = tex.images->get(resolve(file), encoding);
        } catch (const Error& e) {
            throw Error(at, "image texture \"" + file + "\": " + e.what());
        }
        return add(image);
    }
    if constexpr (std::is_same_v<T, float>) {
        auto octaves = [&] {
            const int n = d.getInt("octaves", 8);
            if (n < 0 || n > 30)
                throw Error(d.find("octaves")->loc, "'octaves' must be in 0 ... 30");
            return n;
        };
        if (cls == "fbm")
            return add(FbmTexture{Mapping3D{textureFromWorld(worldFromTexture, loc)}, octaves(),
                                  d.getFloat("roughness", 0.5f)});
        if (cls == "wrinkled")
            return add(WrinkledTexture{Mapping3D{textureFromWorld(worldFromTexture, loc)},
                                       octaves(), d.getFloat("roughness", 0.5f)});
        if (cls == "windy")
            return add(WindyTexture{Mapping3D{textureFromWorld(worldFromTexture, loc)}});
    }
    return std::nullopt;
}

/// A context whose footprint covers the whole texture: image lookups take the coarsest
/// level, checkerboards their average.
TextureContext wholeSurface() {
    TextureContext c;
    c.uv = Vec2(0.5f, 0.5f);
    c.n = Vec3(0, 0, 1);
    c.dudx = c.dvdy = 1e8f;
    c.dpdx = Vec3(1e8f, 0, 0);
    c.dpdy = Vec3(0, 1e8f, 0);
    return c;
}

}  // namespace

RGBParam colourParam(const ParameterDictionary& d, const std::string& name, RGB def,
                     const Textures& tex, SpectrumUse use) {
    if (std::optional<std::string> t = d.getTexture(name)) {
        if (auto it = tex.spectrum.find(*t); it != tex.spectrum.end()) return it->second;
        const FileLoc& loc = d.find(name)->loc;
        if (tex.floats.count(*t))
            throw Error(
                loc, "\"" + *t + "\" is a float texture: '" + name + "' needs a spectrum texture");
        throw Error(loc, "undefined spectrum texture \"" + *t + "\" for '" + name + "'");
    }
    return d.getSpectrum(name, use).value_or(def);
}

FloatParam floatParam(const ParameterDictionary& d, const std::string& name, float def,
                      const Textures& tex) {
    if (std::optional<std::string> t = d.getTexture(name)) {
        if (auto it = tex.floats.find(*t); it != tex.floats.end()) return it->second;
        const FileLoc& loc = d.find(name)->loc;
        if (tex.spectrum.count(*t))
            throw Error(
                loc, "\"" + *t + "\" is a spectrum texture: '" + name + "' needs a float texture");
        throw Error(loc, "undefined float texture \"" + *t + "\" for '" + name + "'");
    }
    return d.getFloat(name, def);
}

float wholeSurfaceValue(const FloatParam& p, const TextureSet& set) {
    return set.evaluate(p, wholeSurface());
}

RGB wholeSurfaceValue(const RGBParam& p, const TextureSet& set) {
    return set.evaluate(p, wholeSurface());
}

void addTexture(Textures& textures, const std::string& name, const std::string& kind,
                const std::string& cls, const ParameterDictionary& d, const FileLoc& loc,
                const PathResolver& resolve, const Affine3& worldFromTexture) {
    // "color" is pbrt-v3's name for "spectrum".
    if (kind != "spectrum" && kind != "float" && kind != "color")
        throw Error(loc, "texture type must be \"spectrum\" or \"float\", got \"" + kind + "\"");
    if (kind == "float") {
        std::optional<FloatParam> p =
            make<float, FloatTexture>(textures, name, cls, d, loc, resolve, worldFromTexture);
        if (!p) {
            d.diagnostics().ignored(loc, "float texture class \"" + cls +
                                             "\" is not supported: \"" + name + "\" is 0.5");
            d.markAllUsed();
            p = FloatParam(0.5f);
        }
        textures.floats[name] = *p;
    } else {
        std::optional<RGBParam> p =
            make<RGB, RGBTexture>(textures, name, cls, d, loc, resolve, worldFromTexture);
        if (!p) {
            d.diagnostics().ignored(loc, "spectrum texture class \"" + cls +
                                             "\" is not supported: \"" + name + "\" is grey 0.5");
            d.markAllUsed();
            p = RGBParam(RGB(0.5f));
        }
        textures.spectrum[name] = *p;
    }
}

}  // namespace pm::pbrt
