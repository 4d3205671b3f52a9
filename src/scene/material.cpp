#include "scene/material.h"

#include <algorithm>
#include <cmath>

#include "core/frame.h"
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
    LocalCoefficients c{diffuse, specular, transmission, glossy};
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
    float pr = (c.d + c.s + c.t + c.g).maxComponent();
    float total = c.d.sum() + c.s.sum() + c.t.sum() + c.g.sum();
    if (pr <= 0 || total <= 0) return p;
    p.pd = c.d.sum() / total * pr;
    p.ps = c.s.sum() / total * pr;
    p.pt = c.t.sum() / total * pr;
    p.pg = c.g.sum() / total * pr;
    return p;
}

Scatter Material::choose(const RouletteProbabilities& p, float xi) {
    if (xi < p.pd) return Scatter::Diffuse;
    if (xi < p.pd + p.ps) return Scatter::Specular;
    if (xi < p.pd + p.ps + p.pt) return Scatter::Transmission;
    if (xi < p.pd + p.ps + p.pt + p.pg) return Scatter::Glossy;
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
        case Scatter::Glossy:
            return c.g / p.pg;
        case Scatter::Absorbed:
            break;
    }
    return RGB(0.0f);
}

RGB Material::diffuseBrdf() const { return diffuse * kInvPi; }

float Material::phongLobe(Vec3 wi, Vec3 wo, Vec3 normal) const {
    float cosAlpha = dot(wi, reflect(wo, normal));
    if (cosAlpha <= 0) return 0.0f;
    return (exponent + 2.0f) * (0.5f * kInvPi) * std::pow(cosAlpha, exponent);
}

float Material::phongPdf(Vec3 wi, Vec3 wo, Vec3 normal) const {
    float cosAlpha = dot(wi, reflect(wo, normal));
    if (cosAlpha <= 0) return 0.0f;
    return (exponent + 1.0f) * (0.5f * kInvPi) * std::pow(cosAlpha, exponent);
}

Vec3 Material::samplePhong(Vec3 wo, Vec3 normal, float u1, float u2) const {
    // Inverting the cdf of (n + 1) cos^n α sin α: cos α = u1^(1 / (n + 1)).
    float cosAlpha = std::pow(u1, 1.0f / (exponent + 1.0f));
    float sinAlpha = std::sqrt(std::max(0.0f, 1.0f - cosAlpha * cosAlpha));
    float phi = 2.0f * kPi * u2;
    Vec3 local{sinAlpha * std::cos(phi), sinAlpha * std::sin(phi), cosAlpha};
    return normalize(Frame(reflect(wo, normal)).toWorld(local));
}

float Material::phongWeight(Vec3 wi, Vec3 normal) const {
    // (n + 2)/(2π) cos^n α · cos θ / ((n + 1)/(2π) cos^n α): cos^n α cancels.
    float cosTheta = dot(wi, normal);
    return cosTheta > 0 ? (exponent + 2.0f) / (exponent + 1.0f) * cosTheta : 0.0f;
}

}  // namespace pm
