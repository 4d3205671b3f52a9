// The Scene's ray queries at the edge of what Embree takes: a ray with a NaN, infinite or
// out-of-range origin or direction is a miss (Embree would abort on it), one just inside the
// range is traced; a scene beyond the coordinate limit is refused when it is built.
#include "scene/scene.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "expect_error.h"
#include "scene/coordinate_limit.h"

namespace pm {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// The unit square [0, 1]² at z = 0 under a point light.
SceneDescription unitSquare() {
    SceneDescription d;
    d.source = "square";
    d.materials.push_back(Material{});
    d.meshes.push_back(makeQuad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0));
    d.lights.push_back(Light::point({0.5f, 0.5f, 1}, RGB(1)));
    return d;
}

TEST(Scene, RaysEmbreeCannotTakeAreMissesAndBlocked) {
    const Scene scene(unitSquare());
    // Each would hit the square if it were traced; Embree's RayK::valid() refuses each.
    const std::vector<Ray> invalid = {
        {{0.5f, 0.5f, 1e30f}, {0, 0, -1}},      {{0.5f, 0.5f, 2e18f}, {0, 0, -1}},
        {{0.5f, 0.5f, kInf}, {0, 0, -1}},       {{kNaN, 0.5f, 1}, {0, 0, -1}},
        {{0.5f, 0.5f, 1}, {0, 0, -1e30f}},      {{0.5f, 0.5f, 1}, {0, 0, -kInf}},
        {{0.5f, 0.5f, 1}, {kNaN, kNaN, kNaN}},  {{0.5f, 0.5f, 1}, {0, 0, -1}, kNaN},
        {{0.5f, 0.5f, 1}, {0, 0, -1}, 0, kNaN},
    };
    for (const Ray& r : invalid) {
        EXPECT_FALSE(traceable(r));
        SurfaceHit hit;
        EXPECT_FALSE(scene.intersect(r, hit)) << r.o.z << " " << r.d.z;
        // A shadow ray nobody can trace lets no light through.
        EXPECT_TRUE(scene.occluded(r)) << r.o.z << " " << r.d.z;
    }
}

TEST(Scene, RaysJustInsideEmbreesRangeAreTraced) {
    const Scene scene(unitSquare());
    const Ray far{{0.5f, 0.5f, kMaxRayComponent}, {0, 0, -1}};
    ASSERT_TRUE(traceable(far));
    SurfaceHit hit;
    ASSERT_TRUE(scene.intersect(far, hit));
    EXPECT_FLOAT_EQ(hit.t, kMaxRayComponent);
    EXPECT_TRUE(scene.occluded(far));
    const Ray away{{0.5f, 0.5f, 1}, {0, 0, 1}};
    EXPECT_FALSE(scene.intersect(away, hit));
    EXPECT_FALSE(scene.occluded(away));
}

TEST(Scene, RefusesShapesLightsAndCamerasBeyondTheCoordinateLimit) {
    SceneDescription quad = unitSquare(), sphere = unitSquare(), light = unitSquare(),
                     instance = unitSquare(), camera = unitSquare(), lens = unitSquare();
    quad.meshes.push_back(makeQuad({1e20f, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0));
    sphere.spheres.push_back({{0, 0, 0}, 2e17f, 0});
    light.lights.push_back(Light::point({0, -1e22f, 0}, RGB(1)));
    instance.prototypes.push_back({"p", {makeQuad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0)}, {}});
    Affine3 far;
    far.m[0][0] = 1e18f;
    instance.instances.push_back({0, far});
    camera.camera.position = {0, 0, 1e22f};
    lens.camera.lensRadius = 1e30f;
    for (SceneDescription* d : {&quad, &sphere, &light, &instance, &camera, &lens}) {
        const std::string what = test::errorMessage([&] { Scene s(std::move(*d)); });
        EXPECT_EQ(what.rfind("square: ", 0), 0u) << what;
        EXPECT_NE(what.find("is beyond ±1e17"), std::string::npos) << what;
    }
}

/// A sphere of radius 1 / scale in its own space, placed at radius 1 by `scale`, seen from z;
/// nothing else but the light.
SceneDescription scaledInstance(float scale, float cameraZ) {
    SceneDescription d = unitSquare();
    d.meshes.clear();
    d.prototypes.push_back({"ball", {}, {{{0, 0, 0}, 1 / scale, 0}}});
    Affine3 t;
    for (int i = 0; i < 3; ++i) t.m[i][i] = scale;
    d.instances.push_back({0, t, {"scene.json", 7, 5}});
    d.camera.position = {0, 0, cameraZ};
    return d;
}

TEST(Scene, RefusesInstanceTransformsEmbreeCannotInvertInSinglePrecision) {
    // Embree's float inverse: a determinant of 1e-48 underflows (NaN rays, an abort), one of
    // 1e39 overflows (an inverse of 0: every ray into the object starts at its origin).
    for (float scale : {1e-16f, 1e13f}) {
        const std::string what = test::errorMessage([&] { Scene s(scaledInstance(scale, 10)); });
        EXPECT_EQ(what.rfind("scene.json:7:5: instance 0 (object 'ball'): its transform scales "
                             "volumes by ",
                             0),
                  0u)
            << what;
        EXPECT_NE(what.find("beyond the single-precision range Embree inverts it in"),
                  std::string::npos)
            << what;
    }
}

TEST(Scene, RefusesAnInstanceWhoseOwnSpaceTheScenesRaysOverflow) {
    // Rays from z = 2e6 lie 2e18 out in the ball's space (scale 1e-12): Embree aborted there.
    const std::string what = test::errorMessage([] { Scene s(scaledInstance(1e-12f, 2e6f)); });
    EXPECT_EQ(what.rfind("scene.json:7:5: instance 0 (object 'ball'): its transform shrinks ", 0),
              0u)
        << what;
    EXPECT_NE(what.find("beyond the ±1.8e18 Embree traces"), std::string::npos) << what;
}

TEST(Scene, ASphereInAnInstanceThatShrinksItIsHitFromFar) {
    // From z = 1e6 the rays lie 1e18 out in the ball's space, with |d| = 1e12: |d|² r² = 1e48
    // overflowed the sphere intersector's float (a miss) before it worked in double.
    const Scene scene(scaledInstance(1e-12f, 1e6f));
    SurfaceHit hit;
    ASSERT_TRUE(scene.intersect(scene.camera().generateRay(256, 256), hit));
    EXPECT_NEAR(hit.t, 1e6f - 1, 0.1f);
    EXPECT_NEAR(hit.p.z, 1, 0.1f);
}

TEST(Scene, TakesAndTracesASceneAtTheCoordinateLimit) {
    // Directional and environment photons start farthest out (Light::setSceneBounds).
    SceneDescription d = unitSquare();
    const float m = kMaxCoordinate;
    d.spheres.push_back({{m - 1, m - 1, m - 1}, 1, 0});
    d.spheres.push_back({{1 - m, 1 - m, 1 - m}, 1, 0});
    d.lights.push_back(Light::directional({1, -1, 1}, RGB(1)));
    d.lights.push_back(Light::environment(RGB(1)));
    d.camera.position = {m, -m, m};
    d.camera.lookAt = {0, 0, 0};
    const Scene scene(std::move(d));
    for (const Light& l : scene.lights())
        for (float u : {0.0f, 0.5f, 0.999f}) {
            const EmittedPhoton e = l.emit(u, u, u, 1 - u);
            EXPECT_TRUE(traceable(Ray{e.origin, e.direction}));
        }
    EXPECT_TRUE(traceable(scene.camera().generateRay(0, 0)));
}

}  // namespace
}  // namespace pm
