// A participating medium: absorption σa and scattering σs (RGB, per unit length of the scene),
// a Henyey–Greenstein phase function and optional emission, either the same everywhere
// (homogeneous) or on a voxel grid (pbrt-v4's uniformgrid and rgbgrid media). Rays through it
// are sampled by delta tracking against a majorant, and their transmittance is exact
// (homogeneous) or estimated by residual ratio tracking (grids; Novák et al. 2014).
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <variant>

#include "core/affine.h"
#include "core/bounds.h"
#include "core/ray.h"
#include "core/rgb.h"
#include "core/rng.h"
#include "medium/majorant_grid.h"
#include "medium/phase_function.h"
#include "medium/sparse_grid.h"
#include "medium/voxel_grid.h"

namespace pm {

/// The coefficients at one point of a medium (per unit length; Le in radiance).
struct MediumPoint {
    RGB sigmaA, sigmaS, Le;
    /// The single-scattering albedo σs/σt per channel (0 where σt is 0).
    RGB albedo() const {
        const RGB sigmaT = sigmaA + sigmaS;
        RGB a;
        for (int c = 0; c < 3; ++c) a[c] = sigmaT[c] > 0 ? sigmaS[c] / sigmaT[c] : 0.0f;
        return a;
    }
};

/// A real collision (scattering or absorption) sampled along a ray.
struct MediumEvent {
    Vec3 p;
    float t;
    MediumPoint at;
};

/// One-sample spectral MIS for a path through chromatic media (the balance heuristic over which
/// RGB channel decided delta tracking; pbrt-v4's r_u, Miller et al. 2019): a path's collisions
/// are decided by the hero channel's probabilities p_h, its throughput carries f / p_h and r the
/// ratios p_c / p_h, and each contribution f / avg_c(p_c) is the throughput times weight(). The
/// weight keeps every channel's estimate below 3 times its own analog one however many
/// collisions a path has (per-collision mixture weights would multiply up without bound).
/// Without media, hero 0 and r = 1: weight() is exactly 1.
struct SpectralMis {
    int hero = 0;
    RGB r = RGB(1.0f);
    float weight() const { return 1.0f / r.average(); }
};

/// The photon's Russian roulette at a real collision, the seed's rule with the albedo a = σs/σt
/// for the lobes' albedos: it scatters with probability P = min(1, max_c a_c) and then carries
/// power · a / P. Returns false if it is absorbed (ξ ≥ P).
inline bool mediumRoulette(const MediumPoint& mp, float xi, RGB& power) {
    const RGB a = mp.albedo();
    const float p = std::min(1.0f, a.maxComponent());
    if (!(xi < p)) return false;
    power *= a / p;
    return true;
}

/// A tentative collision of delta tracking at distance t along the ray.
struct MediumCollision {
    Vec3 p;
    float t;
    MediumPoint at;
    float sigmaMaj;  ///< the scalar majorant it was sampled with (≥ every channel's σt there)
};

class Medium {
  public:
    static Medium homogeneous(RGB sigmaA, RGB sigmaS, float g, RGB Le = RGB(0.0f));
    /// pbrt-v4 "uniformgrid": σ(p) = density(p) · (σa, σs) over `box` of the medium's own
    /// space, which `toMedium` maps world points into; 0 outside the box.
    static Medium densityGrid(VoxelGrid<float> density, RGB sigmaA, RGB sigmaS, float g,
                              Bounds3 box, Affine3 toMedium);
    /// The same over a sparse density grid (pbrt-v4 "nanovdb" beyond a dense copy's size).
    static Medium densityGrid(SparseGrid density, RGB sigmaA, RGB sigmaS, float g, Bounds3 box,
                              Affine3 toMedium);
    /// pbrt-v4 "rgbgrid": σa and σs from two RGB grids of the same size.
    static Medium rgbGrid(VoxelGrid<RGB> sigmaA, VoxelGrid<RGB> sigmaS, float g, Bounds3 box,
                          Affine3 toMedium);

    std::string name;  ///< for messages and statistics
    /// Moves a grid medium's space: toMedium maps world points into it (readers that learn
    /// the world's handedness late set it at the end).
    void setToMedium(const Affine3& toMedium) { toMedium_ = toMedium; }

    const HenyeyGreenstein& phase() const { return phase_; }
    bool isHomogeneous() const { return std::holds_alternative<Uniform>(data_); }
    bool emits() const { return !Le_.isBlack(); }
    /// False if σs is 0 everywhere: rays through it are only attenuated.
    bool scatters() const;
    /// The coefficients at world point p.
    MediumPoint at(Vec3 p) const;

    /// Transmittance exp(−∫σt) along ray.o + t ray.d (ray.d unit), t in [0, tmax): exact for a
    /// homogeneous medium (no random numbers drawn), residual ratio tracking for a grid.
    RGB transmittance(const Ray& ray, float tmax, Rng& rng) const;

    /// Delta tracking (Woodcock; pbrt-v4's SampleT_maj): tentative collisions along ray.o +
    /// t ray.d (ray.d unit), t in [0, tmax), with density σ̄ e^{−σ̄ t} per stretch of constant
    /// scalar majorant σ̄ = max_c σt_max. Calls f(const MediumCollision&) at each until it
    /// returns false; returns false if f stopped it, true if the ray passed tmax.
    template <typename F>
    bool sampleCollisions(const Ray& ray, float tmax, Rng& rng, F&& f) const {
        return forEachSegment(ray, tmax, [&](const MajorantSegment& s) {
            const float sigmaMaj = s.sigmaMax.maxComponent();
            if (!(sigmaMaj > 0)) return true;
            float t = s.t0;
            for (;;) {
                t -= std::log1p(-rng.uniform()) / sigmaMaj;
                if (!(t < s.t1)) return true;  // memoryless: start afresh in the next stretch
                const Vec3 p = ray.o + ray.d * t;
                if (!f(MediumCollision{p, t, at(p), sigmaMaj})) return false;
            }
        });
    }

    /// The first real collision along ray.o + t ray.d (ray.d unit), t in [0, tmax), by delta
    /// tracking against the scalar majorant σ̄ ≥ σt: each tentative collision is real with the
    /// hero channel's probability P_h = σt_h / σ̄, null otherwise, and `ratio` is multiplied by
    /// P_c / P_h or (1 − P_c) / (1 − P_h) per channel c (SpectralMis). Nothing if the ray
    /// passes tmax.
    std::optional<MediumEvent> sampleCollision(const Ray& ray, float tmax, Rng& rng, int hero,
                                               RGB& ratio) const;

  private:
    struct Uniform {
        RGB sigmaA, sigmaS;
    };
    struct DensityGrid {
        VoxelGrid<float> density;
        RGB sigmaA, sigmaS;
    };
    struct SparseDensityGrid {
        SparseGrid density;
        RGB sigmaA, sigmaS;
    };
    struct RgbGrid {
        VoxelGrid<RGB> sigmaA, sigmaS;
    };
    using Data = std::variant<Uniform, DensityGrid, SparseDensityGrid, RgbGrid>;
    Medium() = default;
    /// A grid medium of `data` (the grid factories' common part).
    static Medium gridMedium(Data data, float g, Bounds3 box, Affine3 toMedium);
    /// A grid medium's box and majorants.
    void placeGrid(Bounds3 box, Affine3 toMedium);
    /// Calls f(MajorantSegment) for the stretches of [0, tmax) in order (one for a homogeneous
    /// medium; the majorant grid's cells inside the box for a grid) until f returns false.
    template <typename F>
    bool forEachSegment(const Ray& ray, float tmax, F&& f) const {
        if (const auto* u = std::get_if<Uniform>(&data_)) {
            const RGB sigmaT = u->sigmaA + u->sigmaS;
            return f(MajorantSegment{0, tmax, sigmaT, sigmaT});
        }
        // The ray in the box's unit cube: an affine map keeps the ray parameter t.
        const Vec3 scale = box_.diagonal();
        auto unit = [&](Vec3 v) { return Vec3(v.x / scale.x, v.y / scale.y, v.z / scale.z); };
        const Vec3 o = unit(toMedium_.point(ray.o) - box_.lo);
        const Vec3 d = unit(toMedium_.vector(ray.d));
        return majorants_.walk(o, d, 0, tmax, f);
    }
    /// The box's unit-cube coordinates of world point p.
    Vec3 unitPoint(Vec3 p) const;

    HenyeyGreenstein phase_;
    RGB Le_;
    Data data_;
    Bounds3 box_;
    Affine3 toMedium_;
    MajorantGrid majorants_;
};

}  // namespace pm
