#include "io/scene_json.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <sstream>
#include <string_view>
#include <utility>

#include "core/error.h"
#include "core/sampling.h"
#include "io/image_cache.h"
#include "io/json_locations.h"
#include "io/json_reader.h"
#include "io/json_textures.h"
#include "io/json_transform.h"
#include "io/obj_loader.h"
#include "io/pbrt/image_texture.h"
#include "io/pbrt/shapes.h"
#include "io/pbrt/spectrum.h"
#include "io/ply_reader.h"
#include "scene/coordinate_limit.h"

namespace pm {
namespace {

using json = nlohmann::ordered_json;

/// The enum value named by a string field: "unknown <what> 'x' (known: a, b)" otherwise.
template <class E>
E oneOf(const JsonValue& v, const char* what,
        std::initializer_list<std::pair<const char*, E>> names) {
    std::string name = v.string();
    std::string known;
    for (const auto& [n, e] : names) {
        if (name == n) return e;
        known += known.empty() ? n : std::string(", ") + n;
    }
    v.fail("unknown " + std::string(what) + " '" + name + "' (known: " + known + ")");
}

// ---- Syntax check: nlohmann's SAX parser reports the byte offset of every error -------------

/// Accepts everything and remembers the first error with its offset. Run before building the
/// tree because json::parse reports number overflow (1e999) without a position.
struct SyntaxChecker : json::json_sax_t {
    size_t position = 0;
    std::string message;
    bool overflow = false;

    bool null() override { return true; }
    bool boolean(bool) override { return true; }
    bool number_integer(number_integer_t) override { return true; }
    bool number_unsigned(number_unsigned_t) override { return true; }
    bool number_float(number_float_t, const string_t&) override { return true; }
    bool string(string_t&) override { return true; }
    bool binary(binary_t&) override { return true; }
    bool start_object(std::size_t) override { return true; }
    bool key(string_t&) override { return true; }
    bool end_object() override { return true; }
    bool start_array(std::size_t) override { return true; }
    bool end_array() override { return true; }
    bool parse_error(std::size_t pos, const std::string&,
                     const nlohmann::detail::exception& e) override {
        position = pos;
        overflow = e.id == 406;
        // Drop nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 2: "
        // prefix: the place is reported in our own format.
        std::string what = e.what();
        size_t start = what.find("] ");
        start = start == std::string::npos ? 0 : start + 2;
        if (what.compare(start, 14, "parse error at") == 0) {
            size_t colon = what.find(": ", start);
            if (colon != std::string::npos) start = colon + 2;
        }
        message = what.substr(start);
        return false;
    }
};

/// No scene nests deeper than a few levels; JsonLocations recurses once per level and keeps a
/// pointer per value, so 100000 nested '[' would overflow the stack and take O(depth²) memory.
constexpr int kMaxJsonDepth = 100;

/// The first '[' or '{' nested deeper than kMaxJsonDepth, outside strings; npos if none.
size_t tooDeep(std::string_view text) {
    int depth = 0;
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '"') {
            for (++i; i < text.size() && text[i] != '"'; i += text[i] == '\\' ? 2 : 1) {
            }
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxJsonDepth) return i;
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return std::string_view::npos;
}

void checkSyntax(std::string_view text, const std::string& fileName) {
    if (size_t at = tooDeep(text); at != std::string_view::npos) {
        // Only the text before `at` is indexed: it nests at most kMaxJsonDepth deep.
        TextPosition p = JsonLocations(text.substr(0, at)).position(at);
        throw Error(FileLoc{fileName, p.line, p.column},
                    "invalid JSON: arrays and objects nested too deeply (more than " +
                        std::to_string(kMaxJsonDepth) + " levels)");
    }
    SyntaxChecker checker;
    if (json::sax_parse(text, &checker)) return;
    // `position` counts the characters read: the last one read is at position - 1. Point at
    // the last non-blank character read, or at the start of an overflowing number.
    size_t at = std::min(checker.position > 0 ? checker.position - 1 : 0, text.size());
    auto blank = [&](size_t i) { return i >= text.size() || std::isspace((unsigned char)text[i]); };
    while (at > 0 && blank(at)) --at;
    if (checker.overflow)
        while (at > 0 && std::strchr("0123456789+-.eE", text[at - 1])) --at;
    TextPosition p = JsonLocations(text).position(at);  // stops indexing at the error
    throw Error(FileLoc{fileName, p.line, p.column}, "invalid JSON: " + checker.message);
}

// ---- Checks shared by several kinds ---------------------------------------------------------

/// A parallelogram with (numerically) zero area: parallel or zero edges.
bool degenerate(Vec3 e1, Vec3 e2) {
    return !(length(cross(e1, e2)) > 1e-6f * length(e1) * length(e2));
}

/// The render block's "filter": a name ("gaussian") with pbrt-v4's defaults, or an object with
/// a "type" and pbrt-v4's parameters ("radius" as one number or [x, y]).
PixelFilterDesc pixelFilterOf(const JsonValue& v) {
    auto typeOf = [](const JsonValue& name) {
        const std::optional<PixelFilterType> t = pixelFilterType(name.string());
        if (!t)
            name.fail("unknown pixel filter '" + name.string() + "' (known: " + pixelFilterNames() +
                      ")");
        return *t;
    };
    if (v.node.is_string()) return PixelFilterDesc::defaults(typeOf(v));
    JsonObject o(v);
    PixelFilterDesc f = PixelFilterDesc::defaults(typeOf(o["type"]));
    if (o.has("radius")) {
        JsonValue r = o["radius"];
        if (r.node.is_array()) {
            r.arraySize(2);
            f.radius = {r[0].number(), r[1].number()};
        } else {
            f.radius = {r.number(), r.number()};
        }
    }
    f.sigma = o.number("sigma", f.sigma);
    f.b = o.number("B", f.b);
    f.c = o.number("C", f.c);
    f.tau = o.number("tau", f.tau);
    if (std::string problem = pixelFilterProblem(f); !problem.empty()) {
        // At the offending value where the file gives it.
        for (const auto& [prefix, key] : {std::pair{"xradius", "radius"},
                                          {"yradius", "radius"},
                                          {"sigma", "sigma"},
                                          {"tau", "tau"},
                                          {"B", "B"}})
            if (problem.rfind(prefix, 0) == 0 && o.has(key)) o[key].fail(problem);
        o.fail(problem);
    }
    o.warnUnknownKeys();
    return f;
}

Vec3 unitDirection(const JsonValue& v) {
    // Of any scale: [0, -1e30, 0] is straight down, not a zero vector Embree aborts on.
    Vec3 d = normalizeAnyScale(v.vec3());
    if (!(lengthSquared(d) > 0)) v.fail("direction must not be zero");
    return d;
}

constexpr float kMaxFloat = std::numeric_limits<float>::max();

float positive(const JsonValue& v) {
    float x = v.number();
    if (!(x > 0)) v.fail("must be > 0, got " + v.node.dump());
    return x;
}

/// A length in the scene (a radius, a focal distance): > 0 and within the coordinate limit.
float sceneLength(const JsonValue& v) {
    v.coordinate();  // refuses a length beyond the limit, at v
    return positive(v);
}

/// Refuses shapes beyond the coordinate limit (`why`): at the object's "transform" if it has
/// one, since the transform put them there, else at the object.
[[noreturn]] void failBeyondLimit(const JsonObject& o, const std::string& why) {
    if (o.has("transform")) o["transform"].fail("after this transform, " + why);
    o.fail(why);
}

/// Refuses the parallelogram of a quad or an area light at `o` if a vertex lies beyond the
/// coordinate limit: before degenerate() squares its edges into a misleading "zero area".
/// (Edges are offsets: each may reach 2e17 across a scene of ±1e17.)
void requireWithinLimit(const JsonObject& o, const TriangleMesh& parallelogram) {
    if (auto why = coordinateLimitProblem(std::span(&parallelogram, 1), {})) o.fail(*why);
}

/// A colour of a pbrt-style material: three numbers in [0, 1], one for all three, or the name
/// of a colour texture.
RGBParam colour(const JsonValue& v, JsonTextures& textures) {
    if (v.node.is_number()) {
        const float x = v.number();
        if (x < 0 || x > 1) v.fail("must be in [0, 1], got " + v.node.dump());
        return RGB(x);
    }
    return textures.colour(v);
}

/// A number in [lo, hi] (the range as the message says it), or the name of a float texture.
FloatParam numberOrTexture(const JsonValue& v, float lo, float hi, const char* range,
                           JsonTextures& textures) {
    if (v.node.is_string()) return textures.number(v, lo, hi);
    const float x = v.number();
    if (!(x >= lo && x <= hi)) v.fail(std::string("must be ") + range + ", got " + v.node.dump());
    return x;
}

/// pbrt-v4's default conductor, copper (its "metal-Cu-eta" and "metal-Cu-k").
const struct {
    RGB eta, k;
} kCopper = {*pbrt::namedSpectrumRgb("metal-Cu-eta"), *pbrt::namedSpectrumRgb("metal-Cu-k")};

/// A conductor's "eta" or "k": a number (>= 0; > 0 for eta), three, the name of one of
/// pbrt-v4's metal spectra ("metal-Au-eta"), or the name of a colour texture.
RGBParam metalSpectrum(const JsonValue& v, const char* which, JsonTextures& textures) {
    if (v.node.is_string()) {
        const std::string name = v.string();
        if (!name.starts_with("metal-")) return textures.colour(v, kMaxFloat);
        if (std::optional<RGB> rgb = pbrt::namedSpectrumRgb(name);
            rgb && name.starts_with("metal-") && name.ends_with(std::string("-") + which))
            return *rgb;
        v.fail("unknown " + std::string(which) + " spectrum '" + name +
               "' (known: " + pbrt::namedMetalList(which) + ")");
    }
    const bool isEta = std::string_view(which) == "eta";
    auto check = [&](const JsonValue& x, float f) {
        if (isEta ? !(f > 0) : !(f >= 0))
            x.fail(std::string("must be ") + (isEta ? "> 0" : ">= 0") + ", got " + x.node.dump());
        return f;
    };
    if (v.node.is_number()) return RGB(check(v, v.number()));
    const Vec3 c = v.vec3();
    for (int i = 0; i < 3; ++i) check(v[static_cast<size_t>(i)], c[i]);
    return RGB(c.x, c.y, c.z);
}

/// A dielectric's "eta": a number > 0, or the name of one of pbrt-v4's glass spectra.
float glassIndex(const JsonValue& v) {
    if (v.node.is_string()) {
        const std::string name = v.string();
        if (std::optional<float> eta = pbrt::namedGlassIndex(name)) return *eta;
        v.fail("unknown glass spectrum '" + name + "' (known: " + pbrt::namedGlassList() + ")");
    }
    return positive(v);
}

/// pbrt's "roughness" (both), "uroughness", "vroughness" (>= 0, or float textures), after
/// `prefix` (a coated conductor's "interface." and "conductor."), and "remaproughness".
Roughness roughness(const JsonObject& o, JsonTextures& textures, const std::string& prefix = "") {
    auto read = [&](const char* name, FloatParam fallback) {
        const std::string key = prefix + name;
        if (!o.has(key)) return fallback;
        return numberOrTexture(o[key], 0, kMaxFloat, ">= 0", textures);
    };
    const FloatParam both = read("roughness", FloatParam(0));
    Roughness r;
    r.u = read("uroughness", both);
    r.v = read("vroughness", both);
    r.remap = o.boolean("remaproughness", true);
    return r;
}

/// pbrt-v4's conductor keys after `prefix` ("conductor." in a coated conductor): "eta" and "k"
/// (copper), or "reflectance" (never prefixed, as in pbrt-v4), and the roughness keys; each
/// may name a texture.
ConductorModel conductor(const JsonObject& o, JsonTextures& textures, const std::string& prefix) {
    ConductorModel c;
    const std::string eta = prefix + "eta", k = prefix + "k";
    if (o.has("reflectance")) {
        c.reflectance = colour(o["reflectance"], textures);
        for (const std::string& unused : {eta, k})
            if (o.has(unused))
                o[unused].fail("a conductor takes 'reflectance' or '" + eta + "' and '" + k +
                               "', not both");
    } else {
        c.eta = o.has(eta) ? metalSpectrum(o[eta], "eta", textures) : kCopper.eta;
        c.k = o.has(k) ? metalSpectrum(o[k], "k", textures) : kCopper.k;
    }
    c.roughness = roughness(o, textures, prefix);
    return c;
}

/// The coat of a coateddiffuse ("eta", "roughness"...) or coatedconductor ("interface.eta",
/// "interface.roughness"...) and the slab's "thickness" (0.01), "albedo" (0), "g" (0),
/// "maxdepth" (10) and "nsamples" (1), as pbrt-v4 names them; thickness, albedo, g and the
/// roughness may name textures.
CoatModel coat(const JsonObject& o, JsonTextures& textures, const std::string& prefix) {
    CoatModel c;
    if (o.has(prefix + "eta")) c.eta = glassIndex(o[prefix + "eta"]);
    c.roughness = roughness(o, textures, prefix);
    if (o.has("thickness"))
        c.thickness = numberOrTexture(o["thickness"], 0, kMaxFloat, ">= 0", textures);
    if (o.has("albedo")) c.albedo = colour(o["albedo"], textures);
    if (o.has("g")) {
        // A texture's g is clamped into (-1, 1) at each hit (Material::addLobes).
        JsonValue v = o["g"];
        if (v.node.is_string()) {
            c.g = textures.number(v, -1, 1);
        } else {
            c.g = v.number();
            if (!(c.g.value > -1 && c.g.value < 1))
                v.fail("must be in (-1, 1), got " + v.node.dump());
        }
    }
    c.maxDepth = static_cast<int>(o.integer("maxdepth", c.maxDepth, 1, 1 << 16));
    c.nSamples = static_cast<int>(o.integer("nsamples", c.nSamples, 1, 1 << 16));
    return c;
}

/// A mesh shape's optional "transform", applied to every mesh it loads (pbrt's transformMesh:
/// normals by the inverse transpose, winding swapped by a mirroring transform).
std::optional<pbrt::Transform> transformOf(const JsonObject& o) {
    if (!o.has("transform")) return std::nullopt;
    return jsonTransform(o["transform"]);
}

void place(TriangleMesh& mesh, const std::optional<pbrt::Transform>& t) {
    if (t) pbrt::transformMesh(mesh, *t);
}

/// Quads and spheres are written where they go: "transform" is refused, not ignored.
void refuseTransform(const JsonObject& o, const char* how) {
    if (o.has("transform"))
        o["transform"].fail(std::string("takes no transform (only mesh, obj, ply and instance "
                                        "shapes do): ") +
                            how);
}

/// The names in a table, for "(known: a, b, c)".
template <typename Table>
std::string known(const Table& table) {
    std::string out;
    for (const auto& [name, fn] : table) out += (out.empty() ? "" : ", ") + std::string(name);
    return out;
}

// ---- The parser ----------------------------------------------------------------------------

class SceneParser {
  public:
    SceneParser(std::filesystem::path baseDir, std::vector<std::string>* warnings)
        : baseDir_(std::move(baseDir)), warnings_(warnings) {}

    SceneDescription parse(const JsonValue& rootValue);

  private:
    void camera(const JsonObject& o);
    void render(const JsonObject& o);
    /// The top-level "media": each name's medium.
    void media(const JsonObject& o);
    /// Index of the medium a string names; throws if it is not defined.
    int mediumOf(const JsonValue& v) const;
    /// A shape's "interior" and "exterior" (default: the camera's medium) on the shapes its
    /// reader just added; warns if a mesh with a medium inside is not closed.
    void shapeMedia(const JsonObject& o, size_t firstMesh, size_t firstSphere);
    void material(const JsonObject& o, const std::string& name);
    void quad(const JsonObject& o);
    void sphere(const JsonObject& o);
    void mesh(const JsonObject& o);
    void obj(const JsonObject& o);
    void ply(const JsonObject& o);
    /// The textures of an MTL material's maps (the OBJ named by fileValue); errors there.
    void objMaps(Material& m, const ObjMaps& maps, const JsonValue& fileValue);
    std::pair<RGBParam, FloatParam> objMap(const JsonValue& fileValue, const std::string& material,
                                           const char* what, const ObjMap& map, bool colour);
    void instance(const JsonObject& o);
    /// The top-level "objects": each name's shapes, kept until an instance places them.
    void objects(const JsonObject& o);
    void pointLight(const JsonObject& o);
    void spotLight(const JsonObject& o);
    void areaLight(const JsonObject& o);
    void environmentLight(const JsonObject& o);
    void directionalLight(const JsonObject& o);

    /// Index of the material the shape names; throws if it is not defined.
    int materialOf(const JsonObject& shape) const;
    /// Checks d + s + t <= 1 per channel (Jensen's) and adds the material.
    int addMaterial(Material m, const FileLoc& loc, const std::string& title);
    /// The mixes' component names to indices, once every material is read; a name that is
    /// not defined, or a mix containing itself, fails at the name.
    void resolveMixes();
    void warnIfDark(const JsonObject& o, RGB power, const char* what) const;
    /// What `load` makes of the file `fileValue` names, relative to the scene file's
    /// directory; a loader's error is reported at `fileValue`.
    template <typename Load>
    auto loadFile(const JsonValue& fileValue, Load load);

    using Reader = void (SceneParser::*)(const JsonObject&);
    /// One explicit table per family (design.md): type name -> reader.
    static const std::pair<std::string_view, Reader> kShapes[6], kLights[5];
    /// A shape's optional "emission" (radiance) and "two_sided": the shapes its reader just
    /// added, from meshes[firstMesh] and spheres[firstSphere] on, become area lights.
    void shapeEmission(const JsonObject& o, size_t firstMesh, size_t firstSphere);
    /// A shape's optional "alpha" (a number in [0, 1] or a float texture): the cut-out of the
    /// shapes its reader just added.
    void shapeAlpha(const JsonObject& o, size_t firstMesh, size_t firstSphere);
    template <typename Table>
    void dispatch(const JsonValue& list, const char* family, const Table& table);

    std::filesystem::path baseDir_;
    std::vector<std::string>* warnings_;
    SceneDescription desc_;
    ImageCache images_;
    std::optional<JsonTextures> textures_;  ///< the top-level "textures", read on demand
    std::map<std::string, int> materialIndex_;
    struct PendingMix {
        int index = -1;  ///< the mix's material
        std::array<std::pair<std::string, FileLoc>, 2> names;
        std::string title;
    };
    std::vector<PendingMix> pendingMixes_;
    std::map<std::string, int> mediumIndex_;
    struct ObjectDefinition {
        Prototype prototype;
        FileLoc loc;
        int index = -1;  ///< into desc_.prototypes once instanced
    };
    std::map<std::string, ObjectDefinition> objects_;
    /// The object whose shapes are being read (they go to desc_.meshes and spheres meanwhile).
    std::optional<std::string> inObject_;
};

const std::pair<std::string_view, SceneParser::Reader> SceneParser::kShapes[6] = {
    {"quad", &SceneParser::quad}, {"sphere", &SceneParser::sphere},
    {"mesh", &SceneParser::mesh}, {"obj", &SceneParser::obj},
    {"ply", &SceneParser::ply},   {"instance", &SceneParser::instance}};
const std::pair<std::string_view, SceneParser::Reader> SceneParser::kLights[5] = {
    {"point", &SceneParser::pointLight},
    {"spot", &SceneParser::spotLight},
    {"area", &SceneParser::areaLight},
    {"directional", &SceneParser::directionalLight},
    {"environment", &SceneParser::environmentLight}};

SceneDescription SceneParser::parse(const JsonValue& rootValue) {
    JsonObject root(rootValue, "the scene");
    if (root.has("media")) media(JsonObject(root["media"]));
    camera(JsonObject(root["camera"]));
    if (root.has("render")) render(JsonObject(root["render"]));
    textures_.emplace(root.has("textures") ? std::optional<JsonObject>(JsonObject(root["textures"]))
                                           : std::nullopt,
                      baseDir_, desc_.textures, images_, desc_.inputs);
    if (root.has("materials")) {
        JsonObject materials(root["materials"]);
        for (const std::string& name : materials.keys()) {
            JsonValue v = materials[name];
            material(JsonObject(v, "material '" + name + "'"), name);
        }
        resolveMixes();
    }
    if (root.has("objects")) objects(JsonObject(root["objects"]));
    dispatch(root["shapes"], "shapes", kShapes);
    for (const auto& [name, def] : objects_)
        if (def.index < 0 && warnings_)
            root.self().ctx.warn(def.loc, "object '" + name + "' is never instanced");
    if (desc_.meshes.empty() && desc_.spheres.empty() && desc_.instances.empty())
        root.fail("no shapes: there is nothing for the light to fall on");
    dispatch(root["lights"], "lights", kLights);
    if (!desc_.emits()) root.fail("no lights: there is nothing to render");
    textures_->warnUnused();
    root.warnUnknownKeys();
    return std::move(desc_);
}

template <typename Table>
void SceneParser::dispatch(const JsonValue& list, const char* family, const Table& table) {
    const size_t n = list.arraySize(-1);
    for (size_t i = 0; i < n; ++i) {
        JsonObject o(list[i]);
        std::string type = o["type"].string();
        o.setTitle(o.title() + " (" + type + ")");
        auto it = std::find_if(std::begin(table), std::end(table),
                               [&](const auto& entry) { return entry.first == type; });
        if (it == std::end(table))
            o["type"].fail("unknown " + std::string(family).substr(0, std::strlen(family) - 1) +
                           " type '" + type + "' (known: " + known(table) + ")");
        const size_t meshes = desc_.meshes.size(), spheres = desc_.spheres.size();
        (this->*(it->second))(o);
        if (std::string_view(family) == "shapes") {
            // Each number may be within the limit and their sum or transform not.
            if (auto why = coordinateLimitProblem(std::span(desc_.meshes).subspan(meshes),
                                                  std::span(desc_.spheres).subspan(spheres)))
                failBeyondLimit(o, *why);
            shapeMedia(o, meshes, spheres);
            shapeEmission(o, meshes, spheres);
            shapeAlpha(o, meshes, spheres);
        } else {
            // A light is in the camera's medium unless it says otherwise.
            desc_.lightMedia.resize(desc_.lights.size(),
                                    o.has("medium") ? mediumOf(o["medium"]) : desc_.cameraMedium);
        }
        o.warnUnknownKeys();
    }
}

void SceneParser::camera(const JsonObject& o) {
    CameraDesc& c = desc_.camera;
    c.position = o["position"].point();
    c.lookAt = o["look_at"].point();
    Vec3 view = c.lookAt - c.position;
    if (!(lengthSquared(view) > 0)) o["look_at"].fail("must differ from camera.position");
    if (o.has("up")) c.up = o["up"].vec3();
    if (!(length(cross(normalize(view), normalizeAnyScale(c.up))) > 1e-4f))
        (o.has("up") ? o["up"] : o["look_at"])
            .fail("'up' must not be zero or parallel to the view direction");
    if (o.has("fov")) {
        c.fovDeg = o["fov"].number();
        if (!(c.fovDeg > 0 && c.fovDeg < 180))
            o["fov"].fail("must be in (0, 180) degrees, got " + o["fov"].node.dump());
    }
    c.width = static_cast<int>(o.integer("width", c.width, 1, 16384));
    c.height = static_cast<int>(o.integer("height", c.height, 1, 16384));
    if (o.has("lens_radius")) {
        JsonValue v = o["lens_radius"];
        c.lensRadius = v.coordinate();
        if (!(c.lensRadius >= 0)) v.fail("must be >= 0, got " + v.node.dump());
    }
    if (o.has("focal_distance")) c.focalDistance = sceneLength(o["focal_distance"]);
    if (o.has("medium")) desc_.cameraMedium = mediumOf(o["medium"]);
    o.warnUnknownKeys();
}

void SceneParser::media(const JsonObject& o) {
    for (const std::string& name : o.keys()) {
        JsonObject m(o[name], "medium '" + name + "'");
        if (name.empty()) m.fail("a medium name must not be empty");
        const std::string type = m.has("type") ? m["type"].string() : "homogeneous";
        if (type != "homogeneous" && type != "grid")
            m["type"].fail("unknown medium type '" + type + "' (known: homogeneous, grid)");
        const float scale = m.has("scale") ? m["scale"].number() : 1.0f;
        if (!(scale >= 0)) m["scale"].fail("must be >= 0, got " + m["scale"].node.dump());
        const RGB sigmaA = (m.has("sigma_a") ? m["sigma_a"].nonNegativeRgb() : RGB(0.0f)) * scale;
        const RGB sigmaS = (m.has("sigma_s") ? m["sigma_s"].nonNegativeRgb() : RGB(0.0f)) * scale;
        const float g = m.has("g") ? m["g"].number() : 0.0f;
        if (!(g > -1 && g < 1))
            m["g"].fail("must be in (-1, 1) (the Henyey-Greenstein asymmetry), got " +
                        m["g"].node.dump());
        Medium medium = [&] {
            if (type == "homogeneous")
                return Medium::homogeneous(
                    sigmaA, sigmaS, g, m.has("emission") ? m["emission"].nonNegativeRgb() : RGB());
            // A density grid over the box [p0, p1] of the world: σ = density · (σa, σs).
            JsonValue res = m["resolution"];
            res.arraySize(3);
            int n[3];
            for (int a = 0; a < 3; ++a) n[a] = static_cast<int>(res[a].integer(1, 4096));
            const size_t count = size_t(n[0]) * size_t(n[1]) * size_t(n[2]);
            JsonValue density = m["density"];
            if (density.arraySize(-1) != count)
                density.fail("expected " + std::to_string(count) + " values (resolution " +
                             std::to_string(n[0]) + " × " + std::to_string(n[1]) + " × " +
                             std::to_string(n[2]) + "), got " +
                             std::to_string(density.node.size()));
            std::vector<float> values(count);
            for (size_t i = 0; i < count; ++i) {
                values[i] = density[i].number();
                if (!(values[i] >= 0)) density[i].fail("must be >= 0");
            }
            Bounds3 box;
            box.lo = m["p0"].vec3();
            box.hi = m["p1"].vec3();
            for (int a = 0; a < 3; ++a)
                if (!(box.lo[a] < box.hi[a])) m["p1"].fail("must exceed p0 on every axis");
            return Medium::densityGrid(VoxelGrid<float>(n[0], n[1], n[2], std::move(values)),
                                       sigmaA, sigmaS, g, box, Affine3());
        }();
        medium.name = name;
        mediumIndex_[name] = static_cast<int>(desc_.media.size());
        desc_.media.push_back(std::move(medium));
        m.warnUnknownKeys();
    }
}

int SceneParser::mediumOf(const JsonValue& v) const {
    const std::string name = v.string();
    auto it = mediumIndex_.find(name);
    if (it == mediumIndex_.end()) {
        std::string defined;
        for (const auto& [n, i] : mediumIndex_) defined += (defined.empty() ? "" : ", ") + n;
        v.fail("undefined medium '" + name + "'" +
               (defined.empty() ? " (no media are defined)" : " (defined: " + defined + ")"));
    }
    return it->second;
}

void SceneParser::shapeMedia(const JsonObject& o, size_t firstMesh, size_t firstSphere) {
    if (!o.has("interior") && !o.has("exterior")) return;
    if (inObject_)
        (o.has("interior") ? o["interior"] : o["exterior"])
            .fail("shapes inside object '" + *inObject_ +
                  "' cannot bound media (instances are no medium boundaries)");
    MediumInterface mi{o.has("interior") ? mediumOf(o["interior"]) : desc_.cameraMedium,
                       o.has("exterior") ? mediumOf(o["exterior"]) : desc_.cameraMedium};
    for (size_t i = firstMesh; i < desc_.meshes.size(); ++i) {
        desc_.meshes[i].media = mi;
        if (mi.isTransition() && mi.inside >= 0 && !isClosed(desc_.meshes[i]) && warnings_)
            o.self().ctx.warn(o.loc(), o.title() +
                                           ": the shape has a medium inside but is not closed: "
                                           "rays through its open edges enter or leave the "
                                           "medium unseen");
    }
    for (size_t i = firstSphere; i < desc_.spheres.size(); ++i) desc_.spheres[i].media = mi;
}

void SceneParser::render(const JsonObject& o) {
    RenderSettings& r = desc_.render;
    constexpr int64_t kMaxPhotons = int64_t(1) << 31;
    r.photons = o.integer("photons", r.photons, 0, kMaxPhotons);
    r.causticPhotons = o.integer("caustic_photons", r.causticPhotons, 0, kMaxPhotons);
    r.k = static_cast<int>(o.integer("k", r.k, 1, 100000));
    if (o.has("max_radius")) r.maxRadius = positive(o["max_radius"]);
    if (o.has("caustic_k")) r.causticK = static_cast<int>(o["caustic_k"].integer(1, 100000));
    if (o.has("caustic_max_radius")) r.causticMaxRadius = positive(o["caustic_max_radius"]);
    if (o.has("caustic_filter"))
        r.causticFilter = oneOf<EstimateFilter>(o["caustic_filter"], "filter",
                                                {{"box", EstimateFilter::Box},
                                                 {"cone", EstimateFilter::Cone},
                                                 {"gaussian", EstimateFilter::Gaussian}});
    if (o.has("filter")) r.filter = pixelFilterOf(o["filter"]);
    r.spp = static_cast<int>(o.integer("spp", r.spp, 1, 1 << 20));
    if (o.has("gather_rays"))
        r.gatherRays = static_cast<int>(o.integer("gather_rays", 0, 0, 1 << 20));
    r.gatherBounces = static_cast<int>(o.integer("gather_bounces", r.gatherBounces, 0, 16));
    if (o.has("integrator")) {
        r.integrator = oneOf<Integrator>(o["integrator"], "integrator",
                                         {{"photonmap", Integrator::PhotonMap},
                                          {"path", Integrator::Path},
                                          {"light", Integrator::Light},
                                          {"sppm", Integrator::Sppm}});
    } else {
        // Settings that the photon mapper reads and SPPM, the default, does not ask for the
        // photon mapper, as the same command-line options do (render/render_options.h).
        constexpr std::array kPhotonMapperKeys{"photons",
                                               "caustic_photons",
                                               "k",
                                               "max_radius",
                                               "caustic_k",
                                               "caustic_max_radius",
                                               "caustic_filter",
                                               "spp",
                                               "gather_rays",
                                               "gather_bounces",
                                               "mode",
                                               "precompute_irradiance",
                                               "gather_importance",
                                               "volume_estimate"};
        for (const char* key : kPhotonMapperKeys)
            if (o.has(key)) r.integrator = Integrator::PhotonMap;
    }
    if (o.has("mode"))
        r.mode = oneOf<RenderMode>(o["mode"], "mode",
                                   {{"full", RenderMode::Full}, {"photons", RenderMode::Photons}});
    r.projectionMaps = o.boolean("projection_maps", r.projectionMaps);
    r.projectionResolution =
        static_cast<int>(o.integer("projection_resolution", r.projectionResolution, 1, 4096));
    r.maxDepth = static_cast<int>(o.integer("max_depth", r.maxDepth, 1, 1 << 16));
    r.seed = static_cast<uint64_t>(
        o.integer("seed", static_cast<int64_t>(r.seed), 0, std::numeric_limits<int64_t>::max()));
    r.exposure = o.number("exposure", r.exposure);
    r.precomputeIrradiance = o.boolean("precompute_irradiance", r.precomputeIrradiance);
    r.discCoverage = o.boolean("disc_coverage", r.discCoverage);
    r.gatherImportance = o.boolean("gather_importance", r.gatherImportance);
    if (o.has("guide_emission")) r.guideEmission = o.boolean("guide_emission", false);
    if (o.has("volume_estimate"))
        r.volumeEstimate = oneOf<VolumeEstimate>(
            o["volume_estimate"], "volume estimate",
            {{"beam", VolumeEstimate::Beam}, {"collision", VolumeEstimate::Collision}});
    if (o.has("passes")) r.passes = static_cast<int>(o.integer("passes", 1, 1, 1 << 30));
    r.photonsPerPass = o.integer("photons_per_pass", r.photonsPerPass, 1, kMaxPhotons);
    if (o.has("initial_radius")) r.initialRadius = positive(o["initial_radius"]);
    if (o.has("alpha")) {
        JsonValue v = o["alpha"];
        r.alpha = v.number();
        if (!(r.alpha > 0 && r.alpha < 1)) v.fail("must be in (0, 1), got " + v.node.dump());
    }
    o.warnUnknownKeys();
}

void SceneParser::material(const JsonObject& o, const std::string& name) {
    if (name.empty()) o.fail("a material name must not be empty");
    const std::string type = o.has("type") ? o["type"].string() : "jensen";
    Material m;
    m.name = name;
    if (type == "jensen") {
        // A coefficient is three numbers in [0, 1] or the name of a colour texture.
        JensenModel j;
        if (o.has("diffuse")) j.diffuse = textures_->colour(o["diffuse"]);
        if (o.has("specular")) j.specular = textures_->colour(o["specular"]);
        if (o.has("transmission")) j.transmission = textures_->colour(o["transmission"]);
        j.ior = o.has("ior") ? positive(o["ior"]) : 1.5f;
        if (o.has("glossy")) j.glossy = textures_->colour(o["glossy"]);
        if (o.has("exponent")) {
            JsonValue v = o["exponent"];
            j.exponent =
                v.node.is_string() ? textures_->number(v, 0, kMaxFloat) : FloatParam(positive(v));
        }
        m.model = j;
    } else if (type == "diffuse") {
        JensenModel j;
        j.diffuse = o.has("reflectance") ? colour(o["reflectance"], *textures_) : RGB(0.5f);
        m.model = j;
    } else if (type == "conductor") {
        m.model = conductor(o, *textures_, "");
    } else if (type == "dielectric") {
        DielectricModel d;
        d.eta = o.has("eta") ? glassIndex(o["eta"]) : 1.5f;
        d.roughness = roughness(o, *textures_);
        m.model = d;
    } else if (type == "thindielectric") {
        m.model = ThinDielectricModel{o.has("eta") ? glassIndex(o["eta"]) : 1.5f};
    } else if (type == "coateddiffuse") {
        CoatedDiffuseModel c{coat(o, *textures_, "")};
        if (o.has("reflectance")) c.reflectance = colour(o["reflectance"], *textures_);
        m.model = c;
    } else if (type == "coatedconductor") {
        m.model = CoatedConductorModel{coat(o, *textures_, "interface."),
                                       conductor(o, *textures_, "conductor.")};
    } else if (type == "diffusetransmission") {
        DiffuseTransmissionModel d;
        if (o.has("reflectance")) d.reflectance = colour(o["reflectance"], *textures_);
        if (o.has("transmittance")) d.transmittance = colour(o["transmittance"], *textures_);
        if (o.has("scale")) {
            JsonValue v = o["scale"];
            d.scale = v.number();
            if (!(d.scale >= 0)) v.fail("must be >= 0, got " + v.node.dump());
        }
        m.model = d;
    } else if (type == "mix") {
        MixModel mix;
        JsonValue list = o["materials"];
        list.arraySize(2);
        PendingMix pending{static_cast<int>(desc_.materials.size()), {}, o.title()};
        for (size_t i = 0; i < 2; ++i)
            pending.names[i] = {list[i].string(), list[i].ctx.loc(list[i].pointer)};
        if (o.has("amount"))
            mix.amount = numberOrTexture(o["amount"], 0, 1, "in [0, 1]", *textures_);
        m.model = mix;
        pendingMixes_.push_back(std::move(pending));
    } else {
        o["type"].fail("unknown material type '" + type +
                       "' (known: jensen, diffuse, conductor, dielectric, thindielectric, "
                       "diffusetransmission, coateddiffuse, coatedconductor, mix)");
    }
    // Any surface may bend its shading normal.
    if (o.has("displacement"))
        m.displacement = textures_->number(o["displacement"], -kMaxFloat, kMaxFloat);
    if (o.has("normal_map")) m.normalMap = textures_->normalMap(o["normal_map"]);
    o.warnUnknownKeys();
    addMaterial(std::move(m), o.loc(), o.title());
}

void SceneParser::resolveMixes() {
    for (const PendingMix& p : pendingMixes_) {
        MixModel& mix = std::get<MixModel>(desc_.materials[static_cast<size_t>(p.index)].model);
        for (size_t i = 0; i < 2; ++i) {
            auto it = materialIndex_.find(p.names[i].first);
            if (it == materialIndex_.end())
                throw Error(p.names[i].second, p.title + ": undefined material '" +
                                                   p.names[i].first + "' in 'materials'");
            mix.materials[i] = it->second;
        }
    }
    // A mix that contains itself, directly or through others, would never resolve.
    for (const PendingMix& p : pendingMixes_) {
        std::vector<int> stack{p.index};
        std::vector<char> seen(desc_.materials.size(), 0);
        while (!stack.empty()) {
            const int i = stack.back();
            stack.pop_back();
            const auto* mix = std::get_if<MixModel>(&desc_.materials[static_cast<size_t>(i)].model);
            if (!mix) continue;
            for (int next : mix->materials) {
                if (next == p.index)
                    throw Error(p.names[0].second, p.title + ": the mix contains itself");
                if (!seen[static_cast<size_t>(next)]) {
                    seen[static_cast<size_t>(next)] = 1;
                    stack.push_back(next);
                }
            }
        }
    }
}

int SceneParser::addMaterial(Material m, const FileLoc& loc, const std::string& title) {
    static const char* kChannels[] = {"red", "green", "blue"};
    // Textured coefficients are checked at each hit (Material::addLobes scales the four down
    // where they exceed 1); the constant ones here.
    auto constant = [](const RGBParam& p, int c) { return p.isConstant() ? p.value[c] : 0.0f; };
    const JensenModel* j = m.jensen();
    for (int c = 0; j && c < 3; ++c) {
        float sum = constant(j->diffuse, c) + constant(j->specular, c) +
                    constant(j->transmission, c) + constant(j->glossy, c);
        // A little slack so that e.g. 0.7 + 0.3 written in decimal is accepted.
        if (sum > 1.0f + 1e-5f) {
            std::ostringstream msg;
            msg << title << ": diffuse + specular + transmission + glossy = " << sum
                << " > 1 in the " << kChannels[c]
                << " channel (a surface cannot reflect more than it receives)";
            throw Error(loc, msg.str());
        }
    }
    int index = static_cast<int>(desc_.materials.size());
    materialIndex_[m.name] = index;
    desc_.materials.push_back(std::move(m));
    return index;
}

int SceneParser::materialOf(const JsonObject& shape) const {
    JsonValue v = shape["material"];
    std::string name = v.string();
    if (name == "none") return -1;  // only a medium boundary (TriangleMesh::material)
    auto it = materialIndex_.find(name);
    if (it == materialIndex_.end()) {
        std::string defined;
        for (const auto& [n, i] : materialIndex_) defined += (defined.empty() ? "" : ", ") + n;
        v.fail("undefined material '" + name + "'" +
               (defined.empty() ? " (no materials are defined)" : " (defined: " + defined + ")"));
    }
    return it->second;
}

// ---- Shapes --------------------------------------------------------------------------------

void SceneParser::quad(const JsonObject& o) {
    refuseTransform(o, "write its corner and edges where it goes, or use a mesh");
    Vec3 corner = o["corner"].point(), e1 = o["edge1"].vec3(), e2 = o["edge2"].vec3();
    TriangleMesh quad = makeQuad(corner, e1, e2, materialOf(o));
    requireWithinLimit(o, quad);
    if (degenerate(e1, e2)) o.fail("degenerate quad: edge1 and edge2 span zero area");
    desc_.meshes.push_back(std::move(quad));
}

void SceneParser::sphere(const JsonObject& o) {
    refuseTransform(o, "place it with center and radius");
    Sphere s;
    s.center = o["center"].point();
    s.radius = sceneLength(o["radius"]);
    s.material = materialOf(o);
    desc_.spheres.push_back(s);
}

void SceneParser::mesh(const JsonObject& o) {
    TriangleMesh m;
    JsonValue vertices = o["vertices"];
    const size_t nv = vertices.arraySize(-1);
    if (nv < 3) vertices.fail("a mesh needs at least 3 vertices, got " + std::to_string(nv));
    for (size_t i = 0; i < nv; ++i) m.positions.push_back(vertices[i].point());
    JsonValue triangles = o["triangles"];
    const size_t nt = triangles.arraySize(-1);
    if (nt == 0) triangles.fail("a mesh needs at least one triangle");
    for (size_t t = 0; t < nt; ++t) {
        JsonValue tri = triangles[t];
        tri.arraySize(3);
        std::array<uint32_t, 3> idx;
        for (int k = 0; k < 3; ++k) {
            int64_t i = tri[k].integer(0, std::numeric_limits<int32_t>::max());
            if (i >= static_cast<int64_t>(nv))
                tri[k].fail("vertex index " + std::to_string(i) + " out of range (the mesh has " +
                            std::to_string(nv) + " vertices)");
            idx[k] = static_cast<uint32_t>(i);
        }
        m.triangles.push_back(idx);
    }
    if (o.has("normals")) {
        JsonValue normals = o["normals"];
        if (normals.arraySize(-1) != nv)
            normals.fail("expected one normal per vertex (" + std::to_string(nv) + "), got " +
                         std::to_string(normals.node.size()));
        for (size_t i = 0; i < nv; ++i) m.normals.push_back(unitDirection(normals[i]));
    }
    if (o.has("uvs")) {
        JsonValue uvs = o["uvs"];
        if (uvs.arraySize(-1) != nv)
            uvs.fail("expected one (u, v) per vertex (" + std::to_string(nv) + "), got " +
                     std::to_string(uvs.node.size()));
        for (size_t i = 0; i < nv; ++i) {
            JsonValue uv = uvs[i];
            uv.arraySize(2);
            m.uvs.push_back({uv[0].number(), uv[1].number()});
        }
    }
    m.material = materialOf(o);
    place(m, transformOf(o));
    desc_.meshes.push_back(std::move(m));
}

template <typename Load>
auto SceneParser::loadFile(const JsonValue& fileValue, Load load) {
    const std::filesystem::path path = baseDir_ / fileValue.string();
    try {
        auto loaded = load(path);
        desc_.inputs.push_back(path);
        return loaded;
    } catch (const Error& e) {
        fileValue.fail(e.what());
    }
}

void SceneParser::obj(const JsonObject& o) {
    JsonValue fileValue = o["file"];
    const std::string file = fileValue.string();
    const bool choose = o.has("material");
    const int chosen = choose ? materialOf(o) : -1;  // -1 when chosen: "none"
    const std::optional<pbrt::Transform> transform = transformOf(o);
    ObjModel model = loadFile(
        fileValue, [this](const std::filesystem::path& p) { return loadObj(p, warnings_); });
    desc_.inputs.insert(desc_.inputs.end(), model.materialLibraries.begin(),
                        model.materialLibraries.end());
    for (TriangleMesh& mesh : model.meshes) {
        place(mesh, transform);
        // Ke makes the MTL material's faces an area light (unless the shape sets "emission").
        const RGB ke = mesh.material >= 0 ? model.emission[mesh.material] : RGB(0.0f);
        if (choose) {
            mesh.material = chosen;
        } else if (mesh.material < 0) {
            // No (known) MTL material: the mesh still loads, grey, with a warning.
            if (warnings_)
                o.self().ctx.warn(fileValue.ctx.loc(fileValue.pointer),
                                  o.title() + ": '" + file +
                                      "' has faces without an MTL material: they get a grey "
                                      "diffuse 0.5 (set \"material\" to choose)");
            JensenModel greyModel;
            greyModel.diffuse = RGB(0.5f);
            Material grey{file + ":<default>", greyModel};
            auto it = materialIndex_.find(grey.name);
            mesh.material =
                it != materialIndex_.end()
                    ? it->second
                    : addMaterial(grey, fileValue.ctx.loc(fileValue.pointer), o.title());
        } else {
            // MTL materials become "<file>:<name>", shared by every shape loading the file.
            const ObjMaps& maps = model.maps[size_t(mesh.material)];
            Material m = model.materials[mesh.material];
            m.name = file + ":" + m.name;
            if (!maps.d.file.empty())
                mesh.alpha = objMap(fileValue, m.name, "map_d", maps.d, false).second;
            auto it = materialIndex_.find(m.name);
            if (it == materialIndex_.end()) objMaps(m, maps, fileValue);
            mesh.material = it != materialIndex_.end()
                                ? it->second
                                : addMaterial(m, fileValue.ctx.loc(fileValue.pointer),
                                              o.title() + ": material '" + m.name +
                                                  "' from the MTL file (set \"material\" to "
                                                  "override it)");
        }
        if (!ke.isBlack() && !o.has("emission") && inObject_) {
            if (warnings_)
                o.self().ctx.warn(fileValue.ctx.loc(fileValue.pointer),
                                  o.title() + ": the Ke of '" + file + "' inside object '" +
                                      *inObject_ + "' is ignored (instances are no lights)");
        } else if (!ke.isBlack() && !o.has("emission") && mesh.material >= 0) {
            try {
                desc_.lights.push_back(Light::meshArea(mesh, ke, false));
            } catch (const Error& e) {
                fileValue.fail(e.message());
            }
            mesh.emitter = static_cast<int>(desc_.lights.size() - 1);
        }
        desc_.meshes.push_back(std::move(mesh));
    }
}

std::pair<RGBParam, FloatParam> SceneParser::objMap(const JsonValue& fileValue,
                                                    const std::string& material, const char* what,
                                                    const ObjMap& map, bool colour) {
    // Colour maps are sRGB-encoded (8- and 16-bit files), the others linear data.
    ColorEncoding encoding;
    encoding.kind = colour ? ColorEncoding::Kind::Srgb : ColorEncoding::Kind::Linear;
    const WrapMode wrap = map.clamp ? WrapMode::Clamp : WrapMode::Repeat;
    try {
        if (colour)
            return {textures_->imageColour(map.file, encoding, wrap, map.scale, map.offset), {}};
        return {
            {},
            textures_->imageNumber(map.file, encoding, wrap, map.scale, map.offset, map.factor)};
    } catch (const Error& e) {
        fileValue.fail("material '" + material + "': " + what + ": " + e.what());
    }
}

void SceneParser::objMaps(Material& m, const ObjMaps& maps, const JsonValue& fileValue) {
    // A map replaces its colour (Kd, Ks: as most OBJ importers read them), scales its number
    // (Ns, d, the bump multiplier: the MTL specification's rule).
    // OBJ materials are Jensen's (obj_loader.cpp): the maps replace its coefficients.
    JensenModel& j = std::get<JensenModel>(m.model);
    if (!maps.kd.file.empty()) j.diffuse = objMap(fileValue, m.name, "map_Kd", maps.kd, true).first;
    if (!maps.ks.file.empty()) {
        const RGBParam ks = objMap(fileValue, m.name, "map_Ks", maps.ks, true).first;
        if (!j.glossy.value.isBlack())
            j.glossy = ks;
        else if (!j.specular.value.isBlack())
            j.specular = ks;
    }
    if (!maps.ns.file.empty())
        j.exponent = objMap(fileValue, m.name, "map_Ns", maps.ns, false).second;
    if (!maps.bump.file.empty())
        m.displacement = objMap(fileValue, m.name, "bump", maps.bump, false).second;
    if (!maps.norm.file.empty()) {
        try {
            m.normalMap = textures_->normalMap(maps.norm.file);
        } catch (const Error& e) {
            fileValue.fail("material '" + m.name + "': norm: " + e.what());
        }
    }
}

void SceneParser::ply(const JsonObject& o) {
    const int mat = materialOf(o);
    const std::optional<pbrt::Transform> transform = transformOf(o);
    TriangleMesh mesh =
        loadFile(o["file"], [](const std::filesystem::path& p) { return readPly(p); });
    mesh.material = mat;
    place(mesh, transform);
    desc_.meshes.push_back(std::move(mesh));
}

void SceneParser::objects(const JsonObject& o) {
    for (const std::string& name : o.keys()) {
        JsonValue list = o[name];
        if (name.empty()) list.fail("an object name must not be empty");
        if (list.arraySize(-1) == 0) list.fail("object '" + name + "' has no shapes");
        // Its shapes are read as the scene's, then moved out: the readers stay as they are.
        std::vector<TriangleMesh> meshes = std::exchange(desc_.meshes, {});
        std::vector<Sphere> spheres = std::exchange(desc_.spheres, {});
        inObject_ = name;
        dispatch(list, "shapes", kShapes);
        inObject_.reset();
        ObjectDefinition& def = objects_[name];
        def.prototype = {name, std::move(desc_.meshes), std::move(desc_.spheres)};
        def.loc = list.ctx.loc(list.pointer);
        desc_.meshes = std::move(meshes);
        desc_.spheres = std::move(spheres);
    }
}

void SceneParser::instance(const JsonObject& o) {
    if (inObject_)
        o.fail("an instance inside object '" + *inObject_ + "': objects cannot be nested");
    JsonValue nameValue = o["object"];
    const std::string name = nameValue.string();
    auto it = objects_.find(name);
    if (it == objects_.end()) {
        std::string defined;
        for (const auto& [n, def] : objects_) defined += (defined.empty() ? "" : ", ") + n;
        nameValue.fail(
            "undefined object '" + name + "'" +
            (defined.empty() ? " (no objects are defined)" : " (defined: " + defined + ")"));
    }
    if (o.has("emission")) o["emission"].fail("an instance cannot emit (instances are no lights)");
    const pbrt::Transform t = transformOf(o).value_or(pbrt::Transform());
    ObjectDefinition& def = it->second;
    // The object becomes a prototype at its first instance: Embree keeps its shapes once.
    if (def.index < 0) {
        def.index = static_cast<int>(desc_.prototypes.size());
        desc_.prototypes.push_back(std::move(def.prototype));
    }
    // The box the Scene places it by (Scene::Scene), so that the two checks agree.
    const Bounds3 box = transformBounds(t.affine(), boundsOf(desc_.prototypes[size_t(def.index)]));
    if (auto why = coordinateLimitProblem(box, "the object's")) failBeyondLimit(o, *why);
    // The Scene refuses a transform that takes the scene's rays too far out in the object's
    // space, or Embree cannot invert (Scene::checkInstanceTransforms): at the transform.
    const JsonValue placed = o.has("transform") ? o["transform"] : o.self();
    desc_.instances.push_back({def.index, t.affine(), placed.ctx.loc(placed.pointer)});
}

// ---- Lights --------------------------------------------------------------------------------

void SceneParser::warnIfDark(const JsonObject& o, RGB power, const char* what) const {
    if (power.isBlack() && warnings_)
        o.self().ctx.warn(o.loc(), o.title() + ": " + what + " is zero: the light emits nothing");
}

void SceneParser::pointLight(const JsonObject& o) {
    RGB power = o["power"].nonNegativeRgb();
    warnIfDark(o, power, "power");
    desc_.lights.push_back(Light::point(o["position"].point(), power));
}

void SceneParser::spotLight(const JsonObject& o) {
    Vec3 position = o["position"].point();
    Vec3 direction = unitDirection(o["direction"]);
    float angle = o["angle"].number();
    if (!(angle > 0 && angle <= 180))
        o["angle"].fail("the half-angle must be in (0, 180] degrees, got " +
                        o["angle"].node.dump());
    float falloff = 0;
    if (o.has("falloff")) {
        falloff = o["falloff"].number();
        if (!(falloff >= 0 && falloff <= angle))
            o["falloff"].fail("the falloff must be in [0, angle] degrees, got " +
                              o["falloff"].node.dump());
    }
    RGB power = o["power"].nonNegativeRgb();
    warnIfDark(o, power, "power");
    desc_.lights.push_back(Light::spot(position, direction, angle, power, falloff));
}

void SceneParser::areaLight(const JsonObject& o) {
    Vec3 corner = o["corner"].point(), e1 = o["edge1"].vec3(), e2 = o["edge2"].vec3();
    requireWithinLimit(o, makeQuad(corner, e1, e2, -1));  // the Scene's geometry of the light
    if (degenerate(e1, e2)) o.fail("zero-area light: edge1 and edge2 span zero area");
    if (o.has("power") == o.has("radiance"))
        o.fail("needs exactly one of 'power' (W) or 'radiance' (W/(m² sr))");
    RGB power;
    if (o.has("power")) {
        power = o["power"].nonNegativeRgb();
    } else {
        // A one-sided Lambertian emitter: Φ = π · A · L.
        power = o["radiance"].nonNegativeRgb() * (kPi * length(cross(e1, e2)));
    }
    warnIfDark(o, power, "power");
    desc_.lights.push_back(Light::area(corner, e1, e2, power));
}

void SceneParser::shapeEmission(const JsonObject& o, size_t firstMesh, size_t firstSphere) {
    if (!o.has("emission")) {
        if (o.has("two_sided")) o["two_sided"].fail("'two_sided' needs 'emission'");
        return;
    }
    if (inObject_)
        o["emission"].fail("shapes inside object '" + *inObject_ +
                           "' cannot emit (instances are no lights): make the emitter a shape "
                           "of the scene");
    RGB radiance = o["emission"].nonNegativeRgb();
    warnIfDark(o, radiance, "emission");
    if (o.has("material") && o["material"].string() == "none")
        o["emission"].fail("a shape of material 'none' is no surface and cannot emit");
    const bool twoSided = o.has("two_sided") && o["two_sided"].boolean();
    for (size_t i = firstMesh; i < desc_.meshes.size(); ++i) {
        TriangleMesh& m = desc_.meshes[i];
        try {
            desc_.lights.push_back(Light::meshArea(m, radiance, twoSided));
        } catch (const Error& e) {
            o.fail(e.message());
        }
        m.emitter = static_cast<int>(desc_.lights.size() - 1);
        // An emitter lights its outside (both sides if two-sided: the exterior stands for both).
        desc_.lightMedia.resize(desc_.lights.size(),
                                m.media.isTransition() ? m.media.outside : desc_.cameraMedium);
    }
    for (size_t i = firstSphere; i < desc_.spheres.size(); ++i) {
        if (twoSided) o["two_sided"].fail("a sphere emits outward only");
        desc_.lights.push_back(Light::sphereArea(desc_.spheres[i], radiance));
        desc_.spheres[i].emitter = static_cast<int>(desc_.lights.size() - 1);
        const MediumInterface& mi = desc_.spheres[i].media;
        desc_.lightMedia.resize(desc_.lights.size(),
                                mi.isTransition() ? mi.outside : desc_.cameraMedium);
    }
}

void SceneParser::shapeAlpha(const JsonObject& o, size_t firstMesh, size_t firstSphere) {
    if (!o.has("alpha")) return;
    if (o["type"].string() == "instance")
        o["alpha"].fail("give the alpha to the object's shapes (an instance has none of its own)");
    const FloatParam alpha = textures_->number(o["alpha"], 0, 1);
    for (size_t i = firstMesh; i < desc_.meshes.size(); ++i) desc_.meshes[i].alpha = alpha;
    for (size_t i = firstSphere; i < desc_.spheres.size(); ++i) desc_.spheres[i].alpha = alpha;
}

void SceneParser::environmentLight(const JsonObject& o) {
    for (const Light& l : desc_.lights)
        if (l.type() == LightType::Environment) o.fail("only one environment light is allowed");
    if (!o.has("file")) {
        for (const char* key : {"rotate", "mapping", "scale"})
            if (o.has(key)) o[key].fail(std::string("'") + key + "' needs 'file'");
        RGB radiance = o["radiance"].nonNegativeRgb();
        warnIfDark(o, radiance, "radiance");
        desc_.lights.push_back(Light::environment(radiance));
        return;
    }
    if (o.has("radiance")) o["radiance"].fail("give either 'radiance' or 'file', not both");
    JsonValue fileValue = o["file"];
    EnvironmentMapping mapping = EnvironmentMapping::Equirectangular;
    if (o.has("mapping")) {
        JsonValue m = o["mapping"];
        const std::string name = m.string();
        if (name == "equal-area")
            mapping = EnvironmentMapping::EqualArea;
        else if (name != "equirectangular")
            m.fail("unknown mapping '" + name + "' (known: equirectangular, equal-area)");
    }
    RGB scale(1.0f);
    if (o.has("scale")) {
        JsonValue v = o["scale"];
        scale = v.node.is_array() ? v.nonNegativeRgb() : RGB(v.number());
        if (!(scale.r >= 0 && scale.g >= 0 && scale.b >= 0)) v.fail("the scale must be >= 0");
    }
    Affine3 rotation;
    if (o.has("rotate")) rotation = jsonRotation(o["rotate"]).affine();
    std::shared_ptr<const EnvironmentMap> map =
        loadFile(fileValue, [&](const std::filesystem::path& path) {
            Image image = pbrt::readImageFile(path, pbrt::kLightImageEncoding);
            for (RGB& px : image.pixels) px = px * scale;
            try {
                return std::make_shared<const EnvironmentMap>(std::move(image), mapping, rotation);
            } catch (const Error& e) {
                throw Error(FileLoc{path.string()}, e.message());
            }
        });
    warnIfDark(o, map->integral(), "the image's radiance");
    desc_.lights.push_back(Light::environment(std::move(map)));
}

void SceneParser::directionalLight(const JsonObject& o) {
    Vec3 direction = unitDirection(o["direction"]);
    RGB irradiance = o["irradiance"].nonNegativeRgb();
    warnIfDark(o, irradiance, "irradiance");
    desc_.lights.push_back(Light::directional(direction, irradiance));
}

}  // namespace

SceneDescription parseScene(std::string_view text, const std::string& fileName,
                            const std::filesystem::path& baseDir,
                            std::vector<std::string>* warnings) {
    checkSyntax(text, fileName);
    const json doc = json::parse(text);
    const JsonLocations locations(text);
    if (const auto& dup = locations.duplicate())
        throw Error(FileLoc{fileName, dup->second.line, dup->second.column},
                    "duplicate key '" + dup->key + "' (first at " +
                        std::to_string(dup->first.line) + ":" + std::to_string(dup->first.column) +
                        "); a key may appear once");
    const JsonContext ctx(fileName, locations, warnings);
    SceneDescription desc = SceneParser(baseDir, warnings).parse(JsonValue{ctx, doc, "", ""});
    desc.source = fileName;
    return desc;
}

SceneDescription loadScene(const std::filesystem::path& file, std::vector<std::string>* warnings) {
    // A directory opens as a stream that reads nothing, which would pass for an empty file.
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
        throw Error(FileLoc{file.string()}, "cannot open scene file: it is a directory");
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw Error(FileLoc{file.string()},
                    "cannot open scene file: " + std::string(std::strerror(errno)));
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw Error(FileLoc{file.string()}, "cannot read scene file");
    std::filesystem::path dir = file.parent_path();
    SceneDescription desc =
        parseScene(text.str(), file.string(), dir.empty() ? "." : dir, warnings);
    desc.inputs.insert(desc.inputs.begin(), file);
    return desc;
}

}  // namespace pm
