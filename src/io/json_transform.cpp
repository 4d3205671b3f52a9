#include "io/json_transform.h"

#include <array>
#include <string>

namespace pm {
namespace {

/// Three numbers, or one number for all three axes.
Vec3 scaleFactors(const JsonValue& v) {
    Vec3 s;
    if (v.node.is_array()) {
        s = v.vec3();
    } else {
        float k = v.number();
        s = {k, k, k};
    }
    if (s.x == 0 || s.y == 0 || s.z == 0) v.fail("a scale factor of 0 flattens the shape");
    return s;
}

pbrt::Transform rotation(const JsonValue& v) {
    JsonObject o(v);
    JsonValue axisValue = o["axis"];
    Vec3 axis = axisValue.vec3();
    if (!(lengthSquared(axis) > 0)) axisValue.fail("the rotation axis must not be zero");
    float angle = o["angle"].number();
    o.warnUnknownKeys();
    return pbrt::Transform::rotate(angle, axis);
}

pbrt::Transform matrix(const JsonValue& v) {
    v.arraySize(16);
    pbrt::Transform t;
    for (int i = 0; i < 16; ++i) t.m[i / 4][i % 4] = v[size_t(i)].number();
    const auto& last = t.m[3];
    if (last[0] != 0 || last[1] != 0 || last[2] != 0 || last[3] != 1)
        v.fail("the last row must be 0 0 0 1 (an affine map), got " + v[12].node.dump() + " " +
               v[13].node.dump() + " " + v[14].node.dump() + " " + v[15].node.dump());
    if (!t.affine().inverse()) v.fail("the matrix is singular");
    return t;
}

pbrt::Transform operation(const JsonValue& v) {
    JsonObject o(v);
    if (v.node.size() != 1)
        o.fail(
            "a transform operation has exactly one key (translate, scale, rotate or matrix), "
            "got " +
            std::to_string(v.node.size()));
    const std::string key = v.node.begin().key();
    JsonValue arg = o[key];
    if (key == "translate") return pbrt::Transform::translate(arg.vec3());
    if (key == "scale") return pbrt::Transform::scale(scaleFactors(arg));
    if (key == "rotate") return rotation(arg);
    if (key == "matrix") return matrix(arg);
    arg.fail("unknown transform operation '" + key + "' (known: translate, scale, rotate, matrix)");
}

}  // namespace

pbrt::Transform jsonRotation(const JsonValue& v) {
    if (!v.node.is_array()) return rotation(v);
    pbrt::Transform t;
    const size_t n = v.arraySize(-1);
    for (size_t i = 0; i < n; ++i) t = rotation(v[i]) * t;
    return t;
}

pbrt::Transform jsonTransform(const JsonValue& v) {
    pbrt::Transform t;
    if (v.node.is_array()) {
        const size_t n = v.arraySize(-1);  // 0: the identity
        // Points are column vectors: each later operation multiplies from the left.
        for (size_t i = 0; i < n; ++i) t = operation(v[i]) * t;
    } else {
        t = operation(v);
    }
    if (!t.affine().inverse()) v.fail("the transform is singular or beyond float range");
    return t;
}

}  // namespace pm
