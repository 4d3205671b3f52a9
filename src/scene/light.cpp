#include "scene/light.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/frame.h"
#include "core/sampling.h"

namespace pm {

Light Light::point(Vec3 position, RGB power) {
    Light l;
    l.type_ = LightType::Point;
    l.position_ = position;
    l.power_ = power;
    return l;
}

Light Light::spot(Vec3 position, Vec3 direction, float halfAngleDeg, RGB power) {
    Light l;
    l.type_ = LightType::Spot;
    l.position_ = position;
    l.direction_ = normalize(direction);
    l.cosHalfAngle_ = std::cos(halfAngleDeg * kPi / 180.0f);
    l.power_ = power;
    return l;
}

Light Light::area(Vec3 corner, Vec3 edge1, Vec3 edge2, RGB power) {
    Light l;
    l.type_ = LightType::Area;
    l.corner_ = corner;
    l.edge1_ = edge1;
    l.edge2_ = edge2;
    Vec3 n = cross(edge1, edge2);
    l.area_ = length(n);
    l.normal_ = n / l.area_;
    l.position_ = corner + (edge1 + edge2) * 0.5f;
    l.direction_ = l.normal_;
    l.power_ = power;
    return l;
}

Light Light::directional(Vec3 direction, RGB irradiance) {
    Light l;
    l.type_ = LightType::Directional;
    l.direction_ = normalize(direction);
    l.irradiance_ = irradiance;
    return l;
}

void Light::setSceneBounds(const Bounds3& bounds) {
    if (type_ != LightType::Directional) return;
    // Photons start on a disc perpendicular to the light, one radius before the scene's
    // bounding sphere, covering it entirely; Φ = E · π R².
    discRadius_ = std::max(bounds.boundingRadius(), 1e-6f) * 1.001f;
    position_ = bounds.center() - direction_ * (2.0f * discRadius_);
    area_ = kPi * discRadius_ * discRadius_;
    power_ = irradiance_ * area_;
}

EmittedPhoton Light::emit(float u1, float u2, float v1, float v2) const {
    switch (type_) {
        case LightType::Point:
            return {position_, sampleUniformSphere(u1, u2)};
        case LightType::Spot:
            return {position_, Frame(direction_).toWorld(sampleUniformCone(u1, u2, cosHalfAngle_))};
        case LightType::Area: {
            Vec3 origin = corner_ + edge1_ * v1 + edge2_ * v2;
            return {origin, Frame(normal_).toWorld(sampleCosineHemisphere(u1, u2))};
        }
        case LightType::Directional: {
            float x, y;
            sampleConcentricDisk(u1, u2, x, y);
            Frame f(direction_);
            return {position_ + (f.s * x + f.t * y) * discRadius_, direction_};
        }
    }
    return {};
}

bool Light::sampleLi(Vec3 x, float u1, float u2, LightSample& out) const {
    switch (type_) {
        case LightType::Point:
        case LightType::Spot: {
            Vec3 d = position_ - x;
            float dist2 = lengthSquared(d);
            if (dist2 <= 0) return false;
            float dist = std::sqrt(dist2);
            out.wi = d / dist;
            out.dist = dist;
            if (type_ == LightType::Point) {
                out.radiance = power_ / (4.0f * kPi * dist2);  // intensity Φ / 4π over d²
            } else {
                if (dot(-out.wi, direction_) < cosHalfAngle_) return false;
                out.radiance = power_ / (2.0f * kPi * (1.0f - cosHalfAngle_) * dist2);
            }
            return true;
        }
        case LightType::Area: {
            // Uniform by area: Li / pdf_ω = L · cos θ_l · A / d².
            Vec3 p = corner_ + edge1_ * u1 + edge2_ * u2;
            Vec3 d = p - x;
            float dist2 = lengthSquared(d);
            if (dist2 <= 0) return false;
            float dist = std::sqrt(dist2);
            out.wi = d / dist;
            out.dist = dist;
            float cosL = -dot(out.wi, normal_);
            if (cosL <= 0) return false;
            RGB radiance = power_ / (kPi * area_);
            out.radiance = radiance * (cosL * area_ / dist2);
            return true;
        }
        case LightType::Directional:
            out.wi = -direction_;
            out.dist = std::numeric_limits<float>::infinity();
            out.radiance = irradiance_;
            return true;
    }
    return false;
}

float Light::pdfLi(Vec3 x, Vec3 lightPoint) const {
    if (type_ != LightType::Area) return 0.0f;
    // Uniform by area, 1/A, turned into solid angle at x: d² / (cos θ_l · A).
    Vec3 d = lightPoint - x;
    float dist2 = lengthSquared(d);
    float cosL = -dot(d, normal_) / std::sqrt(dist2);
    if (!(cosL > 0)) return 0.0f;
    return dist2 / (cosL * area_);
}

RGB Light::emittedRadiance(Vec3 w) const {
    if (type_ != LightType::Area || dot(w, normal_) <= 0) return RGB(0.0f);
    return power_ / (kPi * area_);
}

Vec3 Light::projectionCenter() const { return position_; }

float Light::projectionSpread() const {
    if (type_ != LightType::Area) return 0.0f;
    // Farthest corner of the parallelogram from its centre.
    return 0.5f * std::max(length(edge1_ + edge2_), length(edge1_ - edge2_));
}

}  // namespace pm
