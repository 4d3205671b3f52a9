#include "scene/shape.h"

namespace pm {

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
