#include "photon/volume_beam.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/error.h"
#include "core/parallel.h"

namespace pm {
namespace {

/// The query's context: Embree hands it to the filter, which records every sphere the ray
/// passes and rejects the hit so that traversal goes on (each sphere may report its entry
/// and its exit: duplicates are removed afterwards).
struct CollectContext {
    RTCIntersectContext context;
    std::vector<BeamPhoton>* out;
};

void collect(const RTCFilterFunctionNArguments* args) {
    auto* c = reinterpret_cast<CollectContext*>(args->context);  // NOLINT: Embree's C idiom
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        c->out->push_back({RTCHitN_primID(args->hit, args->N, i), 0.0f, 0.0f});
        args->valid[i] = 0;
    }
}

}  // namespace

VolumeBeamMap::VolumeBeamMap(RTCDevice device, const PhotonMap& volume, uint32_t k,
                             float maxRadius) {
    if (volume.empty() || k == 0) return;
    const size_t n = volume.size();
    spheres_.resize(4 * n + 4);  // Embree reads 16 bytes past the last point's start
    parallelForRanges(n, 256, [&](size_t begin, size_t end) {
        std::vector<PhotonNeighbor> scratch(k + 1);
        for (size_t i = begin; i < end; ++i) {
            const Vec3 p = volume[i].position;
            // k + 1: the photon finds itself first.
            const KNearestResult found = volume.kNearest(p, k + 1, maxRadius, scratch);
            float r = found.size() > k ? std::sqrt(found.maxDistance2) : maxRadius;
            if (!(r > 0) || !std::isfinite(r)) r = std::isfinite(maxRadius) ? maxRadius : 0.0f;
            spheres_[4 * i] = p.x;
            spheres_[4 * i + 1] = p.y;
            spheres_[4 * i + 2] = p.z;
            spheres_[4 * i + 3] = r;
        }
    });
    for (size_t i = 0; i < n; ++i) largestRadius_ = std::max(largestRadius_, spheres_[4 * i + 3]);
    scene_ = rtcNewScene(device);
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                               spheres_.data(), 0, 4 * sizeof(float), n);
    rtcSetGeometryIntersectFilterFunction(geometry, collect);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene_, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene_);
    if (rtcGetDeviceError(device) != RTC_ERROR_NONE)
        throw Error("the volume photons' spheres could not be built by Embree");
}

VolumeBeamMap::~VolumeBeamMap() {
    if (scene_) rtcReleaseScene(scene_);
}

VolumeBeamMap::VolumeBeamMap(VolumeBeamMap&& other) noexcept
    : scene_(std::exchange(other.scene_, nullptr)),
      spheres_(std::move(other.spheres_)),
      largestRadius_(other.largestRadius_) {}

VolumeBeamMap& VolumeBeamMap::operator=(VolumeBeamMap&& other) noexcept {
    if (this != &other) {
        if (scene_) rtcReleaseScene(scene_);
        scene_ = std::exchange(other.scene_, nullptr);
        spheres_ = std::move(other.spheres_);
        largestRadius_ = other.largestRadius_;
    }
    return *this;
}

void VolumeBeamMap::along(const Ray& ray, float tEnd, std::vector<BeamPhoton>& out) const {
    out.clear();
    if (!scene_ || !(tEnd > 0)) return;
    CollectContext c{};
    rtcInitIntersectContext(&c.context);
    c.out = &out;
    RTCRayHit rh{};
    rh.ray.org_x = ray.o.x;
    rh.ray.org_y = ray.o.y;
    rh.ray.org_z = ray.o.z;
    rh.ray.dir_x = ray.d.x;
    rh.ray.dir_y = ray.d.y;
    rh.ray.dir_z = ray.d.z;
    // A sphere whose centre projects just before tEnd may be entered only past it: look the
    // largest radius further.
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = tEnd + largestRadius_;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &c.context, &rh);
    std::sort(out.begin(), out.end(),
              [](const BeamPhoton& a, const BeamPhoton& b) { return a.index < b.index; });
    out.erase(
        std::unique(out.begin(), out.end(),
                    [](const BeamPhoton& a, const BeamPhoton& b) { return a.index == b.index; }),
        out.end());
    // The projection onto the line, and the exact distance test.
    size_t kept = 0;
    for (const BeamPhoton& b : out) {
        const size_t i = 4 * size_t{b.index};
        const Vec3 x(spheres_[i], spheres_[i + 1], spheres_[i + 2]);
        const float r = spheres_[i + 3];
        const Vec3 v = x - ray.o;
        const float t = dot(v, ray.d);
        if (!(t >= 0 && t < tEnd)) continue;
        const Vec3 off = v - ray.d * t;
        if (dot(off, off) > r * r) continue;
        out[kept++] = {b.index, t, r};
    }
    out.resize(kept);
    std::sort(out.begin(), out.end(),
              [](const BeamPhoton& a, const BeamPhoton& b) { return a.t < b.t; });
}

}  // namespace pm
