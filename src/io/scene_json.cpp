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
#include "io/pbrt/shapes.h"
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
    /// Checks d + s + t <= 1 per channel and adds the material.
    int addMaterial(Material m, const FileLoc& loc, const std::string& title);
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
    }
    if (root.has("objects")) objects(JsonObject(root["objects"]));
    dispatch(root["shapes"], "shapes", kShapes);
    for (const auto& [name, def] : objects_)
        if (def.index < 0 && warnings_)
            root.self().ctx.warn(def.loc, "object '" + name + "' is never instanced");
    if (desc_.meshes.empty() && desc_.spheres.empty() && desc_.instances.empty())
        root.fail("no shapes: there is nothing for the light to fall on");
    dispatch(root["lights"], "lights", kLights);
    if (desc_.lights.empty()) root.fail("no lights: there is nothing to render");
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
            shapeEmission(o, meshes, spheres);
            shapeAlpha(o, meshes, spheres);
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
    o.warnUnknownKeys();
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
    r.spp = static_cast<int>(o.integer("spp", r.spp, 1, 1 << 20));
    r.gatherRays = static_cast<int>(o.integer("gather_rays", r.gatherRays, 0, 1 << 20));
    if (o.has("integrator"))
        r.integrator = oneOf<Integrator>(o["integrator"], "integrator",
                                         {{"photonmap", Integrator::PhotonMap},
                                          {"path", Integrator::Path},
                                          {"light", Integrator::Light},
                                          {"sppm", Integrator::Sppm}});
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
    r.gatherImportance = o.boolean("gather_importance", r.gatherImportance);
    r.guideEmission = o.boolean("guide_emission", r.guideEmission);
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
    Material m;
    m.name = name;
    // A coefficient is three numbers in [0, 1] or the name of a colour texture.
    if (o.has("diffuse")) m.diffuse = textures_->colour(o["diffuse"]);
    if (o.has("specular")) m.specular = textures_->colour(o["specular"]);
    if (o.has("transmission")) m.transmission = textures_->colour(o["transmission"]);
    m.ior = o.has("ior") ? positive(o["ior"]) : 1.5f;
    if (o.has("glossy")) m.glossy = textures_->colour(o["glossy"]);
    if (o.has("exponent")) {
        JsonValue v = o["exponent"];
        m.exponent =
            v.node.is_string() ? textures_->number(v, 0, kMaxFloat) : FloatParam(positive(v));
    }
    if (o.has("displacement"))
        m.displacement = textures_->number(o["displacement"], -kMaxFloat, kMaxFloat);
    if (o.has("normal_map")) m.normalMap = textures_->normalMap(o["normal_map"]);
    o.warnUnknownKeys();
    addMaterial(std::move(m), o.loc(), o.title());
}

int SceneParser::addMaterial(Material m, const FileLoc& loc, const std::string& title) {
    static const char* kChannels[] = {"red", "green", "blue"};
    // Textured coefficients are checked at each hit (Material::addLobes scales the four down
    // where they exceed 1); the constant ones here.
    auto constant = [](const RGBParam& p, int c) { return p.isConstant() ? p.value[c] : 0.0f; };
    for (int c = 0; c < 3; ++c) {
        float sum = constant(m.diffuse, c) + constant(m.specular, c) + constant(m.transmission, c) +
                    constant(m.glossy, c);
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
    const int chosen = o.has("material") ? materialOf(o) : -1;
    const std::optional<pbrt::Transform> transform = transformOf(o);
    ObjModel model = loadFile(
        fileValue, [this](const std::filesystem::path& p) { return loadObj(p, warnings_); });
    desc_.inputs.insert(desc_.inputs.end(), model.materialLibraries.begin(),
                        model.materialLibraries.end());
    for (TriangleMesh& mesh : model.meshes) {
        place(mesh, transform);
        // Ke makes the MTL material's faces an area light (unless the shape sets "emission").
        const RGB ke = mesh.material >= 0 ? model.emission[mesh.material] : RGB(0.0f);
        if (chosen >= 0) {
            mesh.material = chosen;
        } else if (mesh.material < 0) {
            // No (known) MTL material: the mesh still loads, grey, with a warning.
            if (warnings_)
                o.self().ctx.warn(fileValue.ctx.loc(fileValue.pointer),
                                  o.title() + ": '" + file +
                                      "' has faces without an MTL material: they get a grey "
                                      "diffuse 0.5 (set \"material\" to choose)");
            Material grey;
            grey.name = file + ":<default>";
            grey.diffuse = RGB(0.5f);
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
        } else if (!ke.isBlack() && !o.has("emission")) {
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
    if (!maps.kd.file.empty()) m.diffuse = objMap(fileValue, m.name, "map_Kd", maps.kd, true).first;
    if (!maps.ks.file.empty()) {
        const RGBParam ks = objMap(fileValue, m.name, "map_Ks", maps.ks, true).first;
        if (!m.glossy.value.isBlack())
            m.glossy = ks;
        else if (!m.specular.value.isBlack())
            m.specular = ks;
    }
    if (!maps.ns.file.empty())
        m.exponent = objMap(fileValue, m.name, "map_Ns", maps.ns, false).second;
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
    RGB power = o["power"].nonNegativeRgb();
    warnIfDark(o, power, "power");
    desc_.lights.push_back(Light::spot(position, direction, angle, power));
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
    const bool twoSided = o.has("two_sided") && o["two_sided"].boolean();
    for (size_t i = firstMesh; i < desc_.meshes.size(); ++i) {
        TriangleMesh& m = desc_.meshes[i];
        try {
            desc_.lights.push_back(Light::meshArea(m, radiance, twoSided));
        } catch (const Error& e) {
            o.fail(e.message());
        }
        m.emitter = static_cast<int>(desc_.lights.size() - 1);
    }
    for (size_t i = firstSphere; i < desc_.spheres.size(); ++i) {
        if (twoSided) o["two_sided"].fail("a sphere emits outward only");
        desc_.lights.push_back(Light::sphereArea(desc_.spheres[i], radiance));
        desc_.spheres[i].emitter = static_cast<int>(desc_.lights.size() - 1);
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
    RGB radiance = o["radiance"].nonNegativeRgb();
    warnIfDark(o, radiance, "radiance");
    desc_.lights.push_back(Light::environment(radiance));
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
