#include "scene/shape.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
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

void TriangleMesh::swapWinding(size_t i) {
    std::swap(triangles[i][1], triangles[i][2]);
    if (!uvs.empty()) return;
    if (swappedFromFile.empty()) swappedFromFile.resize(triangles.size(), false);
    swappedFromFile[i] = !swappedFromFile[i];
}

std::array<Vec2, 3> TriangleMesh::triangleUvs(size_t i) const {
    if (!uvs.empty()) {
        const auto& t = triangles[i];
        return {Vec2(uvs[t[0]][0], uvs[t[0]][1]), Vec2(uvs[t[1]][0], uvs[t[1]][1]),
                Vec2(uvs[t[2]][0], uvs[t[2]][1])};
    }
    // pbrt-v4's Triangle without uv: (0, 0), (1, 0), (1, 1) in the file's vertex order.
    if (!swappedFromFile.empty() && swappedFromFile[i]) return {Vec2(0, 0), Vec2(1, 1), Vec2(1, 0)};
    return {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1)};
}

SphereUv sphereUv(Vec3 local, float radius) {
    constexpr float kPi = std::numbers::pi_v<float>;
    float phi = std::atan2(local.y, local.x);
    if (phi < 0) phi += 2 * kPi;
    const float cosTheta = std::clamp(local.z, -1.0f, 1.0f);
    const float theta = std::acos(cosTheta);
    const float sinTheta = std::sqrt(std::max(0.0f, 1 - cosTheta * cosTheta));
    const float rxy = std::sqrt(local.x * local.x + local.y * local.y);
    const float cosPhi = rxy > 0 ? local.x / rxy : 1, sinPhi = rxy > 0 ? local.y / rxy : 0;
    SphereUv s;
    s.uv = Vec2(phi / (2 * kPi), (kPi - theta) / kPi);
    // pbrt-v4 Sphere: ∂p/∂u = φmax (−y, x, 0), ∂p/∂v = (θmax − θmin)(z cos φ, z sin φ, −r sin θ)
    // with φmax = 2π, θmin = π, θmax = 0.
    const Vec3 p = local * radius;
    s.dpdu = Vec3(-p.y, p.x, 0) * (2 * kPi);
    s.dpdv = Vec3(p.z * cosPhi, p.z * sinPhi, -radius * sinTheta) * -kPi;
    return s;
}

TriangleMesh makeQuad(Vec3 corner, Vec3 edge1, Vec3 edge2, int material) {
    TriangleMesh mesh;
    mesh.positions = {corner, corner + edge1, corner + edge1 + edge2, corner + edge2};
    // Counter-clockwise seen from edge1 x edge2, so Embree's normal points that way.
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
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
