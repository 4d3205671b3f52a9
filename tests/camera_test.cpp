// Camera::project as the inverse of generateRay, and the pixel area it implies.
#include "scene/camera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/sampling.h"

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

}  // namespace
}  // namespace pm
