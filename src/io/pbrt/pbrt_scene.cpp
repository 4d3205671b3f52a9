#include "io/pbrt/pbrt_scene.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "core/error.h"
#include "core/sphere_mapping.h"
#include "io/pbrt/diagnostics.h"
#include "io/pbrt/image_texture.h"
#include "io/pbrt/materials.h"
#include "io/pbrt/media.h"
#include "io/pbrt/parameters.h"
#include "io/pbrt/shapes.h"
#include "io/pbrt/tokenizer.h"
#include "io/pbrt/transform.h"
#include "scene/coordinate_limit.h"

namespace pm {
namespace {

namespace fs = std::filesystem;
using namespace pm::pbrt;

/// The tokens of a file and of everything it includes: a stack of tokenizers.
class TokenStream : public TokenSource {
  public:
    void push(std::string text, const std::string& fileName, const fs::path& dir) {
        if (files_.empty()) mainDir_ = currentDir_ = dir;
        File file{nullptr, dir, canonical(fileName)};
        file.tokens = std::make_unique<Tokenizer>(std::move(text), fileName);
        files_.push_back(std::move(file));
    }
    /// Include / Import (resolve()); refuses cycles.
    void include(const std::string& path, const FileLoc& loc) {
        fs::path full = resolve(path);
        std::string key = canonical(full.string());
        for (const File& f : files_)
            if (f.key == key) {
                std::string chain;
                for (const File& g : files_) chain += g.tokens->fileName() + " includes ";
                throw Error(loc, "Include cycle: " + chain + full.string());
            }
        std::string text = readSceneText(full.string(), loc);
        fs::path dir = full.parent_path();
        push(std::move(text), full.string(), dir.empty() ? "." : dir);
    }
    std::optional<Token> next() override {
        if (!peeked_) fetch();
        currentDir_ = peekedDir_;
        return std::exchange(peeked_, std::nullopt);
    }
    const Token* peek() override {
        if (!peeked_) fetch();
        return peeked_ ? &*peeked_ : nullptr;
    }
    /// Relative to the file of the token read last (the directive's, even when a peek has
    /// already left that file), else to the main file's directory, where pbrt-v4 looks. Every
    /// file a scene reads is resolved here, so each is recorded as one of its inputs.
    fs::path resolve(const std::string& path) {
        fs::path p(path);
        if (!p.is_absolute()) {
            fs::path here = currentDir_ / p, main = mainDir_ / p;
            std::error_code ec;
            p = fs::exists(here, ec) || !fs::exists(main, ec) ? here : main;
        }
        inputs_.push_back(p);
        return p;
    }
    /// The files resolve() gave, in order (SceneDescription::inputs).
    std::vector<fs::path> takeInputs() { return std::move(inputs_); }

  private:
    static std::string canonical(const std::string& p) {
        std::error_code ec;
        fs::path c = fs::weakly_canonical(fs::absolute(p), ec);
        return ec ? p : c.string();
    }
    void fetch() {
        while (!files_.empty()) {
            if ((peeked_ = files_.back().tokens->next())) {
                peekedDir_ = files_.back().dir;
                return;
            }
            files_.pop_back();
        }
    }
    struct File {
        std::unique_ptr<Tokenizer> tokens;
        fs::path dir;
        std::string key;
    };
    std::vector<File> files_;
    std::optional<Token> peeked_;
    fs::path peekedDir_, currentDir_, mainDir_;
    std::vector<fs::path> inputs_;
};

/// An AreaLightSource "diffuse" in force.
struct AreaEmission {
    RGB radiance;                        ///< L · scale, or the scale of `image`
    std::shared_ptr<const Image> image;  ///< "filename": radiance over the shape's uv
    float power = -1;
    bool twoSided = false;
    FileLoc loc;
};

constexpr int kInterface = -2;  ///< the "material" of shapes that are no surface
constexpr int kDefaultMaterial = -1;

struct GraphicsState {
    Transform ctm;
    bool reverseOrientation = false;
    int material = kDefaultMaterial;
    std::optional<AreaEmission> emission;
    /// MediumInterface "inside" "outside": medium names, "" for none.
    std::string insideMedium, outsideMedium;
    FileLoc mediumLoc;
};

/// Medium names used by a shape, the camera or a light, resolved once the file is read
/// (pbrt-v4 resolves them after parsing too, so a medium may be defined after its use).
struct MediumUse {
    enum Kind { Mesh, Sphere, Camera, Light } kind;
    size_t index;
    std::string inside, outside;
    FileLoc loc;
};

/// Shapes between ObjectBegin and ObjectEnd, in pbrt's world space before the instance
/// transform; moved into SceneDescription::prototypes at the first ObjectInstance.
struct ObjectDefinition {
    std::vector<TriangleMesh> meshes;
    std::vector<Sphere> spheres;
    int prototype = -1;  ///< index into SceneDescription::prototypes once instanced
};

class PbrtParser {
  public:
    PbrtParser(std::vector<std::string>* warnings, bool strict) : diag_(warnings, strict) {
        textures_.set = &desc_.textures;
        textures_.images = &images_;
    }

    SceneDescription parse(TokenStream& tokens);

  private:
    Token expect(TokenKind kind, const char* what, const Token& directive);
    std::string stringArg(const Token& directive);
    double numberArg(const Token& directive);
    ParameterDictionary params() { return ParameterDictionary(parseParameters(*tokens_), diag_); }
    void requireWorld(const Token& d, bool inWorld);

    void directive(const Token& d);
    void transformDirective(const Token& d);
    void camera(const Token& d);
    void film(const Token& d);
    void sampler(const Token& d);
    void pixelFilter(const Token& d);
    void integrator(const Token& d);
    void material(const Token& d, const std::string& type, const ParameterDictionary& p,
                  const std::string& name);
    void lightSource(const Token& d);
    void areaLightSource(const Token& d);
    void environment(const Token& d, const ParameterDictionary& p, RGB scale);
    /// pbrt-v4's "illuminance" normalisation of an equal-area image (in the light's space).
    double upperHemisphereIlluminance(const Image& image) const;
    /// The orthogonal map from a light's space to our world for the CTM at the light.
    Affine3 lightRotation(const Transform& ctm, const FileLoc& loc) const;
    void shape(const Token& d);
    void objectInstance(const Token& d);

    int materialIndex();
    /// Any material's `displacement` (a float texture) and `normalmap` (an image file).
    void bumpAndNormalMap(Material& m, const ParameterDictionary& p);
    /// World-space (pbrt) geometry into the scene, or into the object being defined.
    void addGeometry(ShapeGeometry g, const FileLoc& loc);
    /// pbrt's world into ours: the handedness mirror (see camera()).
    void emitMesh(TriangleMesh mesh);
    void emitSphere(Sphere s);
    /// Records the MediumInterface in force for what was just added (MediumUse).
    void useMedia(MediumUse::Kind kind, size_t index, const FileLoc& loc);
    void makeNamedMedium(const Token& d);
    /// Names into indices (desc_.media) at the end of the file; warns about open shapes
    /// with a medium inside.
    void resolveMedia();
    Vec3 ours(Vec3 p) const { return mirror_.point(p); }
    Vec3 oursDir(Vec3 v) const { return mirror_.vector(v); }

    Diagnostics diag_;
    TokenStream* tokens_ = nullptr;
    SceneDescription desc_;
    GraphicsState state_;
    struct Pushed {
        GraphicsState state;
        char kind;  ///< 'A'ttribute, 'T'ransform, 'O'bject
        FileLoc loc;
    };
    std::vector<Pushed> stack_;
    std::map<std::string, Transform> namedCoordinateSystems_;
    std::map<std::string, int> namedMaterials_;
    std::map<std::string, int> namedMedia_;
    std::vector<Transform> mediumCtm_;  ///< per medium: the CTM at its MakeNamedMedium
    std::vector<MediumUse> mediumUses_;
    std::map<std::string, ObjectDefinition> objects_;
    std::optional<std::string> currentObject_;
    ImageCache images_;
    Textures textures_;
    int defaultMaterial_ = -1;
    bool inWorld_ = false;
    /// pbrt is left-handed (camera +x is the image's right, +y up, +z forward); ours is
    /// right-handed. Mirroring x makes a right-handed camera frame of pbrt's, so the image is
    /// pbrt's; a camera transform that already swaps handedness needs no mirror.
    Transform mirror_ = Transform::scale({-1, 1, 1});
    int filmWidth_ = 1280, filmHeight_ = 720;  // pbrt's defaults
};

Token PbrtParser::expect(TokenKind kind, const char* what, const Token& d) {
    std::optional<Token> t = tokens_->next();
    if (!t)
        throw Error(d.loc,
                    d.text + ": expected " + std::string(what) + ", got the end of the file");
    if (t->kind != kind)
        throw Error(t->loc, d.text + ": expected " + std::string(what) + ", got '" + t->text + "'");
    return *t;
}

std::string PbrtParser::stringArg(const Token& d) {
    return expect(TokenKind::String, "a quoted string", d).text;
}

double PbrtParser::numberArg(const Token& d) {
    Token t = expect(TokenKind::Word, "a number", d);
    char* end = nullptr;
    double v = std::strtod(t.text.c_str(), &end);
    if (end == t.text.c_str() || *end != '\0' || !std::isfinite(v))
        throw Error(t.loc, d.text + ": expected a number, got '" + t.text + "'");
    return v;
}

void PbrtParser::requireWorld(const Token& d, bool inWorld) {
    if (inWorld && !inWorld_) throw Error(d.loc, d.text + " is only allowed after WorldBegin");
    if (!inWorld && inWorld_) throw Error(d.loc, d.text + " is not allowed after WorldBegin");
}

SceneDescription PbrtParser::parse(TokenStream& tokens) {
    tokens_ = &tokens;
    // pbrt-v4's filter and path length when the file names none (every integrator's maxdepth
    // defaults to 5).
    desc_.render.filter = PixelFilterDesc::defaults(PixelFilterType::Gaussian);
    desc_.render.maxDepth = 5;
    while (std::optional<Token> t = tokens.next()) {
        if (t->kind != TokenKind::Word)
            throw Error(t->loc, "expected a directive, got " + (t->kind == TokenKind::String
                                                                    ? "\"" + t->text + "\""
                                                                    : "'" + t->text + "'"));
        directive(*t);
    }
    for (const Pushed& p : stack_)
        diag_.ignored(p.loc, std::string(p.kind == 'A'   ? "AttributeBegin"
                                         : p.kind == 'T' ? "TransformBegin"
                                                         : "ObjectBegin") +
                                 " has no matching end");
    if (!inWorld_)
        throw Error(
            "no WorldBegin: the file describes no scene (Camera, then WorldBegin, then shapes and "
            "lights)");
    if (desc_.meshes.empty() && desc_.spheres.empty() && desc_.instances.empty())
        throw Error("no shapes: there is nothing for the light to fall on");
    if (!desc_.emits()) throw Error("no lights: there is nothing to render");
    resolveMedia();
    desc_.camera.width = filmWidth_;
    desc_.camera.height = filmHeight_;
    return std::move(desc_);
}

void PbrtParser::directive(const Token& d) {
    const std::string& n = d.text;
    static const std::set<std::string> kTransforms = {
        "Identity",         "Translate",         "Scale",     "Rotate",         "LookAt",
        "CoordinateSystem", "CoordSysTransform", "Transform", "ConcatTransform"};
    if (kTransforms.count(n)) {
        transformDirective(d);
    } else if (n == "ReverseOrientation") {
        state_.reverseOrientation = !state_.reverseOrientation;
    } else if (n == "AttributeBegin" || n == "TransformBegin") {
        stack_.push_back({state_, n[0], d.loc});
    } else if (n == "AttributeEnd" || n == "TransformEnd") {
        if (stack_.empty() || stack_.back().kind == 'O')
            throw Error(d.loc, n + " without a matching " + n.substr(0, n.size() - 3) + "Begin");
        if (stack_.back().kind != n[0])
            throw Error(d.loc,
                        n + " closes the " +
                            (stack_.back().kind == 'A' ? "AttributeBegin" : "TransformBegin") +
                            " at " + stack_.back().loc.str());
        if (n[0] == 'A')
            state_ = stack_.back().state;
        else
            state_.ctm = stack_.back().state.ctm;
        stack_.pop_back();
    } else if (n == "ObjectBegin") {
        requireWorld(d, true);
        std::string name = stringArg(d);
        if (currentObject_)
            throw Error(d.loc, "ObjectBegin inside the definition of \"" + *currentObject_ + "\"");
        if (objects_.count(name)) throw Error(d.loc, "object \"" + name + "\" is defined twice");
        stack_.push_back({state_, 'O', d.loc});
        objects_[name];
        currentObject_ = name;
    } else if (n == "ObjectEnd") {
        if (!currentObject_) throw Error(d.loc, "ObjectEnd without a matching ObjectBegin");
        if (stack_.back().kind != 'O')
            throw Error(d.loc,
                        std::string("ObjectEnd closes the ") +
                            (stack_.back().kind == 'A' ? "AttributeBegin" : "TransformBegin") +
                            " at " + stack_.back().loc.str());
        state_ = stack_.back().state;
        stack_.pop_back();
        currentObject_.reset();
    } else if (n == "ObjectInstance") {
        requireWorld(d, true);
        objectInstance(d);
    } else if (n == "WorldBegin") {
        requireWorld(d, false);
        inWorld_ = true;
        // pbrt resets the transform; named systems stay.
        state_.ctm = Transform();
        namedCoordinateSystems_["world"] = Transform();
    } else if (n == "WorldEnd") {
        // pbrt-v3's end of the world block; v4 has none.
    } else if (n == "Include" || n == "Import") {
        std::string path = stringArg(d);
        tokens_->include(path, d.loc);
    } else if (n == "Camera") {
        requireWorld(d, false);
        camera(d);
    } else if (n == "Film") {
        requireWorld(d, false);
        film(d);
    } else if (n == "Sampler") {
        requireWorld(d, false);
        sampler(d);
    } else if (n == "Integrator") {
        requireWorld(d, false);
        integrator(d);
    } else if (n == "PixelFilter") {
        requireWorld(d, false);
        pixelFilter(d);
    } else if (n == "Accelerator") {
        stringArg(d);
        params().markAllUsed();
        // Approximated, not ignored: every file has one, and the image is still pbrt's.
        diag_.approximated(d.loc, "Accelerator: Embree builds its own BVH");
    } else if (n == "ColorSpace") {
        std::string space = stringArg(d);
        if (space != "srgb")
            diag_.ignored(
                d.loc, "ColorSpace \"" + space + "\" is ignored: colours are read as linear sRGB");
    } else if (n == "Option") {
        std::vector<Parameter> p = parseParameters(*tokens_);
        for (const Parameter& q : p) diag_.ignored(q.loc, "Option \"" + q.name + "\" is ignored");
    } else if (n == "Attribute") {
        std::string target = stringArg(d);
        std::vector<Parameter> p = parseParameters(*tokens_);
        diag_.ignored(
            d.loc, "Attribute \"" + target + "\" is ignored (give parameters on each directive)");
    } else if (n == "MakeNamedMedium") {
        makeNamedMedium(d);
    } else if (n == "MediumInterface") {
        // One name: the same medium on both sides; two: inside, then outside.
        state_.insideMedium = state_.outsideMedium = stringArg(d);
        if (const Token* t = tokens_->peek();
            t && t->kind == TokenKind::String && t->text.find(' ') == std::string::npos)
            state_.outsideMedium = tokens_->next()->text;
        state_.mediumLoc = d.loc;
    } else if (n == "TransformTimes") {
        numberArg(d);
        numberArg(d);
        diag_.ignored(d.loc, "TransformTimes is ignored: no motion blur");
    } else if (n == "ActiveTransform") {
        std::string which = expect(TokenKind::Word, "StartTime, EndTime or All", d).text;
        if (which != "All")
            diag_.ignored(d.loc, "ActiveTransform " + which +
                                     " is ignored: no motion blur, transforms apply at all times");
    } else if (n == "Texture") {
        requireWorld(d, true);
        std::string name = stringArg(d), kind = stringArg(d), cls = stringArg(d);
        ParameterDictionary p = params();
        addTexture(
            textures_, name, kind, cls, p, d.loc,
            [this](const std::string& f) { return tokens_->resolve(f); },
            (mirror_ * state_.ctm).affine());
        p.reportUnused("Texture \"" + name + "\"");
    } else if (n == "Material") {
        requireWorld(d, true);
        std::string type = stringArg(d);
        ParameterDictionary p = params();
        material(d, type, p, "");
        p.reportUnused("Material \"" + type + "\"");
    } else if (n == "MakeNamedMaterial") {
        requireWorld(d, true);
        std::string name = stringArg(d);
        ParameterDictionary p = params();
        std::string type = p.getString("type", "");
        if (!p.has("type"))
            throw Error(d.loc, "MakeNamedMaterial \"" + name + "\" needs \"string type\"");
        material(d, type, p, name);
        p.reportUnused("MakeNamedMaterial \"" + name + "\"");
    } else if (n == "NamedMaterial") {
        requireWorld(d, true);
        std::string name = stringArg(d);
        auto it = namedMaterials_.find(name);
        if (it == namedMaterials_.end())
            throw Error(d.loc, "undefined named material \"" + name + "\"");
        state_.material = it->second;
    } else if (n == "LightSource") {
        requireWorld(d, true);
        const size_t before = desc_.lights.size();
        lightSource(d);
        if (desc_.lights.size() > before) useMedia(MediumUse::Light, before, d.loc);
    } else if (n == "AreaLightSource") {
        requireWorld(d, true);
        areaLightSource(d);
    } else if (n == "Shape") {
        requireWorld(d, true);
        shape(d);
    } else {
        throw Error(d.loc, "unknown directive '" + n + "'");
    }
}

void PbrtParser::pixelFilter(const Token& d) {
    const std::string type = stringArg(d);
    ParameterDictionary p = params();
    const std::optional<PixelFilterType> t = pixelFilterType(type);
    if (!t || type == "lanczos")
        throw Error(d.loc,
                    "PixelFilter \"" + type +
                        "\": unknown filter (known: box, gaussian, mitchell, sinc, triangle)");
    PixelFilterDesc f = PixelFilterDesc::defaults(*t);
    f.radius = {p.getFloat("xradius", f.radius.x), p.getFloat("yradius", f.radius.y)};
    if (*t == PixelFilterType::Gaussian) f.sigma = p.getFloat("sigma", f.sigma);
    if (*t == PixelFilterType::Mitchell) {
        f.b = p.getFloat("B", f.b);
        f.c = p.getFloat("C", f.c);
    }
    if (*t == PixelFilterType::Sinc) f.tau = p.getFloat("tau", f.tau);
    if (std::string problem = pixelFilterProblem(f); !problem.empty()) {
        FileLoc at = d.loc;  // at the offending parameter where the file gives it
        for (const char* name : {"xradius", "yradius", "sigma", "B", "tau"})
            if (problem.rfind(name, 0) == 0 && p.has(name)) at = p.find(name)->loc;
        throw Error(at, "PixelFilter \"" + type + "\": " + problem);
    }
    p.reportUnused("PixelFilter \"" + type + "\"");
    desc_.render.filter = f;
}

void PbrtParser::transformDirective(const Token& d) {
    const std::string& n = d.text;
    Transform& ctm = state_.ctm;
    auto vec = [&] {
        double x = numberArg(d), y = numberArg(d), z = numberArg(d);
        return Vec3(float(x), float(y), float(z));
    };
    try {
        if (n == "Identity") {
            ctm = Transform();
        } else if (n == "Translate") {
            ctm = ctm * Transform::translate(vec());
        } else if (n == "Scale") {
            ctm = ctm * Transform::scale(vec());
        } else if (n == "Rotate") {
            double angle = numberArg(d);
            ctm = ctm * Transform::rotate(angle, vec());
        } else if (n == "LookAt") {
            Vec3 eye = vec(), look = vec(), up = vec();
            ctm = ctm * Transform::lookAt(eye, look, up);
        } else if (n == "CoordinateSystem") {
            namedCoordinateSystems_[stringArg(d)] = ctm;
        } else if (n == "CoordSysTransform") {
            std::string name = stringArg(d);
            auto it = namedCoordinateSystems_.find(name);
            if (it == namedCoordinateSystems_.end())
                throw Error(d.loc, "unknown coordinate system \"" + name + "\"");
            ctm = it->second;
        } else {  // Transform, ConcatTransform: 16 numbers, bracketed or not
            std::array<double, 16> v;
            bool bracketed = tokens_->peek() && tokens_->peek()->kind == TokenKind::LBracket;
            if (bracketed) tokens_->next();
            for (double& x : v) x = numberArg(d);
            if (bracketed) expect(TokenKind::RBracket, "']' after 16 numbers", d);
            Transform m = Transform::fromColumnMajor(v);
            ctm = n == "Transform" ? m : ctm * m;
        }
    } catch (const Error& e) {
        if (!e.loc().file.empty()) throw;
        throw Error(d.loc, e.message());
    }
}

void PbrtParser::camera(const Token& d) {
    std::string type = stringArg(d);
    ParameterDictionary p = params();
    Transform worldFromCamera;
    try {
        worldFromCamera = state_.ctm.inverse();
    } catch (const Error& e) {
        throw Error(d.loc, "Camera: " + e.message());
    }
    namedCoordinateSystems_["camera"] = worldFromCamera;
    // pbrt-v4: the camera is in the outside medium of the MediumInterface in force.
    useMedia(MediumUse::Camera, 0, d.loc);
    mirror_ = worldFromCamera.det3() > 0 ? Transform::scale({-1, 1, 1}) : Transform();
    CameraDesc& c = desc_.camera;
    c.position = ours(worldFromCamera.point({0, 0, 0}));
    if (!withinCoordinateLimit(c.position))
        throw Error(d.loc, "Camera: " + beyondCoordinateLimit("the camera position " +
                                                              formatPoint(c.position)));
    // The camera transform may scale by anything: normalizeAnyScale keeps its axes unit.
    c.lookAt = c.position + normalizeAnyScale(oursDir(worldFromCamera.vector({0, 0, 1})));
    c.up = oursDir(worldFromCamera.vector({0, 1, 0}));
    if (type != "perspective") {
        diag_.ignored(d.loc, "Camera \"" + type +
                                 "\" is not supported: a perspective camera of fov 90 instead");
        p.markAllUsed();
        c.fovDeg = 90;
        return;
    }
    c.fovDeg = p.getFloat("fov", 90);
    if (!(c.fovDeg > 0 && c.fovDeg < 180))
        throw Error(p.find("fov")->loc, "fov must be in (0, 180) degrees");
    // The thin lens, in camera space: world lengths through the camera transform's scale.
    float lens = p.getFloat("lensradius", 0), focus = p.getFloat("focaldistance", 1e6f);
    if (lens < 0) throw Error(p.find("lensradius")->loc, "lensradius must be >= 0");
    if (!(focus > 0)) throw Error(p.find("focaldistance")->loc, "focaldistance must be > 0");
    if (lens > 0) {
        c.lensRadius = lens * length(worldFromCamera.vector({1, 0, 0}));
        c.focalDistance = focus * length(worldFromCamera.vector({0, 0, 1}));
        // World lengths: the camera transform's scale can take them past the limit.
        auto requireWithinLimit = [&](float v, const char* name, const char* what) {
            if (withinCoordinateLimit(v)) return;
            const Parameter* given = p.find(name);
            std::ostringstream value;
            value << what << v;
            throw Error(given ? given->loc : d.loc,
                        "Camera: " + beyondCoordinateLimit(value.str()));
        };
        requireWithinLimit(c.lensRadius, "lensradius", "the lens radius ");
        requireWithinLimit(c.focalDistance, "focaldistance", "the focal distance ");
    }
    p.reportUnused("Camera \"perspective\"");
}

void PbrtParser::film(const Token& d) {
    std::string type = stringArg(d);
    ParameterDictionary p = params();
    filmWidth_ = p.getInt("xresolution", 1280);
    filmHeight_ = p.getInt("yresolution", 720);
    for (auto [v, name] : {std::pair{filmWidth_, "xresolution"}, {filmHeight_, "yresolution"}})
        if (v < 1 || v > 16384)
            throw Error(p.find(name)->loc, std::string(name) + " must be in 1 ... 16384");
    // The output file is the command line's -o.
    p.markUsed("filename");
    p.reportUnused("Film \"" + type + "\"");
}

void PbrtParser::sampler(const Token& d) {
    std::string type = stringArg(d);
    ParameterDictionary p = params();
    if (p.has("pixelsamples")) {
        int spp = p.getInt("pixelsamples", 16);
        if (spp < 1) throw Error(p.find("pixelsamples")->loc, "pixelsamples must be >= 1");
        desc_.render.spp = spp;
    }
    if (p.has("seed")) desc_.render.seed = uint64_t(std::max(0, p.getInt("seed", 0)));
    p.reportUnused("Sampler \"" + type + "\" (samples are jittered per pixel)");
}

void PbrtParser::integrator(const Token& d) {
    std::string type = stringArg(d);
    ParameterDictionary p = params();
    RenderSettings& r = desc_.render;
    // The path length bounds every integrator, as in pbrt-v4 (render_settings.h).
    if (const Parameter* depth = p.find("maxdepth")) {
        const int v = p.getInt("maxdepth", 5);
        if (v < 0) throw Error(depth->loc, "maxdepth must be >= 0");
        if (v == 0)
            diag_.approximated(depth->loc, "maxdepth 0 (emitted light only) renders as maxdepth 1");
        r.maxDepth = std::max(1, v);
    }
    if (type != "sppm") {
        // The scene renders with photonmap's --integrator (SPPM unless given): the warning
        // must not name one, since the command line may choose another.
        diag_.approximated(d.loc, "Integrator \"" + type +
                                      "\": only maxdepth is read; --integrator chooses "
                                      "(default sppm)");
        p.markAllUsed();
        return;
    }
    r.integrator = Integrator::Sppm;
    r.sppmPasses = p.getInt("iterations", r.passCount());
    if (p.has("numiterations")) r.sppmPasses = p.getInt("numiterations", *r.sppmPasses);
    if (*r.sppmPasses < 1) throw Error(d.loc, "sppm: iterations must be >= 1");
    int perPass = p.getInt("photonsperiteration", -1);
    if (perPass > 0) r.photonsPerPass = perPass;
    if (p.has("radius")) {
        float radius = p.getFloat("radius", 1);
        if (!(radius > 0)) throw Error(p.find("radius")->loc, "sppm: radius must be > 0");
        r.initialRadius = radius;
    }
    if (p.has("seed")) r.seed = uint64_t(std::max(0, p.getInt("seed", 0)));
    p.reportUnused("Integrator \"sppm\"");
}

void PbrtParser::material(const Token& d, const std::string& type, const ParameterDictionary& p,
                          const std::string& name) {
    int index;
    if (type == "mix") {
        // pbrt-v4's MixMaterial: one of two named materials per hit, by its amount.
        const Parameter* list = p.find("materials");
        if (!list || list->type != "string" || list->strings.size() != 2)
            throw Error(d.loc, "mix needs \"string materials\" [ \"a\" \"b\" ]");
        list->used = true;
        MixModel mix;
        for (size_t i = 0; i < 2; ++i) {
            auto it = namedMaterials_.find(list->strings[i]);
            if (it == namedMaterials_.end())
                throw Error(list->loc,
                            "mix: undefined named material \"" + list->strings[i] + "\"");
            if (it->second == kInterface)
                throw Error(list->loc,
                            "mix: \"" + list->strings[i] + "\" is an interface, not a surface");
            mix.materials[i] = it->second;
        }
        mix.amount = floatParam(p, "amount", 0.5f, textures_);
        index = int(desc_.materials.size());
        desc_.materials.push_back(Material{name.empty() ? "pbrt:" + d.loc.str() : name, mix});
    } else if (std::optional<Material> m = convertMaterial(type, p, textures_, d.loc)) {
        m->name = name.empty() ? "pbrt:" + d.loc.str() : name;
        bumpAndNormalMap(*m, p);
        index = int(desc_.materials.size());
        desc_.materials.push_back(std::move(*m));
    } else {
        index = kInterface;
    }
    if (name.empty()) {
        state_.material = index;
    } else {
        if (namedMaterials_.count(name))
            diag_.approximated(d.loc, "named material \"" + name + "\" redefined");
        namedMaterials_[name] = index;
    }
}

void PbrtParser::bumpAndNormalMap(Material& m, const ParameterDictionary& p) {
    if (p.has("displacement")) m.displacement = floatParam(p, "displacement", 0, textures_);
    if (!p.has("normalmap")) return;
    const std::string file = p.getString("normalmap", "");
    const FileLoc& at = p.find("normalmap")->loc;
    // pbrt-v4 asks for linear codes, which its Image::Read honours for PNG only (a JPEG or TGA
    // normal map is decoded from sRGB there, so here too).
    ColorEncoding linear;
    linear.kind = ColorEncoding::Kind::Linear;
    try {
        std::shared_ptr<const MipMap> image =
            images_.get(tokens_->resolve(file), fileEncoding(file, linear));
        if (image->channels() != 3) throw Error("a normal map needs three channels (RGB)");
        m.normalMap = desc_.textures.addImage(std::move(image));
    } catch (const Error& e) {
        throw Error(at, "normal map \"" + file + "\": " + e.what());
    }
}

int PbrtParser::materialIndex() {
    if (state_.material != kDefaultMaterial) return state_.material;
    if (defaultMaterial_ < 0) {
        JensenModel diffuse;
        diffuse.diffuse = RGB(0.5f);  // pbrt's default material: diffuse 0.5
        defaultMaterial_ = int(desc_.materials.size());
        desc_.materials.push_back(Material{"pbrt:default", diffuse});
    }
    return defaultMaterial_;
}

/// pbrt-v4 "scale" is a float; v3 allowed a spectrum.
RGB lightScale(const ParameterDictionary& p) {
    const Parameter* s = p.find("scale");
    if (s && s->type != "float")
        return p.getSpectrum("scale", SpectrumUse::Unbounded).value_or(RGB(1));
    return RGB(p.getFloat("scale", 1));
}

void PbrtParser::lightSource(const Token& d) {
    std::string type = stringArg(d);
    ParameterDictionary p = params();
    if (currentObject_) {
        diag_.ignored(d.loc,
                      "LightSource inside ObjectBegin is ignored (pbrt does not instance lights)");
        p.markAllUsed();
        return;
    }
    const Transform& t = state_.ctm;
    // Spectra of lights are normalised by pbrt to their luminance: an rgb value stands as it
    // is (pbrt normalises its illuminant only), a blackbody has luminance 1 (spectrum.h).
    RGB scale = lightScale(p);
    float power = p.getFloat("power", -1);
    auto warnDark = [&](RGB c) {
        if (c.isBlack()) diag_.approximated(d.loc, "LightSource \"" + type + "\" emits nothing");
    };
    // "from" in our world, within the coordinate limit: the CTM may scale it past.
    auto position = [&](Vec3 from) {
        const Vec3 p = ours(t.point(from));
        if (!withinCoordinateLimit(p))
            throw Error(d.loc, "LightSource \"" + type + "\": " +
                                   beyondCoordinateLimit("the position " + formatPoint(p)));
        return p;
    };
    // "to" - "from" through the CTM, of any scale, or an error if it is no direction.
    auto direction = [&](Vec3 from, Vec3 to) {
        const Vec3 dir = normalizeAnyScale(oursDir(t.vector(to - from)));
        if (!(lengthSquared(dir) > 0)) throw Error(d.loc, type + ": 'from' and 'to' coincide");
        return dir;
    };
    if (type == "point") {
        RGB I = p.getSpectrum("I", SpectrumUse::Illuminant).value_or(RGB(1)) * scale;
        if (power > 0) I = I * (power / (4 * std::numbers::pi_v<float>));
        Vec3 from = p.getPoint3("from").value_or(Vec3(0, 0, 0));
        warnDark(I);
        desc_.lights.push_back(Light::point(position(from), I * (4 * std::numbers::pi_v<float>)));
    } else if (type == "spot") {
        RGB I = p.getSpectrum("I", SpectrumUse::Illuminant).value_or(RGB(1)) * scale;
        Vec3 from = p.getPoint3("from").value_or(Vec3(0, 0, 0));
        Vec3 to = p.getPoint3("to").value_or(Vec3(0, 0, 1));
        float cone = p.getFloat("coneangle", 30), delta = p.getFloat("conedeltaangle", 5);
        if (!(cone > 0 && cone <= 180)) throw Error(d.loc, "spot: coneangle must be in (0, 180]");
        delta = std::clamp(delta, 0.0f, cone);
        constexpr float kDeg = std::numbers::pi_v<float> / 180;
        // pbrt-v4: the intensity I falls by a smoothstep in cos θ from cos(coneangle −
        // conedeltaangle) to cos(coneangle); its solid-angle integral is k_e =
        // 2π ((1 − cos_start) + (cos_start − cos_end) / 2), so Φ = I k_e.
        float cosEnd = std::cos(cone * kDeg), cosStart = std::cos((cone - delta) * kDeg);
        float ke = 2 * std::numbers::pi_v<float> * ((1 - cosStart) + (cosStart - cosEnd) / 2);
        if (power > 0) I = I * (power / ke);
        const Vec3 dir = direction(from, to);
        warnDark(I);
        desc_.lights.push_back(Light::spot(position(from), dir, cone, I * ke, delta));
    } else if (type == "distant") {
        RGB L = p.getSpectrum("L", SpectrumUse::Illuminant).value_or(RGB(1)) * scale;
        float illuminance = p.getFloat("illuminance", -1);
        if (illuminance > 0) L = L * illuminance;
        Vec3 from = p.getPoint3("from").value_or(Vec3(0, 0, 0));
        Vec3 to = p.getPoint3("to").value_or(Vec3(0, 0, 1));
        const Vec3 dir = direction(from, to);
        warnDark(L);
        desc_.lights.push_back(Light::directional(dir, L));
    } else if (type == "infinite") {
        environment(d, p, scale);
    } else {
        p.markAllUsed();
        diag_.ignored(d.loc, "LightSource \"" + type + "\" is not supported: ignored");
        return;
    }
    p.reportUnused("LightSource \"" + type + "\"");
}

void PbrtParser::environment(const Token& d, const ParameterDictionary& p, RGB scale) {
    for (const Light& l : desc_.lights)
        if (l.type() == LightType::Environment) {
            p.markAllUsed();
            diag_.ignored(d.loc, "a second infinite light is ignored (one environment light)");
            return;
        }
    // pbrt: "illuminance" E scales the light so that an upward (+z in the light's space)
    // surface receives E from the upper hemisphere: π L for a uniform sky.
    const float illuminance = p.getFloat("illuminance", -1);
    if (p.has("portal")) {
        p.markUsed("portal");
        diag_.approximated(p.find("portal")->loc,
                           "portal is ignored: the environment is sampled over the whole sphere "
                           "(unbiased, noisier through small windows)");
    }
    if (!p.has("filename")) {
        RGB L = p.getSpectrum("L", SpectrumUse::Illuminant).value_or(RGB(1)) * scale;
        if (illuminance > 0) L = L * (illuminance / std::numbers::pi_v<float>);
        if (L.isBlack()) diag_.approximated(d.loc, "LightSource \"infinite\" emits nothing");
        desc_.lights.push_back(Light::environment(L));
        return;
    }
    const std::string file = p.getString("filename", "");
    const FileLoc& at = p.find("filename")->loc;
    if (p.has("L"))
        throw Error(p.find("L")->loc,
                    "infinite: give either \"L\" or \"filename\", not both (as pbrt-v4)");
    Image image;
    try {
        image = readImageFile(tokens_->resolve(file), kLightImageEncoding);
    } catch (const Error& e) {
        throw Error(at, "environment map \"" + file + "\": " + e.what());
    }
    if (illuminance > 0) {
        const double e = upperHemisphereIlluminance(image);
        if (!(e > 0))
            throw Error(p.find("illuminance")->loc,
                        "infinite: \"illuminance\" asks to scale an environment map that is "
                        "black over its upper hemisphere (\"" +
                            file + "\")");
        scale = scale * float(illuminance / e);
    }
    for (RGB& px : image.pixels) px = px * scale;
    std::shared_ptr<const EnvironmentMap> map;
    try {
        map = std::make_shared<EnvironmentMap>(std::move(image), EnvironmentMapping::EqualArea,
                                               lightRotation(state_.ctm, d.loc));
    } catch (const Error& e) {
        throw Error(at, "environment map \"" + file + "\": " + e.message());
    }
    if (map->integral().isBlack())
        diag_.approximated(d.loc, "LightSource \"infinite\" emits nothing");
    desc_.lights.push_back(Light::environment(std::move(map)));
}

double PbrtParser::upperHemisphereIlluminance(const Image& image) const {
    // pbrt-v4's Light::Create for "infinite": the luminance (sRGB's Y) of each texel whose
    // centre lies above the horizon, times cos θ, times 2π / N. (2π where the texels' solid angle
    // would give 4π: pbrt's figure, kept so that a file renders as pbrt renders it.)
    double sum = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const Vec3 w = equalAreaSquareToSphere(
                {(float(x) + 0.5f) / float(image.width), (float(y) + 0.5f) / float(image.height)});
            if (w.z <= 0) continue;
            const RGB& c = image.at(x, y);
            sum += (0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b) * w.z;
        }
    return sum * 2 * std::numbers::pi / (double(image.width) * double(image.height));
}

Affine3 PbrtParser::lightRotation(const Transform& ctm, const FileLoc& loc) const {
    // Our world is pbrt's mirrored (mirror_), so the light's space maps to ours by mirror · CTM.
    // A uniform scale does not change directions; anything else is not a rotation.
    Affine3 m = (mirror_ * ctm).affine();
    for (auto& row : m.m) row[3] = 0;
    const float det = m.det();
    if (!(std::abs(det) > 0) || !std::isfinite(det))
        throw Error(loc, "infinite: the light's transform is singular");
    const float s = std::cbrt(std::abs(det));
    for (auto& row : m.m)
        for (int c = 0; c < 3; ++c) row[size_t(c)] /= s;
    // Columns are the light's axes in the world: orthonormal for a rotation.
    auto column = [&](int c) {
        return Vec3(m.m[0][size_t(c)], m.m[1][size_t(c)], m.m[2][size_t(c)]);
    };
    Vec3 x = column(0), y = column(1), z = column(2);
    const float err =
        std::max({std::abs(dot(x, y)), std::abs(dot(y, z)), std::abs(dot(x, z)),
                  std::abs(dot(x, x) - 1), std::abs(dot(y, y) - 1), std::abs(dot(z, z) - 1)});
    if (err > 1e-3f) {
        diag_.approximated(loc,
                           "infinite: the light's transform scales unevenly or shears; its "
                           "nearest rotation is used");
        // Gram-Schmidt, keeping the handedness of the original.
        x = normalize(x);
        y = normalize(y - x * dot(x, y));
        z = cross(x, y) * (det < 0 ? -1.0f : 1.0f);
        for (int r = 0; r < 3; ++r) {
            m.m[size_t(r)][0] = x[r];
            m.m[size_t(r)][1] = y[r];
            m.m[size_t(r)][2] = z[r];
        }
    }
    return m;
}

void PbrtParser::areaLightSource(const Token& d) {
    std::string type = stringArg(d);
    ParameterDictionary p = params();
    if (type != "diffuse") {
        p.markAllUsed();
        diag_.ignored(d.loc, "AreaLightSource \"" + type + "\" is not supported: ignored");
        return;
    }
    AreaEmission e;
    e.power = p.getFloat("power", -1);
    e.twoSided = p.getBool("twosided", false);
    e.loc = d.loc;
    if (p.has("filename")) {
        const std::string file = p.getString("filename", "");
        const FileLoc& at = p.find("filename")->loc;
        if (p.has("L"))
            throw Error(p.find("L")->loc,
                        "AreaLightSource \"diffuse\": give either \"L\" or "
                        "\"filename\", not both (as pbrt-v4)");
        try {
            e.image = std::make_shared<const Image>(
                readImageFile(tokens_->resolve(file), kLightImageEncoding));
        } catch (const Error& err) {
            throw Error(at, "area light image \"" + file + "\": " + err.what());
        }
        e.radiance = lightScale(p);
    } else {
        e.radiance = p.getSpectrum("L", SpectrumUse::Illuminant).value_or(RGB(1)) * lightScale(p);
    }
    p.reportUnused("AreaLightSource \"diffuse\"");
    state_.emission = e;
}

void PbrtParser::shape(const Token& d) {
    std::string type = stringArg(d);
    ParameterDictionary p = params();
    std::optional<ShapeGeometry> g =
        convertShape(type, p, state_.ctm, state_.reverseOrientation, d.loc,
                     [this](const std::string& f) { return tokens_->resolve(f); });
    // pbrt-v4's alpha cut-out: a float or a float texture.
    const FloatParam alpha = floatParam(p, "alpha", 1, textures_);
    p.reportUnused("Shape \"" + type + "\"");
    if (!g) return;
    // The CTM can take small numbers past the limit; the mirror of x changes no magnitude.
    if (auto why = coordinateLimitProblem(g->meshes, g->spheres))
        throw Error(d.loc, "Shape \"" + type + "\": " + *why);
    for (TriangleMesh& m : g->meshes) m.alpha = alpha;
    for (Sphere& s : g->spheres) s.alpha = alpha;
    addGeometry(std::move(*g), d.loc);
}

void PbrtParser::addGeometry(ShapeGeometry g, const FileLoc& loc) {
    int material = materialIndex();
    const bool boundary = state_.insideMedium != state_.outsideMedium;
    if (material == kInterface) {
        if (state_.emission)
            diag_.ignored(loc, "an area light on an \"interface\" shape is ignored");
        if (!boundary) return;  // neither a surface nor a boundary between media
        material = -1;          // only a boundary (TriangleMesh::material)
    }
    for (TriangleMesh& m : g.meshes) m.material = material;
    for (Sphere& s : g.spheres) s.material = material;
    if (currentObject_) {
        if (state_.emission)
            diag_.ignored(
                loc, "area lights inside ObjectBegin are ignored (pbrt does not instance them)");
        if (boundary)
            diag_.ignored(loc,
                          "MediumInterface inside ObjectBegin is ignored (instances are no "
                          "medium boundaries)");
        ObjectDefinition& o = objects_[*currentObject_];
        for (TriangleMesh& m : g.meshes)
            if (m.material >= 0) o.meshes.push_back(std::move(m));
        for (Sphere& s : g.spheres)
            if (s.material >= 0) o.spheres.push_back(s);
        return;
    }
    if (state_.emission && material >= 0) {
        const AreaEmission& e = *state_.emission;
        RGB L = e.radiance;
        // An image's mean luminance (sRGB's Y), per texel as pbrt-v4's k_e.
        double meanY = 1;
        if (e.image) {
            double sum = 0;
            for (const RGB& c : e.image->pixels) sum += 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
            meanY = sum / double(e.image->pixels.size());
        }
        // pbrt-v4: "power" P scales by P / k_e, k_e = π A (2 if two-sided) · mean Y.
        if (e.power > 0)
            L = L * float(e.power / (std::numbers::pi * (e.twoSided ? 2 : 1) * g.area() * meanY));
        // Each mesh and sphere is an emitter of its own, and stays a surface of its material.
        for (TriangleMesh& m : g.meshes) {
            transformMesh(m, mirror_);
            try {
                desc_.lights.push_back(Light::meshArea(m, L, e.twoSided, e.image));
            } catch (const Error& err) {
                throw Error(loc, err.message());
            }
            // A one-sided emitter lights its outside: its photons start in that medium.
            useMedia(MediumUse::Light, desc_.lights.size() - 1, loc);
            m.emitter = int(desc_.lights.size() - 1);
            useMedia(MediumUse::Mesh, desc_.meshes.size(), loc);
            desc_.meshes.push_back(std::move(m));
        }
        for (Sphere sphere : g.spheres) {
            if (e.twoSided || state_.reverseOrientation)
                diag_.approximated(loc, "an emissive sphere emits outward only");
            sphere.center = ours(sphere.center);
            for (Vec3& a : sphere.axes) a = oursDir(a);
            desc_.lights.push_back(Light::sphereArea(sphere, L, e.image));
            useMedia(MediumUse::Light, desc_.lights.size() - 1, loc);
            sphere.emitter = int(desc_.lights.size() - 1);
            useMedia(MediumUse::Sphere, desc_.spheres.size(), loc);
            desc_.spheres.push_back(sphere);
        }
        return;
    }
    for (TriangleMesh& m : g.meshes) {
        useMedia(MediumUse::Mesh, desc_.meshes.size(), loc);
        emitMesh(std::move(m));
    }
    for (const Sphere& s : g.spheres) {
        useMedia(MediumUse::Sphere, desc_.spheres.size(), loc);
        emitSphere(s);
    }
}

void PbrtParser::emitMesh(TriangleMesh mesh) {
    transformMesh(mesh, mirror_);
    desc_.meshes.push_back(std::move(mesh));
}

void PbrtParser::emitSphere(Sphere s) {
    s.center = ours(s.center);
    for (Vec3& a : s.axes) a = oursDir(a);
    desc_.spheres.push_back(s);
}

void PbrtParser::useMedia(MediumUse::Kind kind, size_t index, const FileLoc& loc) {
    if (state_.insideMedium.empty() && state_.outsideMedium.empty()) return;
    std::string inside = state_.insideMedium, outside = state_.outsideMedium;
    // A sphere's outside is where its normal points: ReverseOrientation turns it inward.
    if (kind == MediumUse::Sphere && state_.reverseOrientation) std::swap(inside, outside);
    mediumUses_.push_back(
        {kind, index, inside, outside,
         kind == MediumUse::Camera || kind == MediumUse::Light ? state_.mediumLoc : loc});
}

void PbrtParser::makeNamedMedium(const Token& d) {
    std::string name = stringArg(d);
    ParameterDictionary p = params();
    // Placed in our world at the end of the file, once the camera has fixed the mirror.
    Medium m = convertMedium(name, p, Affine3(), d.loc,
                             [this](const std::string& f) { return tokens_->resolve(f); });
    p.reportUnused("MakeNamedMedium \"" + name + "\"");
    if (auto it = namedMedia_.find(name); it != namedMedia_.end()) {
        diag_.approximated(d.loc, "medium \"" + name + "\" redefined");
        desc_.media[size_t(it->second)] = std::move(m);
        mediumCtm_[size_t(it->second)] = state_.ctm;
        return;
    }
    namedMedia_[name] = int(desc_.media.size());
    desc_.media.push_back(std::move(m));
    mediumCtm_.push_back(state_.ctm);
}

void PbrtParser::resolveMedia() {
    for (size_t i = 0; i < desc_.media.size(); ++i) {
        try {
            desc_.media[i].setToMedium((mirror_ * mediumCtm_[i]).inverse().affine());
        } catch (const Error& e) {
            throw Error("medium \"" + desc_.media[i].name + "\": its transform is singular");
        }
    }
    auto index = [&](const std::string& name, const FileLoc& loc) {
        if (name.empty()) return -1;
        auto it = namedMedia_.find(name);
        if (it == namedMedia_.end()) {
            std::string known;
            for (const auto& [n, i] : namedMedia_) known += (known.empty() ? "" : ", ") + n;
            throw Error(
                loc, "undefined medium \"" + name + "\"" +
                         (known.empty() ? " (no MakeNamedMedium)" : " (defined: " + known + ")"));
        }
        return it->second;
    };
    desc_.lightMedia.assign(desc_.lights.size(), -1);
    for (const MediumUse& u : mediumUses_) {
        MediumInterface mi{index(u.inside, u.loc), index(u.outside, u.loc)};
        switch (u.kind) {
            case MediumUse::Mesh: {
                TriangleMesh& m = desc_.meshes[u.index];
                m.media = mi;
                if (mi.isTransition() && mi.inside >= 0 && !isClosed(m))
                    diag_.approximated(u.loc,
                                       "a shape with medium \"" + u.inside +
                                           "\" inside is not closed: rays that pass "
                                           "its open edges enter or leave the medium unseen");
                break;
            }
            case MediumUse::Sphere:
                desc_.spheres[u.index].media = mi;
                break;
            case MediumUse::Camera:
                desc_.cameraMedium = mi.outside;
                break;
            case MediumUse::Light:
                desc_.lightMedia[u.index] = mi.outside;
                break;
        }
    }
}

void PbrtParser::objectInstance(const Token& d) {
    std::string name = stringArg(d);
    // pbrt-v4 refuses nested instancing too ("ObjectInstance can't be called inside instance
    // definition"); Embree here instances one level.
    if (currentObject_)
        throw Error(d.loc, "ObjectInstance \"" + name + "\" inside the definition of \"" +
                               *currentObject_ + "\": objects cannot be nested");
    auto it = objects_.find(name);
    if (it == objects_.end()) throw Error(d.loc, "undefined object \"" + name + "\"");
    ObjectDefinition& o = it->second;
    if (o.prototype < 0 && o.meshes.empty() && o.spheres.empty()) return;  // nothing to place
    const Transform t = mirror_ * state_.ctm;
    const auto& last = t.m[3];
    Affine3 toWorld = t.affine();
    if (last[0] != 0 || last[1] != 0 || last[2] != 0 || last[3] != 1 || !toWorld.inverse()) {
        diag_.ignored(d.loc, "ObjectInstance \"" + name +
                                 "\": its transform is singular or projective: instance ignored");
        return;
    }
    // The object's shapes become a prototype at its first instance: Embree keeps them once.
    if (o.prototype < 0) {
        o.prototype = int(desc_.prototypes.size());
        desc_.prototypes.push_back({name, std::move(o.meshes), std::move(o.spheres)});
    }
    // The box the Scene places it by (Scene::Scene), so that the two checks agree.
    const Bounds3 box = transformBounds(toWorld, boundsOf(desc_.prototypes[size_t(o.prototype)]));
    if (auto why = coordinateLimitProblem(box, "the object's"))
        throw Error(d.loc, "ObjectInstance \"" + name + "\": " + *why);
    desc_.instances.push_back({o.prototype, toWorld, d.loc});
}

}  // namespace

SceneDescription parsePbrtScene(std::string_view text, const std::string& fileName,
                                const std::filesystem::path& baseDir,
                                std::vector<std::string>* warnings, bool strict) {
    TokenStream tokens;
    tokens.push(std::string(text), fileName, baseDir);
    SceneDescription desc;
    try {
        desc = PbrtParser(warnings, strict).parse(tokens);
    } catch (const Error& e) {
        if (!e.loc().file.empty()) throw;
        throw Error(FileLoc{fileName}, e.message());
    }
    desc.source = fileName;
    desc.inputs = tokens.takeInputs();
    return desc;
}

SceneDescription loadPbrtScene(const std::filesystem::path& file,
                               std::vector<std::string>* warnings, bool strict) {
    std::string text = readSceneText(file.string(), FileLoc{file.string()});
    fs::path dir = file.parent_path();
    SceneDescription desc =
        parsePbrtScene(text, file.string(), dir.empty() ? "." : dir, warnings, strict);
    desc.inputs.insert(desc.inputs.begin(), file);
    return desc;
}

}  // namespace pm
