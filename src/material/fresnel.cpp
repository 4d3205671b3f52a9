#include "material/fresnel.h"

#include <algorithm>
#include <cmath>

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
    // The same equations in real arithmetic (pbrt-v3's FrConductor): with n² − sin²θ_i =
    // (a + i b)², |r_⊥|² = (a² + b² + cos² − 2a cos) / (a² + b² + cos² + 2a cos) and
    // |r_∥|² = |r_⊥|² (t3 − t4) / (t3 + t4). std::complex's division and square root (libgcc's
    // __divsc3, csqrtf) took a sixth of an SPPM render of veach-mis's metal plates.
    cosI = std::clamp(cosI, 0.0f, 1.0f);
    const float cos2 = cosI * cosI, sin2 = 1 - cos2;
    const float eta2 = eta * eta, k2 = k * k;
    const float t0 = eta2 - k2 - sin2;
    const float a2b2 = std::sqrt(t0 * t0 + 4 * eta2 * k2);  // a² + b²
    // a² = ½ (a² + b² + t0), without the cancellation where t0 < 0 (light from a denser
    // medium, beyond its critical angle): there it is 2 η² k² / (a² + b² − t0).
    const float a = std::sqrt(t0 >= 0 ? 0.5f * (a2b2 + t0) : 2 * eta2 * k2 / (a2b2 - t0));
    const float t1 = a2b2 + cos2, t2 = 2 * cosI * a;
    if (!(t1 + t2 > 0)) return 0.0f;  // η = 1, k = 0 at grazing incidence: no interface
    const float rs = (t1 - t2) / (t1 + t2);
    const float t3 = cos2 * a2b2 + sin2 * sin2, t4 = t2 * sin2;
    const float rp = rs * (t3 - t4) / (t3 + t4);
    return 0.5f * (rs + rp);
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
