#include "material/fresnel.h"

#include <algorithm>
#include <cmath>
#include <complex>

namespace pm {

float fresnelDielectric(float cosI, float eta) {
    cosI = std::clamp(cosI, 0.0f, 1.0f);
    float sin2T = (1.0f - cosI * cosI) / (eta * eta);
    if (sin2T >= 1.0f) return 1.0f;
    float cosT = std::sqrt(1.0f - sin2T);
    float rs = (cosI - eta * cosT) / (cosI + eta * cosT);
    float rp = (eta * cosI - cosT) / (eta * cosI + cosT);
    return 0.5f * (rs * rs + rp * rp);
}

float fresnelComplex(float cosI, float eta, float k) {
    using C = std::complex<float>;
    cosI = std::clamp(cosI, 0.0f, 1.0f);
    const C n(eta, k);
    const C sin2T = (1.0f - cosI * cosI) / (n * n);
    const C cosT = std::sqrt(1.0f - sin2T);
    const C rParallel = (n * cosI - cosT) / (n * cosI + cosT);
    const C rPerpendicular = (cosI - n * cosT) / (cosI + n * cosT);
    return 0.5f * (std::norm(rParallel) + std::norm(rPerpendicular));
}

RGB fresnelConductor(float cosI, RGB eta, RGB k) {
    return {fresnelComplex(cosI, eta.r, k.r), fresnelComplex(cosI, eta.g, k.g),
            fresnelComplex(cosI, eta.b, k.b)};
}

float conductorKFromReflectance(float r) {
    r = std::clamp(r, 0.0f, 0.9999f);
    return 2 * std::sqrt(r) / std::sqrt(1 - r);
}

bool refract(Vec3 wi, Vec3 n, float eta, Vec3& wt) {
    float cosI = dot(wi, n);
    float sin2T = std::max(0.0f, 1.0f - cosI * cosI) / (eta * eta);
    if (sin2T >= 1.0f) return false;
    float cosT = std::sqrt(1.0f - sin2T);
    wt = -wi / eta + n * (cosI / eta - cosT);
    return true;
}

}  // namespace pm
