#include "scene/light.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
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

Light Light::spot(Vec3 position, Vec3 direction, float halfAngleDeg, RGB power, float falloffDeg) {
    Light l;
    l.type_ = LightType::Spot;
    l.position_ = position;
    l.direction_ = normalize(direction);
    l.cosHalfAngle_ = std::cos(halfAngleDeg * kPi / 180.0f);
    falloffDeg = std::clamp(falloffDeg, 0.0f, halfAngleDeg);
    l.cosFalloffStart_ =
        falloffDeg > 0 ? std::cos((halfAngleDeg - falloffDeg) * kPi / 180.0f) : l.cosHalfAngle_;
    l.power_ = power;
    return l;
}

namespace {

/// 3t² − 2t³ for t ∈ [0, 1], and its integral from 0, t³ − t⁴/2 (1/2 at t = 1).
float smoothstep(float t) { return t * t * (3 - 2 * t); }
float smoothstepIntegral(float t) { return t * t * t * (1 - 0.5f * t); }

/// ∫ spotFalloff dω / 2π over the cone: the inner cone's 1 − cos θ_start plus the band's
/// (cos θ_start − cos θ_end) / 2 (the smoothstep averages 1/2 over it, in cos θ; pbrt-v4's
/// SpotLight::Phi, exact).
float spotSolidAngleOver2Pi(float cosEnd, float cosStart) {
    return (1 - cosStart) + 0.5f * (cosStart - cosEnd);
}

}  // namespace

float Light::spotFalloff(float cosTheta) const {
    if (cosTheta >= cosFalloffStart_) return 1.0f;
    if (cosTheta < cosHalfAngle_) return 0.0f;
    return smoothstep((cosTheta - cosHalfAngle_) / (cosFalloffStart_ - cosHalfAngle_));
}

float Light::sampleSpotCosine(float u) const {
    // The inverse CDF of cos θ from the axis outward, continuous in u (a projection map grids
    // u): the inner cone first, as sampleUniformCone, then the band, where the mass outside
    // cos θ is Δ (1/2 − F(t)) with F the smoothstep's integral, solved for t by Newton's method
    // kept inside a bisection bracket.
    const float inner = 1 - cosFalloffStart_, delta = cosFalloffStart_ - cosHalfAngle_;
    const float m = u * spotSolidAngleOver2Pi(cosHalfAngle_, cosFalloffStart_);
    if (m <= inner || !(delta > 0)) return std::max(1 - m, cosHalfAngle_);
    const float target = 0.5f - (m - inner) / delta;  // F(t) = target, t ∈ [0, 1]
    float lo = 0, hi = 1, t = 0.5f;
    for (int i = 0; i < 32; ++i) {
        const float f = smoothstepIntegral(t) - target;
        if (std::abs(f) < 1e-7f) break;
        (f < 0 ? lo : hi) = t;
        const float slope = smoothstep(t);
        const float next = slope > 0 ? t - f / slope : lo - 1;
        t = next > lo && next < hi ? next : 0.5f * (lo + hi);
    }
    return cosHalfAngle_ + t * delta;
}

Light Light::area(Vec3 corner, Vec3 edge1, Vec3 edge2, RGB power) {
    Light l;
    l.type_ = LightType::Area;
    Vec3 n = normalize(cross(edge1, edge2));
    // The two triangles of makeQuad(), sharing one normal so that the light is planar exactly.
    l.triangles_ = {{corner, edge1, edge1 + edge2, n}, {corner, edge1 + edge2, edge2, n}};
    l.needsGeometry_ = true;
    l.finishArea(power / (kPi * length(cross(edge1, edge2))));
    return l;
}

Light Light::meshArea(const TriangleMesh& mesh, RGB radiance, bool twoSided,
                      std::shared_ptr<const Image> image) {
    Light l;
    l.type_ = LightType::Area;
    l.twoSided_ = twoSided;
    for (size_t i = 0; i < mesh.triangles.size(); ++i) {
        const auto& tri = mesh.triangles[i];
        Vec3 p0 = mesh.positions[tri[0]];
        Vec3 e1 = mesh.positions[tri[1]] - p0, e2 = mesh.positions[tri[2]] - p0;
        Vec3 c = cross(e1, e2);
        float len = length(c);
        if (!(len > 0 && std::isfinite(len))) continue;
        // The same texture coordinates as a hit on the triangle (TriangleMesh::triangleUvs).
        l.triangles_.push_back(EmitterTriangle{p0, e1, e2, c / len, mesh.triangleUvs(i)});
    }
    if (l.triangles_.empty()) throw Error("an emitting mesh has no triangle of non-zero area");
    l.finishArea(radiance, std::move(image));
    return l;
}

Light Light::sphereArea(const Sphere& sphere, RGB radiance, std::shared_ptr<const Image> image) {
    Light l;
    l.type_ = LightType::Area;
    l.sphere_ = true;
    l.radius_ = sphere.radius;
    l.sphereAxes_ = sphere.axes;
    l.position_ = sphere.center;
    l.area_ = 4.0f * kPi * sphere.radius * sphere.radius;
    l.spread_ = sphere.radius;
    l.projectable_ = false;  // the emission frame turns with the point on the sphere
    l.radiance_ = radiance;
    l.power_ = radiance * (kPi * l.area_);  // Φ = π L A for a Lambertian emitter
    if (image) {
        l.emissionImage_ =
            std::make_shared<const EmissionImage>(std::move(image), radiance, sphere.radius);
        l.power_ = l.emissionImage_->integral() * kPi;  // Φ = π ∫ L dA
    }
    return l;
}

Vec3 Light::sphereNormal(Vec2 uv) const {
    const float phi = 2 * kPi * uv.x, cosTheta = -std::cos(kPi * uv.y);  // θ = π (1 − v)
    const float sinTheta = std::sqrt(std::max(0.0f, 1 - cosTheta * cosTheta));
    return normalize(sphereAxes_[0] * (sinTheta * std::cos(phi)) +
                     sphereAxes_[1] * (sinTheta * std::sin(phi)) + sphereAxes_[2] * cosTheta);
}

Vec2 Light::sphereUvAt(Vec3 normal) const {
    return sphereUv(Vec3(dot(normal, sphereAxes_[0]), dot(normal, sphereAxes_[1]),
                         dot(normal, sphereAxes_[2])),
                    radius_)
        .uv;
}

void Light::finishArea(RGB radiance, std::shared_ptr<const Image> image) {
    radiance_ = radiance;
    double total = 0;
    Bounds3 box;
    std::vector<float> areas;
    for (const EmitterTriangle& t : triangles_) {
        areas.push_back(0.5f * length(cross(t.e1, t.e2)));
        total += static_cast<double>(areas.back());
        for (Vec3 p : {t.p0, t.p0 + t.e1, t.p0 + t.e2}) box.extend(p);
    }
    triangleDistribution_ = PiecewiseConstant1D(areas);
    area_ = static_cast<float>(total);
    position_ = box.center();
    direction_ = triangles_[0].normal;
    for (const EmitterTriangle& t : triangles_) {
        for (Vec3 p : {t.p0, t.p0 + t.e1, t.p0 + t.e2})
            spread_ = std::max(spread_, length(p - position_));
        // Planar emitters (one normal) keep the direction of emit()'s u independent of v.
        if (dot(t.normal, triangles_[0].normal) < 1.0f - 1e-6f) projectable_ = false;
    }
    if (projectable_)
        for (EmitterTriangle& t : triangles_) t.normal = triangles_[0].normal;
    power_ = radiance * (kPi * area_ * (twoSided_ ? 2.0f : 1.0f));  // Φ = π L A per side
    if (image) {
        // Φ = π ∫ L dA per side.
        emissionImage_ =
            std::make_shared<const EmissionImage>(std::move(image), radiance, triangles_);
        power_ = emissionImage_->integral() * (kPi * (twoSided_ ? 2.0f : 1.0f));
    }
}

Light Light::directional(Vec3 direction, RGB irradiance) {
    Light l;
    l.type_ = LightType::Directional;
    l.direction_ = normalize(direction);
    l.irradiance_ = irradiance;
    return l;
}

Light Light::environment(RGB radiance) {
    Light l;
    l.type_ = LightType::Environment;
    l.radiance_ = radiance;
    l.projectable_ = false;  // every direction sees the whole scene
    return l;
}

Light Light::environment(std::shared_ptr<const EnvironmentMap> map) {
    Light l = environment(RGB(0.0f));
    l.envMap_ = std::move(map);
    return l;
}

void Light::setSceneBounds(const Bounds3& bounds) {
    if (type_ != LightType::Directional && type_ != LightType::Environment) return;
    // Photons start on a disc perpendicular to their direction, one radius before the scene's
    // bounding sphere, covering it entirely. Directional: Φ = E · π R². Environment: the disc
    // turns with the direction; the flux of radiance L through a disc of area πR² facing it,
    // over all 4π directions, is Φ = L · πR² · 4π.
    discRadius_ = std::max(bounds.boundingRadius(), 1e-6f) * 1.001f;
    area_ = kPi * discRadius_ * discRadius_;
    if (type_ == LightType::Directional) {
        position_ = bounds.center() - direction_ * (2.0f * discRadius_);
        power_ = irradiance_ * area_;
    } else {
        position_ = bounds.center();
        // An image: Φ = πR² ∫ L dω (pbrt-v4 ImageInfiniteLight::Phi).
        power_ = envMap_ ? envMap_->integral() * area_ : radiance_ * (area_ * 4.0f * kPi);
    }
}

EmittedPhoton Light::emit(float u1, float u2, float v1, float v2) const {
    switch (type_) {
        case LightType::Point:
            return {position_, sampleUniformSphere(u1, u2)};
        case LightType::Spot: {
            // Directions in proportion to the falloff: every photon carries Φ / n_e.
            const float z = sampleSpotCosine(u1);
            const float r = std::sqrt(std::max(0.0f, 1.0f - z * z)), phi = 2.0f * kPi * u2;
            return {position_,
                    Frame(direction_).toWorld({r * std::cos(phi), r * std::sin(phi), z})};
        }
        case LightType::Area: {
            Vec3 origin, normal;
            RGB weight(1.0f);
            if (sphere_ && emissionImage_) {
                // In proportion to the radiance, as for the triangles below.
                const EmissionImage::SpherePoint p = emissionImage_->sampleSphere(v1, v2);
                normal = sphereNormal(p.uv);
                origin = position_ + normal * radius_;
                const RGB L = emissionImage_->radiance(p.uv);
                for (int c = 0; c < 3; ++c)
                    weight[c] = power_[c] > 0 ? kPi * L[c] / (p.pdfArea * power_[c]) : 0.0f;
            } else if (sphere_) {
                normal = sampleUniformSphere(v1, v2);
                origin = position_ + normal * radius_;
            } else if (emissionImage_) {
                // In proportion to the radiance: the photon carries π L (sides) / (p_A Φ).
                const EmissionImage::Point p = emissionImage_->sample(v1, v2);
                const EmitterTriangle& t = triangles_[p.triangle];
                origin = t.point(p.b1, p.b2);
                normal = t.normal;
                const RGB L = emissionImage_->radiance(t.uvAt(p.b1, p.b2));
                const float sides = twoSided_ ? 2.0f : 1.0f;
                for (int c = 0; c < 3; ++c)
                    weight[c] = power_[c] > 0 ? kPi * sides * L[c] / (p.pdfArea * power_[c]) : 0.0f;
            } else {
                const EmitterTriangle& t = triangles_[pickTriangle(v1)];
                // Uniform on the triangle (the square root warp).
                float su = std::sqrt(v1);
                origin = t.p0 + t.e1 * (su * (1.0f - v2)) + t.e2 * (su * v2);
                normal = t.normal;
            }
            if (twoSided_) {
                // The two halves of u1 are the two sides, each a cosine lobe of half the power.
                bool back = u1 >= 0.5f;
                u1 = back ? 2.0f * u1 - 1.0f : 2.0f * u1;
                if (back) normal = -normal;
            }
            return {origin, Frame(normal).toWorld(sampleCosineHemisphere(u1, u2)), weight};
        }
        case LightType::Environment: {
            // Direction uniform over the sphere, or in proportion to the image's radiance
            // toward the scene; origin uniform on the disc facing it.
            Vec3 d;
            RGB weight(1.0f);
            if (envMap_) {
                const EnvironmentMap::Sample s = envMap_->sample({u1, u2});
                d = -s.wi;
                // L / (p_ω ∫L dω): Φ = πR² ∫L dω and the disc's density 1/πR² cancel.
                const RGB total = envMap_->integral();
                for (int c = 0; c < 3; ++c)
                    weight[c] = total[c] > 0 ? s.radiance[c] / (s.pdf * total[c]) : 0.0f;
            } else {
                d = sampleUniformSphere(u1, u2);
            }
            float x, y;
            sampleConcentricDisk(v1, v2, x, y);
            Frame f(d);
            return {position_ + (f.s * x + f.t * y) * discRadius_ - d * (2.0f * discRadius_), d,
                    weight};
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
    out.pdf = 0;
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
                // I(θ) = Φ falloff(θ) / ∫ falloff dω, over d².
                const float falloff = spotFalloff(dot(-out.wi, direction_));
                if (!(falloff > 0)) return false;
                out.radiance =
                    power_ *
                    (falloff /
                     (2.0f * kPi * spotSolidAngleOver2Pi(cosHalfAngle_, cosFalloffStart_) * dist2));
            }
            return true;
        }
        case LightType::Area:
            return sphere_ ? sampleSphere(x, u1, u2, out) : sampleTriangles(x, u1, u2, out);
        case LightType::Environment:
            out.dist = std::numeric_limits<float>::infinity();
            if (envMap_) {
                const EnvironmentMap::Sample s = envMap_->sample({u1, u2});
                if (!(s.pdf > 0)) return false;
                out.wi = s.wi;
                out.pdf = s.pdf;
                out.radiance = s.radiance * (1.0f / s.pdf);
                return true;
            }
            out.wi = sampleUniformSphere(u1, u2);
            out.pdf = 1.0f / (4.0f * kPi);
            out.radiance = radiance_ * (4.0f * kPi);
            return true;
        case LightType::Directional:
            out.wi = -direction_;
            out.dist = std::numeric_limits<float>::infinity();
            out.radiance = irradiance_;
            return true;
    }
    return false;
}

bool Light::sampleTriangles(Vec3 x, float u1, float u2, LightSample& out) const {
    // Uniform by area over all triangles (pdf 1/A): Li / pdf_ω = L · |cos θ_l| · A / d².
    const EmitterTriangle& t = triangles_[pickTriangle(u1)];
    const float su = std::sqrt(u1), b1 = su * (1.0f - u2), b2 = su * u2;
    Vec3 p = t.point(b1, b2);
    Vec3 d = p - x;
    float dist2 = lengthSquared(d);
    if (!(dist2 > 0)) return false;
    float dist = std::sqrt(dist2);
    out.wi = d / dist;
    out.dist = dist;
    float cosL = -dot(out.wi, t.normal);
    if (twoSided_) cosL = std::abs(cosL);
    if (!(cosL > 0)) return false;
    out.pdf = dist2 / (cosL * area_);
    // An image light too is sampled by area, as pbrt-v4's DiffuseAreaLight::SampleLi.
    const RGB L = emissionImage_ ? emissionImage_->radiance(t.uvAt(b1, b2)) : radiance_;
    out.radiance = L * (1.0f / out.pdf);
    return true;
}

namespace {

/// 1 − cos θ_max of the cone a sphere of radius r subtends from distance² d2 > r², without
/// the cancellation of 1 − √(1 − r²/d²) for small or distant spheres.
float oneMinusCosCone(float r, float d2) {
    float sin2 = r * r / d2;
    return sin2 / (1.0f + std::sqrt(std::max(0.0f, 1.0f - sin2)));
}

}  // namespace

bool Light::sampleSphere(Vec3 x, float u1, float u2, LightSample& out) const {
    // Uniform in the cone of directions the sphere subtends (pbrt-v4 Sphere::Sample):
    // pdf_ω = 1 / (2π (1 − cos θ_max)). Inside the sphere nothing arrives (one-sided, outward).
    Vec3 toCenter = position_ - x;
    float d2 = lengthSquared(toCenter);
    if (!(d2 > radius_ * radius_)) return false;
    float oneMinusCos = oneMinusCosCone(radius_, d2);
    float dc = std::sqrt(d2);
    Vec3 axis = toCenter / dc;
    // The cone sample as cos θ = 1 − u1 (1 − cos θ_max), kept accurate near the axis.
    float cosTheta = 1.0f - u1 * oneMinusCos;
    float sinTheta = std::sqrt(std::max(0.0f, 1.0f - cosTheta * cosTheta));
    float phi = 2.0f * kPi * u2;
    Frame f(axis);
    out.wi = normalize(f.toWorld({sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta}));
    // Nearest intersection with the sphere along wi (tangent rays graze it at the cone's edge).
    float b = dot(out.wi, toCenter);
    float h2 = lengthSquared(toCenter - out.wi * b);
    out.dist = b - std::sqrt(std::max(0.0f, radius_ * radius_ - h2));
    if (!(out.dist > 0)) return false;
    out.pdf = 1.0f / (2.0f * kPi * oneMinusCos);
    const RGB L =
        emissionImage_
            ? emissionImage_->radiance(sphereUvAt(normalize(x + out.wi * out.dist - position_)))
            : radiance_;
    out.radiance = L * (2.0f * kPi * oneMinusCos);
    return true;
}

float Light::pdfLi(Vec3 x, Vec3 lightPoint, Vec3 lightNormal) const {
    if (type_ == LightType::Environment)
        return envMap_ ? envMap_->pdf(lightPoint) : 1.0f / (4.0f * kPi);
    if (type_ != LightType::Area) return 0.0f;
    if (sphere_) {
        float d2 = lengthSquared(position_ - x);
        if (!(d2 > radius_ * radius_)) return 0.0f;
        return 1.0f / (2.0f * kPi * oneMinusCosCone(radius_, d2));
    }
    // Uniform by area, 1/A, turned into solid angle at x: d² / (|cos θ_l| · A).
    Vec3 d = lightPoint - x;
    float dist2 = lengthSquared(d);
    float cosL = -dot(d, lightNormal) / std::sqrt(dist2);
    if (twoSided_) cosL = std::abs(cosL);
    if (!(cosL > 0)) return 0.0f;
    return dist2 / (cosL * area_);
}

RGB Light::emittedRadiance(Vec3 w, Vec3 n, Vec2 uv) const {
    if (type_ == LightType::Environment) return envMap_ ? envMap_->radiance(w) : radiance_;
    if (type_ != LightType::Area || (!twoSided_ && dot(w, n) <= 0)) return RGB(0.0f);
    return emissionImage_ ? emissionImage_->radiance(uv) : radiance_;
}

}  // namespace pm
