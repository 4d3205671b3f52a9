#include "scene/shape.h"

#include <algorithm>
#include <map>
#include <tuple>
#include <utility>

namespace pm {

bool isClosed(const TriangleMesh& mesh) {
    // Vertices by position, so meshes split at creases (one vertex per normal) still close.
    using Key = std::tuple<float, float, float>;
    std::map<Key, uint32_t> ids;
    std::vector<uint32_t> id(mesh.positions.size());
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        const Vec3 p = mesh.positions[i];
        id[i] = ids.emplace(Key{p.x, p.y, p.z}, uint32_t(ids.size())).first->second;
    }
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    for (const auto& tri : mesh.triangles)
        for (int k = 0; k < 3; ++k) {
            uint32_t a = id[tri[k]], b = id[tri[(k + 1) % 3]];
            if (a == b) continue;
            ++edges[{std::min(a, b), std::max(a, b)}];
        }
    if (edges.empty()) return false;
    return std::all_of(edges.begin(), edges.end(), [](const auto& e) { return e.second == 2; });
}

TriangleMesh makeQuad(Vec3 corner, Vec3 edge1, Vec3 edge2, int material) {
    TriangleMesh mesh;
    mesh.positions = {corner, corner + edge1, corner + edge1 + edge2, corner + edge2};
    // Counter-clockwise seen from edge1 x edge2, so Embree's normal points that way.
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    mesh.material = material;
    return mesh;
}

Bounds3 boundsOf(const TriangleMesh& mesh) {
    Bounds3 b;
    for (Vec3 p : mesh.positions) b.extend(p);
    return b;
}

Bounds3 boundsOf(const Sphere& sphere) {
    const Vec3 r(sphere.radius, sphere.radius, sphere.radius);
    Bounds3 b;
    b.extend(sphere.center - r);
    b.extend(sphere.center + r);
    return b;
}

}  // namespace pm
