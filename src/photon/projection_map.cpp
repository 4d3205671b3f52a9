#include "photon/projection_map.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/affine.h"
#include "core/bounds.h"
#include "core/parallel.h"
#include "core/sampling.h"
#include "scene/scene.h"

namespace pm {
namespace {

constexpr size_t kTrianglesPerChunk = 64;
constexpr int kSamplesPerEdge = 8;
constexpr size_t kBoundarySamples = 4 * static_cast<size_t>(kSamplesPerEdge);

float angleBetween(Vec3 a, Vec3 b) { return std::acos(std::clamp(dot(a, b), -1.0f, 1.0f)); }

/// The points of a cell's boundary in sample space, walked around its four edges.
std::array<std::pair<float, float>, kBoundarySamples> cellBoundary(int x, int y, int res) {
    std::array<std::pair<float, float>, kBoundarySamples> pts;
    size_t n = 0;
    float x0 = static_cast<float>(x) / res, x1 = static_cast<float>(x + 1) / res;
    float y0 = static_cast<float>(y) / res, y1 = static_cast<float>(y + 1) / res;
    // Keep samples strictly inside [0,1) so that every warp is evaluated in its domain.
    auto clamp01 = [](float v) { return std::min(v, 1.0f - 1e-6f); };
    for (int i = 0; i < kSamplesPerEdge; ++i) {
        float f = static_cast<float>(i) / kSamplesPerEdge;
        pts[n++] = {x0 + f * (x1 - x0), y0};
        pts[n++] = {clamp01(x1), y0 + f * (y1 - y0)};
        pts[n++] = {x1 - f * (x1 - x0), clamp01(y1)};
        pts[n++] = {x0, y1 - f * (y1 - y0)};
    }
    for (auto& p : pts) p = {clamp01(p.first), clamp01(p.second)};
    return pts;
}

}  // namespace

std::vector<BoundingSphere> projectionTargets(const Scene& scene, bool specularOnly) {
    std::vector<BoundingSphere> targets;
    // Medium boundaries (material -1) are global targets, since photons scatter in the media
    // they bound (a fog box lit from outside has no other geometry); the caustic pass wants
    // specular surfaces only.
    auto wanted = [&](int material) {
        if (material < 0) return !specularOnly;
        return !specularOnly ||
               scene.materials()[static_cast<size_t>(material)].mayBeSpecular(scene.materials());
    };
    for (const TriangleMesh& m : scene.meshes()) {
        if (m.emitter >= 0 || !wanted(m.material)) continue;
        for (size_t start = 0; start < m.triangles.size(); start += kTrianglesPerChunk) {
            Bounds3 b;
            size_t end = std::min(m.triangles.size(), start + kTrianglesPerChunk);
            for (size_t t = start; t < end; ++t)
                for (uint32_t v : m.triangles[t]) b.extend(m.positions[v]);
            targets.push_back({b.center(), b.boundingRadius()});
        }
    }
    for (const Sphere& s : scene.spheres())
        if (wanted(s.material)) targets.push_back({s.center, s.radius});
    // Instances: each shape of the prototype by its placed box, so the count grows with the
    // instances, not with their triangles.
    for (const Instance& inst : scene.instances()) {
        const auto proto = static_cast<size_t>(inst.prototype);
        const Prototype& p = scene.prototypes()[proto];
        const std::vector<Bounds3>& boxes = scene.prototypeShapeBounds(proto);
        for (size_t i = 0; i < boxes.size(); ++i) {
            bool isMesh = i < p.meshes.size();
            if (boxes[i].empty() ||
                !wanted(isMesh ? p.meshes[i].material : p.spheres[i - p.meshes.size()].material))
                continue;
            Bounds3 b = transformBounds(inst.toWorld, boxes[i]);
            targets.push_back({b.center(), b.boundingRadius()});
        }
    }
    return targets;
}

ProjectionMap ProjectionMap::all() { return ProjectionMap(); }

ProjectionCells::ProjectionCells(const Light& light, int res)
    : resolution(res),
      directional(light.type() == LightType::Directional),
      center(light.projectionCenter()),
      spread(light.projectionSpread()),
      mid(static_cast<size_t>(res) * static_cast<size_t>(res)),
      extent(mid.size()) {
    parallelFor(mid.size(), [&](size_t i) {
        const int cell = static_cast<int>(i), x = cell % res, y = cell / res;
        // Bound the cell: a cone of directions, or a disc of origins for directional light.
        auto warp = [&](float u, float v) {
            EmittedPhoton e = light.emit(u, v, 0.5f, 0.5f);
            return directional ? e.origin : e.direction;
        };
        auto distance = [&](Vec3 a, Vec3 b) {
            return directional ? length(a - b) : angleBetween(a, b);
        };
        mid[i] = light.emit((x + 0.5f) / res, (y + 0.5f) / res, 0.5f, 0.5f);
        const Vec3 midPoint = directional ? mid[i].origin : mid[i].direction;
        std::array<Vec3, kBoundarySamples> boundary;
        const std::array<std::pair<float, float>, kBoundarySamples> uv = cellBoundary(x, y, res);
        for (size_t k = 0; k < uv.size(); ++k) boundary[k] = warp(uv[k].first, uv[k].second);
        float far = 0, step = 0;
        for (size_t k = 0; k < boundary.size(); ++k) {
            far = std::max(far, distance(boundary[k], midPoint));
            step = std::max(step, distance(boundary[k], boundary[(k + 1) % boundary.size()]));
        }
        // The boundary between two samples lies within one sample spacing of them.
        extent[i] = far + step;
    });
}

ProjectionMap::ProjectionMap(const ProjectionCells& cells,
                             const std::vector<BoundingSphere>& targets)
    : resolution_(cells.resolution) {
    occupied_.clear();
    // Cells are independent: mark them in parallel, then list the occupied ones in order.
    std::vector<uint8_t> marked(cells.mid.size(), 0);
    parallelFor(marked.size(), [&](size_t i) {
        const EmittedPhoton& mid = cells.mid[i];
        const float extent = cells.extent[i];
        bool seen = false;
        for (const BoundingSphere& t : targets) {
            if (cells.directional) {
                // Distance from the sphere's centre to the cell's tube of parallel rays.
                Vec3 rel = t.center - mid.origin;
                Vec3 perp = rel - mid.direction * dot(rel, mid.direction);
                seen = length(perp) <= t.radius + extent;
            } else {
                // The target seen from the light's centre, grown by the light's own size.
                Vec3 rel = t.center - cells.center;
                float dist = length(rel);
                float r = t.radius + cells.spread;
                seen = dist <= r ||
                       angleBetween(rel / dist, mid.direction) <= extent + std::asin(r / dist);
            }
            if (seen) break;
        }
        marked[i] = seen;
    });
    for (size_t cell = 0; cell < marked.size(); ++cell)
        if (marked[cell]) occupied_.push_back(static_cast<uint32_t>(cell));
}

ProjectionMap ProjectionMap::all(int resolution) {
    ProjectionMap map;
    map.resolution_ = resolution;
    map.occupied_.resize(static_cast<size_t>(resolution) * static_cast<size_t>(resolution));
    for (size_t c = 0; c < map.occupied_.size(); ++c) map.occupied_[c] = static_cast<uint32_t>(c);
    return map;
}

void ProjectionMap::sample(float u0, float u1, float u2, float& s1, float& s2) const {
    size_t n = occupied_.size();
    sampleCell(std::min(n - 1, static_cast<size_t>(u0 * static_cast<float>(n))), u1, u2, s1, s2);
}

void ProjectionMap::sampleCell(size_t i, float u1, float u2, float& s1, float& s2) const {
    uint32_t cell = occupied_[i];
    float inv = 1.0f / static_cast<float>(resolution_);
    const uint32_t column = cell % resolution_, row = cell / resolution_;
    s1 = std::min((static_cast<float>(column) + u1) * inv, 1.0f - 0x1p-24f);
    s2 = std::min((static_cast<float>(row) + u2) * inv, 1.0f - 0x1p-24f);
}

}  // namespace pm
