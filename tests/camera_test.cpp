// Camera::project as the inverse of generateRay, and the pixel area it implies.
#include "scene/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

#include "core/error.h"
#include "core/sampling.h"
#include "io/scene_json.h"
#include "render/light_tracer.h"
#include "scene/scene.h"

namespace pm {
namespace {

CameraDesc wideCamera() {
    CameraDesc d;
    d.position = {0.3f, -2, 1};
    d.lookAt = {0, 0, 0.2f};
    d.up = {0, 0, 1};
    d.fovDeg = 50;
    d.width = 64;
    d.height = 40;
    return d;
}

TEST(Camera, ProjectInvertsGenerateRay) {
    Camera camera(wideCamera());
    Vec3 forward = normalize(camera.desc().lookAt - camera.desc().position);
    for (float y : {0.5f, 7.25f, 20.0f, 39.5f})
        for (float x : {0.5f, 13.75f, 32.0f, 63.5f}) {
            Ray r = camera.generateRay(x, y);
            std::optional<FilmPoint> fp = camera.project(r.o + r.d * 3.7f);
            ASSERT_TRUE(fp.has_value());
            EXPECT_NEAR(fp->x, x, 1e-3f);
            EXPECT_NEAR(fp->y, y, 1e-3f);
            EXPECT_NEAR(fp->cosTheta, dot(r.d, forward), 1e-5f);
        }
}

TEST(Camera, ProjectRejectsPointsBehindOrOutside) {
    Camera camera(wideCamera());
    const Vec3 o = camera.desc().position;
    Vec3 forward = normalize(camera.desc().lookAt - o);
    EXPECT_FALSE(camera.project(o - forward).has_value());
    Ray corner = camera.generateRay(0, 0);
    EXPECT_TRUE(camera.project(o + normalize(corner.d + forward * 0.01f)).has_value());
    EXPECT_FALSE(camera.project(o + normalize(corner.d - forward * 0.01f)).has_value());
}

TEST(Camera, PixelAreasSumToTheImagePlane) {
    // 50° across the shorter (vertical) axis: the plane at distance 1 is 2 tan 25° high and
    // 64/40 of that wide.
    Camera camera(wideCamera());
    float h = 2 * std::tan(25.0f * kPi / 180.0f), w = h * 64.0f / 40.0f;
    EXPECT_NEAR(camera.pixelArea() * 64 * 40, w * h, 1e-5f * w * h);
}

TEST(Camera, ThinLensRaysMeetOnThePlaneOfFocus) {
    CameraDesc d = wideCamera();
    d.lensRadius = 0.05f;
    d.focalDistance = 1.5f;
    Camera lens(d), pinhole(wideCamera());
    EXPECT_FALSE(lens.isPinhole());
    Vec3 forward = normalize(d.lookAt - d.position);
    for (auto [x, y] : {std::pair{3.5f, 7.25f}, {32.0f, 20.0f}, {60.0f, 38.5f}}) {
        Ray centre = pinhole.generateRay(x, y);
        // The point on the plane of focus that the pixel's pinhole ray reaches.
        Vec3 focus = centre.o + centre.d * (1.5f / dot(centre.d, forward));
        for (auto [u, v] : {std::pair{0.1f, 0.9f}, {0.5f, 0.5f}, {0.97f, 0.2f}}) {
            Ray r = lens.generateRay(x, y, u, v);
            EXPECT_NEAR(length(r.d), 1.0f, 1e-5f);
            // From the lens disc (radius 0.05 around the position, across the view axis)...
            Vec3 off = r.o - d.position;
            EXPECT_LE(length(off), 0.05f + 1e-6f);
            EXPECT_NEAR(dot(off, forward), 0.0f, 1e-6f);
            // ...through the same point of focus.
            float t = dot(focus - r.o, r.d);
            EXPECT_LT(length(r.o + r.d * t - focus), 1e-4f);
        }
        EXPECT_EQ(lens.generateRay(x, y, 0.5f, 0.5f).o, d.position);  // the centre: pinhole
    }
    // Focal distance 0 focuses on look_at.
    d.focalDistance = 0;
    Camera atLookAt(d);
    Ray a = atLookAt.generateRay(32, 20, 0.1f, 0.1f), b = atLookAt.generateRay(32, 20, 0.9f, 0.6f);
    Vec3 c = d.lookAt;  // pixel (32, 20) is the image centre
    EXPECT_LT(length(cross(c - a.o, a.d)), 1e-4f);
    EXPECT_LT(length(cross(c - b.o, b.d)), 1e-4f);
}

TEST(Camera, LensKeysInTheSceneFile) {
    auto scene = [](const std::string& lens) {
        return R"({"camera": {"position": [0, -3, 1], "look_at": [0, 0, 0], )" + lens + R"(},
  "materials": {"m": {"diffuse": [0.5, 0.5, 0.5]}},
  "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}],
  "lights": [{"type": "point", "position": [0, 0, 3], "power": [1, 1, 1]}]})";
    };
    SceneDescription d =
        parseScene(scene(R"("lens_radius": 0.1, "focal_distance": 2.5)"), "s.json", ".", nullptr);
    EXPECT_FLOAT_EQ(d.camera.lensRadius, 0.1f);
    EXPECT_FLOAT_EQ(d.camera.focalDistance, 2.5f);
    try {
        parseScene(scene(R"("lens_radius": -1)"), "s.json", ".", nullptr);
        FAIL() << "negative lens radius accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("camera.lens_radius: must be >= 0"), std::string::npos)
            << e.what();
    }
    // The light tracer splats into a pinhole only, and says so.
    d.render.integrator = Integrator::Light;
    Scene withLens(std::move(d));
    Stats stats;
    EXPECT_THROW(traceLightImage(withLens, Progress::Style::Quiet, stats), Error);
}

}  // namespace
}  // namespace pm
