// Linear RGB triple: power in W per channel, radiance, or a reflectance coefficient.
#pragma once

#include <algorithm>
#include <cmath>

namespace pm {

struct RGB {
    float r = 0, g = 0, b = 0;

    constexpr RGB() = default;
    constexpr RGB(float r_, float g_, float b_) : r(r_), g(g_), b(b_) {}
    constexpr explicit RGB(float v) : r(v), g(v), b(v) {}
    constexpr float operator[](int i) const { return i == 0 ? r : (i == 1 ? g : b); }
    float& operator[](int i) { return i == 0 ? r : (i == 1 ? g : b); }

    constexpr RGB operator+(RGB o) const { return {r + o.r, g + o.g, b + o.b}; }
    constexpr RGB operator-(RGB o) const { return {r - o.r, g - o.g, b - o.b}; }
    constexpr RGB operator*(RGB o) const { return {r * o.r, g * o.g, b * o.b}; }
    constexpr RGB operator/(RGB o) const { return {r / o.r, g / o.g, b / o.b}; }
    constexpr RGB operator*(float s) const { return {r * s, g * s, b * s}; }
    constexpr RGB operator/(float s) const { return {r / s, g / s, b / s}; }
    RGB& operator+=(RGB o) { return *this = *this + o; }
    RGB& operator*=(RGB o) { return *this = *this * o; }
    RGB& operator*=(float s) { return *this = *this * s; }
    constexpr bool operator==(const RGB&) const = default;

    constexpr float sum() const { return r + g + b; }
    constexpr float maxComponent() const { return std::max(r, std::max(g, b)); }
    constexpr float average() const { return sum() / 3.0f; }
    // & rather than &&: one branch, not three, at every lobe and hit that asks.
    constexpr bool isBlack() const { return (r == 0) & (g == 0) & (b == 0); }
    bool isFinite() const { return std::isfinite(r) && std::isfinite(g) && std::isfinite(b); }
};

constexpr RGB operator*(float s, RGB c) { return c * s; }

}  // namespace pm
