// The pbrt transform operations against matrices computed by hand, and the CTM directives
// through the parser (a point light placed by each).
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "io/pbrt/pbrt_scene.h"
#include "io/pbrt/transform.h"

namespace pm::pbrt {
namespace {

void expectNear(Vec3 a, Vec3 b, float tol = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

void expectMatrix(const Transform& t, const double (&m)[4][4]) {
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) EXPECT_NEAR(t.m[i][j], m[i][j], 1e-12) << i << "," << j;
}

TEST(PbrtTransform, Translate) {
    expectMatrix(Transform::translate({1, 2, 3}),
                 {{1, 0, 0, 1}, {0, 1, 0, 2}, {0, 0, 1, 3}, {0, 0, 0, 1}});
}

TEST(PbrtTransform, Scale) {
    expectMatrix(Transform::scale({2, -1, 0.5f}),
                 {{2, 0, 0, 0}, {0, -1, 0, 0}, {0, 0, 0.5, 0}, {0, 0, 0, 1}});
    EXPECT_LT(Transform::scale({-1, 1, 1}).det3(), 0);
}

TEST(PbrtTransform, RotateAboutZAndAnAxis) {
    // 90 degrees about z: x -> y, y -> -x.
    expectMatrix(Transform::rotate(90, {0, 0, 2}),
                 {{0, -1, 0, 0}, {1, 0, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}});
    // 120 degrees about (1,1,1) permutes the axes: x -> y -> z -> x.
    Transform r = Transform::rotate(120, {1, 1, 1});
    expectNear(r.vector({1, 0, 0}), {0, 1, 0});
    expectNear(r.vector({0, 1, 0}), {0, 0, 1});
}

TEST(PbrtTransform, LookAtIsLeftHanded) {
    // Eye at (0,0,-5) looking at the origin, up +y: camera +z is world +z, +y is +y, and
    // pbrt's right (camera +x) is up × dir = +x. cameraFromWorld = translate(0, 0, 5).
    Transform t = Transform::lookAt({0, 0, -5}, {0, 0, 0}, {0, 1, 0});
    expectMatrix(t, {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 5}, {0, 0, 0, 1}});
    // Looking along -z the right is -x.
    Transform back = Transform::lookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0});
    expectNear(back.inverse().vector({1, 0, 0}), {-1, 0, 0});
    EXPECT_THROW(Transform::lookAt({0, 0, 0}, {0, 1, 0}, {0, 1, 0}), Error);
}

TEST(PbrtTransform, ColumnMajorProductInverseNormal) {
    Transform m = Transform::fromColumnMajor({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 4, 5, 6, 1});
    EXPECT_EQ(m, Transform::translate({4, 5, 6}));
    // T · S applies S first.
    Transform ts = Transform::translate({1, 0, 0}) * Transform::scale({2, 2, 2});
    expectNear(ts.point({1, 1, 1}), {3, 2, 2});
    expectNear(ts.inverse().point({3, 2, 2}), {1, 1, 1});
    // A normal under a non-uniform scale stays perpendicular to the transformed surface.
    Transform s = Transform::scale({1, 4, 1});
    Vec3 tangent = s.vector({1, -1, 0}), n = s.normal({1, 1, 0});
    EXPECT_NEAR(dot(tangent, n), 0, 1e-6);
}

/// The world position of a point light at the origin after `ctm` (in pbrt's coordinates:
/// the loader mirrors x into ours, and the default camera keeps that mirror).
Vec3 lightAfter(const std::string& ctm) {
    std::string text =
        "WorldBegin\n" + ctm + "\nLightSource \"point\"\nShape \"sphere\" \"float radius\" 0.1\n";
    SceneDescription d = parsePbrtScene(text, "t.pbrt", ".", nullptr);
    Vec3 p = d.lights.at(0).position();
    return {-p.x, p.y, p.z};
}

TEST(PbrtTransform, DirectivesComposeAsPbrt) {
    expectNear(lightAfter("Translate 1 2 3"), {1, 2, 3});
    expectNear(lightAfter("Translate 1 0 0 Scale 2 2 2 Translate 1 0 0"), {3, 0, 0});
    expectNear(lightAfter("Rotate 90 0 0 1 Translate 1 0 0"), {0, 1, 0});
    expectNear(lightAfter("Translate 5 5 5 Identity Translate 1 0 0"), {1, 0, 0});
    expectNear(lightAfter("Transform [1 0 0 0 0 1 0 0 0 0 1 0 7 8 9 1]"), {7, 8, 9});
    expectNear(lightAfter("Translate 1 0 0 ConcatTransform [2 0 0 0 0 2 0 0 0 0 2 0 1 1 1 1]"),
               {2, 1, 1});
    expectNear(
        lightAfter("Translate 4 0 0 CoordinateSystem \"a\" Identity CoordSysTransform \"a\""),
        {4, 0, 0});
    expectNear(lightAfter("TransformBegin Translate 9 9 9 TransformEnd Translate 0 1 0"),
               {0, 1, 0});
    expectNear(lightAfter("AttributeBegin Translate 9 9 9 AttributeEnd"), {0, 0, 0});
    // LookAt as a world transform: the origin goes to cameraFromWorld(0) = (0, 0, 5).
    expectNear(lightAfter("LookAt 0 0 -5  0 0 0  0 1 0"), {0, 0, 5});
}

}  // namespace
}  // namespace pm::pbrt
