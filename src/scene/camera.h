// Perspective camera: a pinhole, or a thin lens for depth of field. World space is right-handed:
// looking along +y with up +z puts +x on the right of the image. Pixel (0, 0) is the top-left
// corner of the image.
#pragma once

#include <optional>

#include "core/ray.h"
#include "core/vec2.h"
#include "core/vec3.h"

namespace pm {

struct CameraDesc {
    Vec3 position{0, 0, 0};
    Vec3 lookAt{0, 0, -1};
    Vec3 up{0, 1, 0};
    float fovDeg = 40.0f;  ///< field of view across the shorter image axis (as pbrt), degrees
    int width = 512;
    int height = 512;
    /// Thin lens (pbrt's lensradius, focaldistance): 0 is a pinhole. Points at focalDistance
    /// along the view axis are sharp; 0 focuses on lookAt.
    float lensRadius = 0;
    float focalDistance = 0;
};

/// Where a world point appears on the film.
struct FilmPoint {
    float x, y;      ///< film position in pixels, as generateRay takes it
    float cosTheta;  ///< cosine between the forward axis and the ray to the point
};

class Camera {
  public:
    explicit Camera(const CameraDesc& desc);
    const CameraDesc& desc() const { return desc_; }
    int width() const { return desc_.width; }
    int height() const { return desc_.height; }
    /// Primary ray through film position (x, y) in pixels, x right and y down.
    /// With a thin lens, (lensU, lensV) in [0,1)² picks the point on the lens (concentric disc
    /// map; the default is its centre, the pinhole ray).
    Ray generateRay(float x, float y, float lensU = 0.5f, float lensV = 0.5f) const;
    bool isPinhole() const { return !(desc_.lensRadius > 0); }
    /// The inverse of generateRay: where p appears on the film; nullopt when p lies behind the
    /// camera or outside the image grown by `margin` pixels on each side (a pixel filter's
    /// reach). Pinhole cameras only (a thin lens images a point onto a disc).
    std::optional<FilmPoint> project(Vec3 p, Vec2 margin = {}) const;
    /// Area of one pixel on the image plane at distance 1 along the forward axis; the pixel's
    /// solid angle is pixelArea() · cos³θ.
    float pixelArea() const;
    /// The footprint of a pixel on the plane through p of normal n, as pbrt-v4's
    /// Approximate_dp_dxy: where the camera's narrowest pixel, turned to look at p, meets that
    /// plane, as the offsets ∂p/∂x, ∂p/∂y from p, scaled by max(1/8, 1/√spp) (the samples of a
    /// pixel cover it between them). A function of p and n alone, so every ray that reaches a
    /// point (camera, gather, photon) filters its textures alike.
    void footprint(Vec3 p, Vec3 n, int spp, Vec3& dpdx, Vec3& dpdy) const;

  private:
    CameraDesc desc_;
    Vec3 forward_, right_, up_;
    float tanHalfX_, tanHalfY_;
    float focalDistance_ = 1;
    /// The smallest angle between the rays through neighbouring pixels along x and along y,
    /// over the image's diagonal (pbrt-v4's FindMinimumDifferentials).
    float minAngleX_ = 0, minAngleY_ = 0;
};

}  // namespace pm
