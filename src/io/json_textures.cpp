#include "io/json_textures.h"

#include <algorithm>
#include <limits>
#include <type_traits>
#include <utility>

#include "io/json_transform.h"
#include "io/pbrt/image_texture.h"

namespace pm {
namespace {

constexpr const char* kTypes =
    "constant, scale, mix, directionmix, checkerboard, dots, bilerp, image, fbm, wrinkled, windy";

/// The keys of each texture type that hold a value of the texture's own type.
std::vector<std::string> valueKeys(const std::string& type) {
    if (type == "constant") return {"value"};
    if (type == "scale") return {"tex"};
    if (type == "mix" || type == "directionmix" || type == "checkerboard") return {"tex1", "tex2"};
    if (type == "dots") return {"inside", "outside"};
    if (type == "bilerp") return {"v00", "v01", "v10", "v11"};
    return {};
}

template <class T>
constexpr bool isFloat = std::is_same_v<T, float>;

/// "uv" with uscale, vscale, udelta, vdelta; "spherical", "cylindrical" or "planar" (v1, v2,
/// udelta, vdelta) in the space the texture's "transform" places.
Mapping2D mapping2D(const JsonObject& o, const Affine3& textureFromWorld) {
    const std::string type = o.has("mapping") ? o["mapping"].string() : "uv";
    if (type == "uv")
        return UVMapping{o.number("uscale", 1), o.number("vscale", 1), o.number("udelta", 0),
                         o.number("vdelta", 0)};
    if (type == "spherical") return SphericalMapping{textureFromWorld};
    if (type == "cylindrical") return CylindricalMapping{textureFromWorld};
    if (type == "planar") {
        PlanarMapping m;
        m.textureFromWorld = textureFromWorld;
        if (o.has("v1")) m.vs = o["v1"].vec3();
        if (o.has("v2")) m.vt = o["v2"].vec3();
        m.ds = o.number("udelta", 0);
        m.dt = o.number("vdelta", 0);
        return m;
    }
    o["mapping"].fail("unknown mapping '" + type + "' (known: uv, spherical, cylindrical, planar)");
}

WrapMode wrapOf(const JsonObject& o) {
    if (!o.has("wrap")) return WrapMode::Repeat;
    const std::string w = o["wrap"].string();
    if (w == "repeat") return WrapMode::Repeat;
    if (w == "black") return WrapMode::Black;
    if (w == "clamp") return WrapMode::Clamp;
    o["wrap"].fail("unknown wrap '" + w + "' (known: repeat, black, clamp)");
}

MipFilterOptions filterOf(const JsonObject& o) {
    MipFilterOptions f;
    f.filter = FilterFunction::Trilinear;
    if (o.has("filter")) {
        const std::string name = o["filter"].string();
        if (name == "point")
            f.filter = FilterFunction::Point;
        else if (name == "bilinear")
            f.filter = FilterFunction::Bilinear;
        else if (name == "trilinear")
            f.filter = FilterFunction::Trilinear;
        else if (name == "ewa")
            f.filter = FilterFunction::Ewa;
        else
            o["filter"].fail("unknown filter '" + name +
                             "' (known: point, bilinear, trilinear, ewa)");
    }
    if (o.has("max_anisotropy")) {
        f.maxAnisotropy = o["max_anisotropy"].number();
        if (!(f.maxAnisotropy >= 1)) o["max_anisotropy"].fail("must be >= 1");
    }
    return f;
}

}  // namespace

JsonTextures::JsonTextures(std::optional<JsonObject> textures, std::filesystem::path baseDir,
                           TextureSet& set, ImageCache& images,
                           std::vector<std::filesystem::path>& inputs)
    : textures_(std::move(textures)),
      baseDir_(std::move(baseDir)),
      set_(set),
      images_(images),
      inputs_(inputs) {
    if (textures_)
        for (const std::string& name : textures_->keys())
            if (name.empty()) (*textures_)[name].fail("a texture name must not be empty");
}

RGBParam JsonTextures::colour(const JsonValue& v, float max) {
    if (v.node.is_string()) return named<RGB>(v);
    if (v.node.is_number())
        v.fail(
            "expected [r, g, b] or the name of a texture, got a number (a colour needs three "
            "values)");
    const RGB c = v.nonNegativeRgb();
    for (int i = 0; i < 3; ++i)
        if (c[i] > max)
            v[size_t(i)].fail("must be in [0, " + std::to_string(int(max)) + "], got " +
                              v[size_t(i)].node.dump());
    return c;
}

FloatParam JsonTextures::number(const JsonValue& v, float lo, float hi) {
    if (v.node.is_string()) return named<float>(v);
    const float x = v.number();
    if (!(x >= lo && x <= hi)) {
        std::string range = hi == std::numeric_limits<float>::max()
                                ? ">= " + std::to_string(lo)
                                : "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
        v.fail("must be " + range + ", got " + v.node.dump());
    }
    return x;
}

std::shared_ptr<const MipMap> JsonTextures::image(const JsonValue& fileValue,
                                                  const ColorEncoding& encoding) {
    const std::filesystem::path path = baseDir_ / fileValue.string();
    try {
        std::shared_ptr<const MipMap> m = images_.get(path, encoding);
        inputs_.push_back(path);
        return m;
    } catch (const Error& e) {
        fileValue.fail(e.what());
    }
}

int JsonTextures::normalMap(const JsonValue& fileValue) {
    ColorEncoding linear;
    linear.kind = ColorEncoding::Kind::Linear;
    std::shared_ptr<const MipMap> m = image(fileValue, linear);
    if (m->channels() != 3) fileValue.fail("a normal map needs three channels (RGB)");
    return set_.addImage(std::move(m));
}

int JsonTextures::normalMap(const std::filesystem::path& file) {
    ColorEncoding linear;
    linear.kind = ColorEncoding::Kind::Linear;
    std::shared_ptr<const MipMap> m = images_.get(file, linear);
    inputs_.push_back(file);
    if (m->channels() != 3)
        throw Error(FileLoc{file.string()}, "a normal map needs three channels (RGB)");
    return set_.addImage(std::move(m));
}

RGBParam JsonTextures::imageColour(const std::filesystem::path& file, const ColorEncoding& encoding,
                                   WrapMode wrap, Vec2 scale, Vec2 offset) {
    ImageTexture<RGB> t;
    t.mapping = UVMapping{scale.x, scale.y, offset.x, offset.y};
    t.filter.filter = FilterFunction::Trilinear;
    t.wrap = wrap;
    t.image = images_.get(file, encoding);
    inputs_.push_back(file);
    return RGBParam(RGB(0), set_.add(RGBTexture(std::move(t))));
}

FloatParam JsonTextures::imageNumber(const std::filesystem::path& file,
                                     const ColorEncoding& encoding, WrapMode wrap, Vec2 scale,
                                     Vec2 offset, float factor) {
    ImageTexture<float> t;
    t.mapping = UVMapping{scale.x, scale.y, offset.x, offset.y};
    t.filter.filter = FilterFunction::Trilinear;
    t.wrap = wrap;
    t.scale = factor;
    t.image = images_.get(file, encoding);
    inputs_.push_back(file);
    return FloatParam(0, set_.add(FloatTexture(std::move(t))));
}

void JsonTextures::warnUnused() const {
    if (!textures_) return;
    for (const auto& item : textures_->self().node.items())
        if (!used_.count(item.key()))
            textures_->self().ctx.warn(
                textures_->self().ctx.loc(
                    textures_->self().pointer + "/" + jsonPointerToken(item.key()), true),
                "texture '" + item.key() + "' is never used");
}

JsonTextures::Kind JsonTextures::kindOf(const std::string& name, const JsonValue& use) {
    if (auto it = kinds_.find(name); it != kinds_.end()) return it->second;
    if (std::find(inProgress_.begin(), inProgress_.end(), name) != inProgress_.end()) {
        std::string chain;
        for (const std::string& n : inProgress_) chain += n + " -> ";
        use.fail("texture '" + name + "' refers to itself (" + chain + name + ")");
    }
    inProgress_.push_back(name);
    const Kind k = kindOfDefinition(name, use);
    inProgress_.pop_back();
    return kinds_[name] = k;
}

JsonTextures::Kind JsonTextures::kindOfDefinition(const std::string& name, const JsonValue& use) {
    if (!textures_ || !textures_->has(name)) {
        std::string defined;
        if (textures_)
            for (const auto& item : textures_->self().node.items())
                defined += (defined.empty() ? "" : ", ") + item.key();
        use.fail("undefined texture '" + name + "'" +
                 (defined.empty() ? " (no textures are defined)" : " (defined: " + defined + ")"));
    }
    const JsonValue def = (*textures_)[name];
    if (!def.node.is_object()) def.expected("an object");
    const auto type = def.node.find("type");
    if (type == def.node.end() || !type->is_string()) return Kind::Either;  // build() says why
    if (*type == "fbm" || *type == "wrinkled" || *type == "windy") return Kind::Float;
    Kind kind = Kind::Either;
    for (const std::string& key : valueKeys(*type)) {
        const auto v = def.node.find(key);
        if (v == def.node.end()) continue;
        const JsonValue value{def.ctx, *v, def.pointer + "/" + jsonPointerToken(key),
                              def.path + "." + key};
        const Kind k = v->is_number()   ? Kind::Float
                       : v->is_array()  ? Kind::Colour
                       : v->is_string() ? kindOf(v->get<std::string>(), value)
                                        : Kind::Either;
        if (k == Kind::Either) continue;
        if (kind != Kind::Either && k != kind)
            value.fail("texture '" + name +
                       "' mixes numbers and colours (its values must all be numbers, a float "
                       "texture, or all [r, g, b], a colour texture)");
        kind = k;
    }
    return kind;
}

template <class T>
TextureParam<T> JsonTextures::named(const JsonValue& use) {
    const std::string name = use.string();
    const Kind k = kindOf(name, use);
    if (k == (isFloat<T> ? Kind::Colour : Kind::Float))
        use.fail(isFloat<T> ? "texture '" + name +
                                  "' is a colour texture (its values are [r, g, b]): a number "
                                  "is needed here"
                            : "texture '" + name +
                                  "' is a float texture (its values are numbers): a colour is "
                                  "needed here");
    used_.insert(name);
    auto it = built_.find({name, isFloat<T>});
    if (it != built_.end()) return TextureParam<T>(T(0), it->second);
    if (std::find(inProgress_.begin(), inProgress_.end(), name) != inProgress_.end()) {
        std::string chain;
        for (const std::string& n : inProgress_) chain += n + " -> ";
        use.fail("texture '" + name + "' refers to itself (" + chain + name + ")");
    }
    inProgress_.push_back(name);
    TextureParam<T> p = build<T>(name);
    inProgress_.pop_back();
    if (!p.isConstant()) built_[{name, isFloat<T>}] = p.texture;
    return p;
}

template <class T>
TextureParam<T> JsonTextures::value(const JsonValue& v) {
    if (v.node.is_string()) return named<T>(v);
    if constexpr (isFloat<T>)
        return v.number();
    else
        return v.nonNegativeRgb();
}

template <class T>
TextureParam<T> JsonTextures::build(const std::string& name) {
    using Variant = std::conditional_t<isFloat<T>, FloatTexture, RGBTexture>;
    JsonObject o((*textures_)[name], "texture '" + name + "'");
    const std::string type = o["type"].string();
    Affine3 textureFromWorld;
    if (o.has("transform")) textureFromWorld = *jsonTransform(o["transform"]).affine().inverse();
    auto add = [&](auto texture) {
        return TextureParam<T>(T(0), set_.add(Variant(std::move(texture))));
    };
    auto param = [&](const char* key, T def) {
        return o.has(key) ? value<T>(o[key]) : TextureParam<T>(def);
    };
    auto amount = [&](const char* key, float def) {
        return o.has(key) ? value<float>(o[key]) : FloatParam(def);
    };
    TextureParam<T> result;
    if (type == "constant") {
        result = value<T>(o["value"]);
    } else if (type == "scale") {
        ScaleTexture<T> s{param("tex", T(1)), amount("scale", 1)};
        result = s.tex.isConstant() && s.scale.isConstant()
                     ? TextureParam<T>(s.tex.value * s.scale.value)
                     : add(s);
    } else if (type == "mix") {
        result =
            add(MixTexture<T>{param("tex1", T(0)), param("tex2", T(1)), amount("amount", 0.5f)});
    } else if (type == "directionmix") {
        DirectionMixTexture<T> m{param("tex1", T(0)), param("tex2", T(1))};
        if (o.has("dir")) {
            const Vec3 dir = o["dir"].vec3();
            if (!(length(dir) > 0)) o["dir"].fail("must not be zero");
            m.dir = normalize(dir);
        }
        result = add(m);
    } else if (type == "checkerboard") {
        CheckerboardTexture<T> c;
        const int64_t dim = o.integer("dimension", 2, 2, 3);
        if (dim == 3)
            c.mapping3D = Mapping3D{textureFromWorld};
        else
            c.mapping = mapping2D(o, textureFromWorld);
        c.tex1 = param("tex1", T(1));
        c.tex2 = param("tex2", T(0));
        result = add(c);
    } else if (type == "dots") {
        result = add(DotsTexture<T>{mapping2D(o, textureFromWorld), param("inside", T(1)),
                                    param("outside", T(0))});
    } else if (type == "bilerp") {
        auto corner = [&](const char* key, float def) {
            if (!o.has(key)) return T(def);
            const TextureParam<T> p = value<T>(o[key]);
            if (!p.isConstant()) o[key].fail("bilerp corners are values, not textures");
            return p.value;
        };
        result = add(BilerpTexture<T>{mapping2D(o, textureFromWorld), corner("v00", 0),
                                      corner("v01", 1), corner("v10", 0), corner("v11", 1)});
    } else if (type == "image") {
        ImageTexture<T> t;
        const JsonValue file = o["file"];
        const ColorEncoding encoding =
            o.has("encoding") ? pbrt::parseEncoding(o["encoding"].string(),
                                                    o["encoding"].ctx.loc(o["encoding"].pointer))
                              : ColorEncoding{};  // sRGB: 8-bit images are stored so
        t.mapping = mapping2D(o, textureFromWorld);
        t.filter = filterOf(o);
        t.wrap = wrapOf(o);
        t.scale = o.number("scale", 1);
        t.invert = o.boolean("invert", false);
        t.image = image(file, encoding);
        result = add(std::move(t));
    } else if constexpr (isFloat<T>) {
        const Mapping3D m{textureFromWorld};
        if (type == "fbm" || type == "wrinkled") {
            const int octaves = int(o.integer("octaves", 8, 0, 30));
            const float roughness = o.number("roughness", 0.5f);
            result = type == "fbm" ? add(FbmTexture{m, octaves, roughness})
                                   : add(WrinkledTexture{m, octaves, roughness});
        } else if (type == "windy") {
            result = add(WindyTexture{m});
        } else {
            o["type"].fail("unknown texture type '" + type + "' (known: " + kTypes + ")");
        }
    } else {
        o["type"].fail("unknown texture type '" + type + "' (known: " + kTypes +
                       "; fbm, wrinkled and windy are float textures)");
    }
    if (checked_.insert(name).second) o.warnUnknownKeys();
    return result;
}

}  // namespace pm
