#include "scene/material.h"

#include <algorithm>
#include <cmath>

#include "core/sampling.h"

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

bool refract(Vec3 wi, Vec3 n, float eta, Vec3& wt) {
    float cosI = dot(wi, n);
    float sin2T = std::max(0.0f, 1.0f - cosI * cosI) / (eta * eta);
    if (sin2T >= 1.0f) return false;
    float cosT = std::sqrt(1.0f - sin2T);
    wt = -wi / eta + n * (cosI / eta - cosT);
    return true;
}

LocalCoefficients Material::local(float cosI, bool entering) const {
    LocalCoefficients c{diffuse, specular, transmission};
    if (!transmission.isBlack()) {
        float eta = entering ? ior : 1.0f / ior;
        float f = fresnelDielectric(cosI, eta);
        c.s = specular + transmission * f;
        c.t = transmission * (1.0f - f);
    }
    return c;
}

RouletteProbabilities Material::roulette(const LocalCoefficients& c) {
    RouletteProbabilities p;
    float pr = (c.d + c.s + c.t).maxComponent();
    float total = c.d.sum() + c.s.sum() + c.t.sum();
    if (pr <= 0 || total <= 0) return p;
    p.pd = c.d.sum() / total * pr;
    p.ps = c.s.sum() / total * pr;
    p.pt = c.t.sum() / total * pr;
    return p;
}

Scatter Material::choose(const RouletteProbabilities& p, float xi) {
    if (xi < p.pd) return Scatter::Diffuse;
    if (xi < p.pd + p.ps) return Scatter::Specular;
    if (xi < p.pd + p.ps + p.pt) return Scatter::Transmission;
    return Scatter::Absorbed;
}

RGB Material::survivorScale(const LocalCoefficients& c, const RouletteProbabilities& p,
                            Scatter event) {
    switch (event) {
        case Scatter::Diffuse:
            return c.d / p.pd;
        case Scatter::Specular:
            return c.s / p.ps;
        case Scatter::Transmission:
            return c.t / p.pt;
        case Scatter::Absorbed:
            break;
    }
    return RGB(0.0f);
}

RGB Material::diffuseBrdf() const { return diffuse * kInvPi; }

}  // namespace pm
