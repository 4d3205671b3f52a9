#include "scene/scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/frame.h"
#include "scene/alpha_mask.h"
#include "scene/coordinate_limit.h"

namespace pm {
namespace {

/// Embree geometry masks: shapes with a material, and medium boundaries (material "none").
constexpr unsigned kSurfaceMask = static_cast<unsigned>(Hits::Surfaces);
constexpr unsigned kBoundaryMask = static_cast<unsigned>(Hits::SurfacesAndBoundaries) & ~1u;

/// Boundary crossings after which a ray query gives up (a ray caught between coincident
/// boundaries by rounding would loop forever).
constexpr int kMaxCrossings = 256;

// ---- Exact spheres as Embree user geometry ------------------------------------------------

/// Nearest root of |o + t d - c|² = r² in (tnear, tfar), or -1. Uses the numerically stable
/// form of the quadratic (pbrt-v4 / Ray Tracing Gems ch. 7) so large, distant spheres stay
/// exact; in double, because inside an instance the ray comes scaled by its inverse (|d| up
/// to 1.8e18) and a · disc overflowed a float, a miss, once |d| · r passed 1.8e19.
float intersectSphere(const Sphere& s, Vec3 o, Vec3 d, float tnear, float tfar) {
    double f[3], e[3];
    for (int i = 0; i < 3; ++i) {
        f[i] = double(o[i]) - double(s.center[i]);
        e[i] = d[i];
    }
    auto dot3 = [](const double* x, const double* y) {
        return x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    };
    const double r2 = double(s.radius) * double(s.radius);
    const double a = dot3(e, e), b = -dot3(f, e);
    double l[3];
    for (int i = 0; i < 3; ++i) l[i] = f[i] + e[i] * (b / a);
    const double disc = r2 - dot3(l, l);
    if (disc < 0) return -1.0f;
    const double q = b + std::copysign(std::sqrt(a * disc), b);
    double t0 = q / a, t1 = (dot3(f, f) - r2) / q;
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > tnear && t0 < tfar) return float(t0);
    if (t1 > tnear && t1 < tfar) return float(t1);
    return -1.0f;
}

/// The nearest hit in (tnear, tfar) that the sphere's alpha lets through (alpha_mask.h), or
/// -1: the nearer root, else the farther one.
float intersectSphere(const SphereGeometry& g, const Sphere& s, Vec3 o, Vec3 d, float tnear,
                      float tfar, unsigned geomID, unsigned primID) {
    float t = intersectSphere(s, o, d, tnear, tfar);
    if (s.alpha.isConstant() && s.alpha.value >= 1) return t;
    for (uint32_t root = 0; root < 2 && t >= 0; ++root) {
        const Vec3 n = normalize(o + d * t - s.center);
        const Vec2 uv =
            sphereUv(Vec3(dot(n, s.axes[0]), dot(n, s.axes[1]), dot(n, s.axes[2])), s.radius).uv;
        if (alphaPasses(alphaAt(s.alpha, *g.textures, o + d * t, n, uv), o, d, geomID, primID,
                        root))
            return t;
        t = intersectSphere(s, o, d, t, tfar);
    }
    return -1.0f;
}

void sphereBounds(const RTCBoundsFunctionArguments* args) {
    const auto* g = static_cast<const SphereGeometry*>(args->geometryUserPtr);
    const Sphere& s = (*g->spheres)[args->primID];
    *args->bounds_o = {s.center.x - s.radius, s.center.y - s.radius, s.center.z - s.radius, 0,
                       s.center.x + s.radius, s.center.y + s.radius, s.center.z + s.radius, 0};
}

/// Origin and direction of ray i of a packet of n.
void rayOf(RTCRayN* ray, unsigned n, unsigned i, Vec3& o, Vec3& d) {
    o = {RTCRayN_org_x(ray, n, i), RTCRayN_org_y(ray, n, i), RTCRayN_org_z(ray, n, i)};
    d = {RTCRayN_dir_x(ray, n, i), RTCRayN_dir_y(ray, n, i), RTCRayN_dir_z(ray, n, i)};
}

void sphereIntersect(const RTCIntersectFunctionNArguments* args) {
    const auto* g = static_cast<const SphereGeometry*>(args->geometryUserPtr);
    const Sphere& s = (*g->spheres)[args->primID];
    RTCRayHitN* rh = args->rayhit;
    RTCRayN* ray = RTCRayHitN_RayN(rh, args->N);
    RTCHitN* hit = RTCRayHitN_HitN(rh, args->N);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        if (s.material < 0 && !(RTCRayN_mask(ray, args->N, i) & kBoundaryMask)) continue;
        Vec3 o, d;
        rayOf(ray, args->N, i, o, d);
        float& tfar = RTCRayN_tfar(ray, args->N, i);
        float t = intersectSphere(*g, s, o, d, RTCRayN_tnear(ray, args->N, i), tfar, args->geomID,
                                  args->primID);
        if (t < 0) continue;
        tfar = t;
        Vec3 n = o + d * t - s.center;
        RTCHitN_Ng_x(hit, args->N, i) = n.x;
        RTCHitN_Ng_y(hit, args->N, i) = n.y;
        RTCHitN_Ng_z(hit, args->N, i) = n.z;
        RTCHitN_u(hit, args->N, i) = 0;
        RTCHitN_v(hit, args->N, i) = 0;
        RTCHitN_primID(hit, args->N, i) = args->primID;
        RTCHitN_geomID(hit, args->N, i) = args->geomID;
        RTCHitN_instID(hit, args->N, i, 0) = args->context->instID[0];
    }
}

void sphereOccluded(const RTCOccludedFunctionNArguments* args) {
    const auto* g = static_cast<const SphereGeometry*>(args->geometryUserPtr);
    const Sphere& s = (*g->spheres)[args->primID];
    RTCRayN* ray = args->ray;
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        if (s.material < 0 && !(RTCRayN_mask(ray, args->N, i) & kBoundaryMask)) continue;
        Vec3 o, d;
        rayOf(ray, args->N, i, o, d);
        float& tfar = RTCRayN_tfar(ray, args->N, i);
        if (intersectSphere(*g, s, o, d, RTCRayN_tnear(ray, args->N, i), tfar, args->geomID,
                            args->primID) >= 0)
            tfar = -std::numeric_limits<float>::infinity();
    }
}

void embreeError(void*, RTCError code, const char* message) {
    // Embree reports through this callback; the constructor checks rtcGetDeviceError after
    // each stage and throws there, so only remember nothing here.
    (void)code;
    (void)message;
}

RTCRay toEmbree(const Ray& r, unsigned mask = kSurfaceMask) {
    RTCRay ray;
    ray.org_x = r.o.x;
    ray.org_y = r.o.y;
    ray.org_z = r.o.z;
    ray.dir_x = r.d.x;
    ray.dir_y = r.d.y;
    ray.dir_z = r.d.z;
    ray.tnear = r.tnear;
    ray.tfar = r.tfar;
    ray.time = 0;
    ray.mask = mask;
    ray.id = 0;
    ray.flags = 0;
    return ray;
}

/// det of t's linear part in double (Affine3::det() is the float Embree sees).
double determinant(const Affine3& t) {
    auto m = [&](int r, int c) { return double(t.m[r][c]); };
    return m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) -
           m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
           m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
}

void checkDevice(RTCDevice device, const char* stage) {
    RTCError err = rtcGetDeviceError(device);
    if (err != RTC_ERROR_NONE)
        throw Error("Embree failed while " + std::string(stage) + " (error " +
                    std::to_string(static_cast<int>(err)) + ")");
}

}  // namespace

Scene::Scene(SceneDescription desc)
    : desc_(std::move(desc)), camera_(desc_.camera), filter_(desc_.render.filter) {
    // Area lights are geometry too: the camera sees them; photons that hit them are absorbed.
    int black = -1;
    for (size_t i = 0; i < desc_.lights.size(); ++i) {
        const Light& l = desc_.lights[i];
        if (!l.needsGeometry()) continue;
        if (black < 0) {
            black = static_cast<int>(desc_.materials.size());
            Material absorber;
            absorber.name = "<light>";
            desc_.materials.push_back(absorber);
        }
        TriangleMesh mesh;
        for (const EmitterTriangle& t : l.triangles()) {
            auto base = static_cast<uint32_t>(mesh.positions.size());
            mesh.positions.insert(mesh.positions.end(), {t.p0, t.p0 + t.e1, t.p0 + t.e2});
            mesh.triangles.push_back({base, base + 1, base + 2});
        }
        // Light::area's two triangles are makeQuad()'s: its texture coordinates.
        mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}};
        mesh.material = black;
        mesh.emitter = static_cast<int>(i);
        desc_.meshes.push_back(std::move(mesh));
    }
    for (size_t i = 0; i < desc_.lights.size(); ++i) {
        if (desc_.lights[i].type() != LightType::Environment) continue;
        if (environment_ >= 0) throw Error("a scene can have only one environment light");
        environment_ = static_cast<int>(i);
    }

    // Media named by index must exist (the parsers resolve names; this guards the rest).
    const int nMedia = static_cast<int>(desc_.media.size());
    auto checkMedium = [&](int m, const char* what) {
        if (m < -1 || m >= nMedia)
            throw Error(std::string(what) + " names medium " + std::to_string(m) + " of " +
                        std::to_string(nMedia));
    };
    for (const TriangleMesh& m : desc_.meshes) {
        checkMedium(m.media.inside, "a mesh");
        checkMedium(m.media.outside, "a mesh");
    }
    for (const Sphere& s : desc_.spheres) {
        checkMedium(s.media.inside, "a sphere");
        checkMedium(s.media.outside, "a sphere");
    }
    checkMedium(desc_.cameraMedium, "the camera");
    for (int m : desc_.lightMedia) checkMedium(m, "a light");

    for (const TriangleMesh& m : desc_.meshes) bounds_.extend(boundsOf(m));
    for (const Sphere& s : desc_.spheres) bounds_.extend(boundsOf(s));
    // Instances by the box around their prototype's box: conservative, and one pass over the
    // prototype's vertices however many instances there are.
    std::vector<Bounds3> prototypeBounds;
    for (const Prototype& proto : desc_.prototypes) {
        std::vector<Bounds3>& shapes = shapeBounds_.emplace_back();
        for (const TriangleMesh& m : proto.meshes) {
            if (m.emitter >= 0)
                throw Error("prototype \"" + proto.name + "\": a light cannot be instanced");
            shapes.push_back(boundsOf(m));
        }
        for (const Sphere& s : proto.spheres) {
            if (s.emitter >= 0)
                throw Error("prototype \"" + proto.name + "\": a light cannot be instanced");
            shapes.push_back(boundsOf(s));
        }
        Bounds3& all = prototypeBounds.emplace_back();
        for (const Bounds3& b : shapes) all.extend(b);
    }
    for (size_t i = 0; i < desc_.instances.size(); ++i) {
        const Instance& inst = desc_.instances[i];
        if (inst.prototype < 0 || size_t(inst.prototype) >= desc_.prototypes.size())
            throw Error("instance " + std::to_string(i) + ": no prototype " +
                        std::to_string(inst.prototype));
        std::optional<Affine3> inv = inst.toWorld.inverse();
        if (!inv) throw Error("instance " + std::to_string(i) + ": its transform is singular");
        toObject_.push_back(*inv);
        bounds_.extend(transformBounds(inst.toWorld, prototypeBounds[size_t(inst.prototype)]));
    }
    for (const Light& l : desc_.lights)
        if (l.type() == LightType::Point || l.type() == LightType::Spot)
            bounds_.extend(l.position());
    if (bounds_.empty()) bounds_.extend(Vec3{0, 0, 0});
    checkCoordinateLimit();
    // Offsets scale with the scene so that both millimetre and kilometre scenes work.
    float extent = std::max({std::abs(bounds_.lo.x), std::abs(bounds_.lo.y), std::abs(bounds_.lo.z),
                             std::abs(bounds_.hi.x), std::abs(bounds_.hi.y), std::abs(bounds_.hi.z),
                             length(bounds_.diagonal())});
    epsilon_ = std::max(1e-5f * extent, 1e-6f);
    for (Light& l : desc_.lights) l.setSceneBounds(bounds_);
    lightSampler_ = LightSampler(desc_.lights);
    emissiveRegions_ = pm::emissiveRegions(desc_);
    for (const Light& l : desc_.lights) findableLights_ = findableLights_ || !l.isDelta();
    surfaceDerivatives_ =
        !desc_.textures.empty() ||
        std::any_of(desc_.materials.begin(), desc_.materials.end(),
                    [](const Material& m) { return m.anisotropic() || m.bumped(); }) ||
        std::any_of(desc_.lights.begin(), desc_.lights.end(),
                    [](const Light& l) { return l.emissionImage() != nullptr; });
    checkInstanceTransforms();

    device_ = rtcNewDevice(nullptr);
    if (!device_) throw Error("Embree: cannot create a device");
    try {
        rtcSetDeviceErrorFunction(device_, embreeError, nullptr);
        // Each prototype is committed once, before the world that instances it (Embree's
        // rule for instanced scenes).
        for (const Prototype& proto : desc_.prototypes) {
            prototypes_.push_back(buildGroup(proto.meshes, proto.spheres));
            rtcCommitScene(prototypes_.back().scene);
        }
        world_ = buildGroup(desc_.meshes, desc_.spheres);
        for (size_t i = 0; i < desc_.instances.size(); ++i) {
            const Instance& inst = desc_.instances[i];
            RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
            rtcSetGeometryInstancedScene(g, prototypes_[size_t(inst.prototype)].scene);
            float columns[12];
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 3; ++r) columns[3 * c + r] = inst.toWorld.m[r][c];
            rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, columns);
            rtcCommitGeometry(g);
            unsigned id = rtcAttachGeometry(world_.scene, g);
            rtcReleaseGeometry(g);
            if (world_.geometry.size() <= id) world_.geometry.resize(id + 1);
            world_.geometry[id].instance = static_cast<int>(i);
        }
        rtcCommitScene(world_.scene);
        checkDevice(device_, "building the scene");
    } catch (...) {
        release();
        throw;
    }
    for (EmissiveRegion& r : emissiveRegions_) {
        constexpr int kGrid = 8;
        int inside = 0;
        const Vec3 d = r.box.diagonal();
        auto at = [](int k) { return (static_cast<float>(k) + 0.5f) / kGrid; };
        for (int i = 0; i < kGrid * kGrid * kGrid; ++i) {
            const int ix = i % kGrid, iy = i / kGrid % kGrid, iz = i / (kGrid * kGrid);
            const Vec3 p = r.box.lo + Vec3(d.x * at(ix), d.y * at(iy), d.z * at(iz));
            inside += enclosingMedium(p) == r.medium ? 1 : 0;
        }
        r.share = static_cast<double>(inside) / (kGrid * kGrid * kGrid);
    }
}

void Scene::checkCoordinateLimit() const {
    // The loaders refuse these at their place in the file; this is the check for every other
    // way a SceneDescription is made, and keeps the rays of every pass traceable.
    const FileLoc at{desc_.source};
    if (auto why = coordinateLimitProblem(bounds_, "the scene's")) throw Error(at, *why);
    const CameraDesc& c = desc_.camera;
    if (!withinCoordinateLimit(c.position))
        throw Error(at, beyondCoordinateLimit("the camera position " + formatPoint(c.position)));
    if (!withinCoordinateLimit(c.lensRadius) || !withinCoordinateLimit(c.focalDistance))
        throw Error(at, beyondCoordinateLimit("the camera's lens radius or focal distance"));
}

float Scene::rayReach() const {
    auto maxAbs = [](Vec3 v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); };
    float reach = std::max(maxAbs(bounds_.lo), maxAbs(bounds_.hi));
    const CameraDesc& c = desc_.camera;
    reach = std::max(reach, maxAbs(c.position) + c.lensRadius);
    // Light::emit: a disc of radius 1.001 R, up to 2R before the centre (R the bounding radius).
    for (const Light& l : desc_.lights)
        if (l.type() == LightType::Directional || l.type() == LightType::Environment)
            reach = std::max(reach, maxAbs(bounds_.center()) +
                                        3.01f * std::max(bounds_.boundingRadius(), 1e-6f));
    return reach * 1.01f;  // and the offsets against self-intersection
}

void Scene::checkInstanceTransforms() const {
    const double reach = rayReach();
    for (size_t i = 0; i < desc_.instances.size(); ++i) {
        const Instance& inst = desc_.instances[i];
        std::ostringstream why;
        why << "instance " << i << " (object '"
            << desc_.prototypes[static_cast<size_t>(inst.prototype)].name << "'): ";
        const FileLoc at = inst.loc.file.empty() ? FileLoc{desc_.source} : inst.loc;
        // Embree inverts the transform itself, in single precision (adjugate / determinant):
        // a determinant that is no normal float gives an inverse of 0, inf or NaN, or 30% off
        // (denormal), and rays into the object from nowhere, or NaN rays it aborts on.
        const float det = inst.toWorld.det();
        if (!(std::abs(det) >= std::numeric_limits<float>::min()) || !std::isfinite(det)) {
            why << "its transform scales volumes by " << determinant(inst.toWorld)
                << ", beyond the single-precision range Embree inverts it in (1.2e-38 to "
                   "3.4e38): scale the object's coordinates instead";
            throw Error(at, why.str());
        }
        // Embree carries each ray into the object's space (o' = A o + b, d' = A d, A the
        // inverse of the linear part) and asserts RayK::valid() there too: a transform that
        // shrinks a large object takes ordinary rays past ±kMaxRayComponent.
        const Affine3& a = toObject_[i];
        double farthest = 0;
        for (const auto& row : a.m) {
            const double norm =
                std::abs(double(row[0])) + std::abs(double(row[1])) + std::abs(double(row[2]));
            farthest = std::max({farthest, norm, norm * reach + std::abs(double(row[3]))});
        }
        if (farthest <= kMaxRayComponent) continue;
        why << "its transform shrinks the object so much that this scene's rays, which start "
               "up to "
            << float(reach) << " from the origin, lie up to " << float(farthest)
            << " out in its own space, beyond the ±1.8e18 Embree traces (write the object's "
               "coordinates smaller and scale it up less)";
        throw Error(at, why.str());
    }
}

Scene::Group Scene::buildGroup(const std::vector<TriangleMesh>& meshes,
                               const std::vector<Sphere>& spheres) {
    Group group;
    group.scene = rtcNewScene(device_);
    rtcSetSceneBuildQuality(group.scene, RTC_BUILD_QUALITY_HIGH);
    rtcSetSceneFlags(group.scene, RTC_SCENE_FLAG_ROBUST);
    for (size_t mi = 0; mi < meshes.size(); ++mi) {
        const TriangleMesh& m = meshes[mi];
        if (m.triangles.empty()) continue;
        RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        // Embree gets its own copy of vertices and indices (it pads them as it needs).
        auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                               m.positions.size()));
        for (size_t i = 0; i < m.positions.size(); ++i) {
            vb[3 * i] = m.positions[i].x;
            vb[3 * i + 1] = m.positions[i].y;
            vb[3 * i + 2] = m.positions[i].z;
        }
        auto* ib = static_cast<uint32_t*>(
            rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                    3 * sizeof(uint32_t), m.triangles.size()));
        for (size_t i = 0; i < m.triangles.size(); ++i)
            for (int k = 0; k < 3; ++k) ib[3 * i + k] = m.triangles[i][k];
        rtcSetGeometryMask(g, m.material < 0 ? kBoundaryMask : kSurfaceMask);
        if (!m.alpha.isConstant() || m.alpha.value < 1) {
            // Alpha cut-outs through the filter functions (alpha_mask.h).
            group.alphaMeshes.push_back(
                std::make_unique<AlphaMesh>(AlphaMesh{&m, &desc_.textures}));
            rtcSetGeometryUserData(g, group.alphaMeshes.back().get());
            rtcSetGeometryIntersectFilterFunction(g, alphaFilter);
            rtcSetGeometryOccludedFilterFunction(g, alphaFilter);
        }
        rtcCommitGeometry(g);
        unsigned id = rtcAttachGeometry(group.scene, g);
        rtcReleaseGeometry(g);
        if (group.geometry.size() <= id) group.geometry.resize(id + 1);
        group.geometry[id] = {m.material, m.emitter, static_cast<int>(mi), -1, -1};
    }
    if (!spheres.empty()) {
        RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
        rtcSetGeometryUserPrimitiveCount(g, static_cast<unsigned>(spheres.size()));
        // The callbacks read the spheres (and their alpha's textures) through this pointer:
        // desc_ outlives the scene.
        group.spheres = std::make_unique<SphereGeometry>(SphereGeometry{&spheres, &desc_.textures});
        rtcSetGeometryUserData(g, group.spheres.get());
        rtcSetGeometryBoundsFunction(g, sphereBounds, nullptr);
        rtcSetGeometryIntersectFunction(g, sphereIntersect);
        rtcSetGeometryOccludedFunction(g, sphereOccluded);
        // Boundary spheres share the user geometry: its callbacks test the ray's mask.
        const bool boundaries = std::any_of(spheres.begin(), spheres.end(),
                                            [](const Sphere& s) { return s.material < 0; });
        rtcSetGeometryMask(g, kSurfaceMask | (boundaries ? kBoundaryMask : 0u));
        rtcCommitGeometry(g);
        unsigned id = rtcAttachGeometry(group.scene, g);
        rtcReleaseGeometry(g);
        if (group.geometry.size() <= id) group.geometry.resize(id + 1);
        group.geometry[id] = {-1, -1, -1, 0, -1};
    }
    return group;
}

void Scene::release() {
    if (world_.scene) rtcReleaseScene(world_.scene);
    for (Group& g : prototypes_)
        if (g.scene) rtcReleaseScene(g.scene);
    world_.scene = nullptr;
    prototypes_.clear();
    if (device_) rtcReleaseDevice(device_);
    device_ = nullptr;
}

Scene::~Scene() { release(); }

bool Scene::intersect(const Ray& r, SurfaceHit& hit, Hits hits) const {
    if (!traceable(r)) return false;  // Embree would abort on it; the path ends here
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh;
    rh.ray = toEmbree(r, static_cast<unsigned>(hits));
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(world_.scene, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;

    // A hit inside an instance: geomID and primID are the prototype's, in its own space.
    const Affine3* toWorld = nullptr;
    const Affine3* toObject = nullptr;
    const std::vector<TriangleMesh>* meshes = &desc_.meshes;
    const std::vector<Sphere>* spheres = &desc_.spheres;
    const Group* group = &world_;
    if (rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID) {
        auto i = static_cast<size_t>(world_.geometry[rh.hit.instID[0]].instance);
        const Instance& inst = desc_.instances[i];
        toWorld = &inst.toWorld;
        toObject = &toObject_[i];
        const Prototype& proto = desc_.prototypes[static_cast<size_t>(inst.prototype)];
        meshes = &proto.meshes;
        spheres = &proto.spheres;
        group = &prototypes_[static_cast<size_t>(inst.prototype)];
    }
    // Normals into the world by the inverse transpose, renormalised (Affine3::transposedVector).
    auto normalToWorld = [&](Vec3 n) {
        return toObject ? normalize(toObject->transposedVector(n)) : n;
    };

    const GeometryInfo& info = group->geometry[rh.hit.geomID];
    hit.t = rh.ray.tfar;
    hit.p = r.o + r.d * hit.t;
    if (info.sphere >= 0) {
        const Sphere& s = (*spheres)[rh.hit.primID];
        Vec3 p = toObject ? toObject->point(hit.p) : hit.p;
        Vec3 n = normalize(p - s.center);
        // Re-project onto the surface: keeps secondary rays from starting inside the sphere.
        p = s.center + n * s.radius;
        hit.p = toWorld ? toWorld->point(p) : p;
        hit.ng = normalToWorld(n);
        hit.ns = hit.ng;
        if (surfaceDerivatives_) {
            const Vec3 local(dot(n, s.axes[0]), dot(n, s.axes[1]), dot(n, s.axes[2]));
            const SphereUv suv = sphereUv(local, s.radius);
            hit.uv = suv.uv;
            auto axesToWorld = [&](Vec3 v) {
                Vec3 w = s.axes[0] * v.x + s.axes[1] * v.y + s.axes[2] * v.z;
                return toWorld ? toWorld->vector(w) : w;
            };
            hit.dpdu = hit.shadingDpdu = axesToWorld(suv.dpdu);
            hit.dpdv = hit.shadingDpdv = axesToWorld(suv.dpdv);
        }
        hit.material = s.material;
        hit.emitter = s.emitter;
        hit.media = s.media;
        return true;
    }
    const TriangleMesh& m = (*meshes)[static_cast<size_t>(info.mesh)];
    const auto& tri = m.triangles[rh.hit.primID];
    Vec3 p0 = m.positions[tri[0]], p1 = m.positions[tri[1]], p2 = m.positions[tri[2]];
    const Vec3 nObject = normalize(cross(p1 - p0, p2 - p0));
    hit.ng = normalToWorld(nObject);
    hit.ns = hit.ng;
    const float b1 = rh.hit.u, b2 = rh.hit.v, b0 = 1 - b1 - b2;  // Embree's barycentrics
    if (surfaceDerivatives_) {
        const std::array<Vec2, 3> uv = m.triangleUvs(rh.hit.primID);
        hit.uv = uv[0] * b0 + uv[1] * b1 + uv[2] * b2;
        // ∂p/∂u, ∂p/∂v of the plane through the three vertices and their uvs (pbrt-v4
        // Triangle), or any tangents when the uvs do not span it.
        const Vec2 duv02 = uv[0] - uv[2], duv12 = uv[1] - uv[2];
        const Vec3 dp02 = p0 - p2, dp12 = p1 - p2;
        const float det = duv02.x * duv12.y - duv02.y * duv12.x;
        Vec3 dpdu, dpdv;
        if (std::abs(det) >= 1e-9f) {
            dpdu = (dp02 * duv12.y - dp12 * duv02.y) / det;
            dpdv = (dp12 * duv02.x - dp02 * duv12.x) / det;
        }
        if (!(std::abs(det) >= 1e-9f) || !(lengthSquared(cross(dpdu, dpdv)) > 0)) {
            const Frame f(nObject);
            dpdu = f.s;
            dpdv = f.t;
        }
        hit.dpdu = hit.shadingDpdu = toWorld ? toWorld->vector(dpdu) : dpdu;
        hit.dpdv = hit.shadingDpdv = toWorld ? toWorld->vector(dpdv) : dpdv;
    }
    if (!m.normals.empty()) {
        Vec3 n = m.normals[tri[0]] * b0 + m.normals[tri[1]] * b1 + m.normals[tri[2]] * b2;
        if (toObject) n = toObject->transposedVector(n);
        float len = length(n);
        if (len > 0) {
            n = n / len;
            hit.ns = dot(n, hit.ng) < 0 ? -n : n;
            if (surfaceDerivatives_) {
                // pbrt-v4's shading tangents: dpdu made perpendicular to ns, and ns × it.
                Vec3 ts = cross(hit.ns, hit.dpdu);
                if (lengthSquared(ts) > 0) {
                    hit.shadingDpdu = cross(ts, hit.ns);
                    hit.shadingDpdv = ts;
                } else {
                    const Frame f(hit.ns);
                    hit.shadingDpdu = f.s;
                    hit.shadingDpdv = f.t;
                }
            }
        }
    }
    hit.material = info.material;
    hit.emitter = info.emitter;
    hit.media = m.media;
    return true;
}

bool Scene::occluded(const Ray& r) const {
    if (!traceable(r)) return true;  // nothing known to be visible along it: no light through
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay ray = toEmbree(r);
    rtcOccluded1(world_.scene, &ctx, &ray);
    return ray.tfar < 0;
}

bool Scene::intersect(const Ray& ray, int& medium, Rng& rng, SurfaceHit& hit, RGB& T) const {
    T = RGB(1.0f);
    if (!hasMedia()) return intersect(ray, hit);
    // Stretch by stretch between boundaries, in units of distance for the media.
    const float len = length(ray.d);
    Ray r = ray;
    float offset = 0;  // the ray parameter of r's origin along `ray`
    for (int crossing = 0; crossing < kMaxCrossings; ++crossing) {
        const bool found = intersect(r, hit, Hits::SurfacesAndBoundaries);
        if (medium >= 0) {
            const float end = found ? hit.t : r.tfar;
            T *= desc_.media[static_cast<size_t>(medium)].transmittance(Ray{r.o, r.d / len, 0.0f},
                                                                        end * len, rng);
        }
        if (!found) return false;
        if (hit.material >= 0) {
            hit.t += offset;
            return true;
        }
        if (T.isBlack()) return false;
        // A boundary: into the medium on its far side, and on from just past it.
        medium = hit.media.toward(r.d, hit.ng, medium);
        offset += hit.t;
        const float tfar = r.tfar - hit.t;
        r = spawnRay(hit.p, hit.ng, r.d, epsilon_);
        r.tfar = tfar;
    }
    return false;
}

int Scene::enclosingMedium(Vec3 p) const {
    // Not along an axis: a box's faces and edges are seldom met exactly.
    const Vec3 d = normalize(Vec3(0.5377f, 0.6481f, 0.5393f));
    Ray r{p, d, 0.0f};
    for (int crossing = 0; crossing < kMaxCrossings; ++crossing) {
        SurfaceHit hit;
        if (!intersect(r, hit, Hits::SurfacesAndBoundaries)) return -1;
        if (hit.media.isTransition()) return hit.media.toward(-d, hit.ng, -1);
        r = spawnRay(hit.p, hit.ng, d, epsilon_);  // a surface within one medium: on past it
    }
    return -1;
}

RGB Scene::transmittance(const Ray& ray, int medium, Rng& rng) const {
    if (!hasMedia()) return occluded(ray) ? RGB(0.0f) : RGB(1.0f);
    SurfaceHit hit;
    RGB T;
    return intersect(ray, medium, rng, hit, T) ? RGB(0.0f) : T;
}

}  // namespace pm
