#include "medium/medium.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace pm {

Medium Medium::homogeneous(RGB sigmaA, RGB sigmaS, float g, RGB Le) {
    Medium m;
    m.phase_ = HenyeyGreenstein(g);
    m.Le_ = Le;
    m.data_ = Uniform{sigmaA, sigmaS};
    return m;
}

Medium Medium::gridMedium(Data data, float g, Bounds3 box, Affine3 toMedium) {
    Medium m;
    m.phase_ = HenyeyGreenstein(g);
    m.data_ = std::move(data);
    m.placeGrid(box, toMedium);
    return m;
}

Medium Medium::densityGrid(VoxelGrid<float> density, RGB sigmaA, RGB sigmaS, float g, Bounds3 box,
                           Affine3 toMedium) {
    return gridMedium(DensityGrid{std::move(density), sigmaA, sigmaS}, g, box, toMedium);
}

Medium Medium::densityGrid(SparseGrid density, RGB sigmaA, RGB sigmaS, float g, Bounds3 box,
                           Affine3 toMedium) {
    return gridMedium(SparseDensityGrid{std::move(density), sigmaA, sigmaS}, g, box, toMedium);
}

Medium Medium::rgbGrid(VoxelGrid<RGB> sigmaA, VoxelGrid<RGB> sigmaS, float g, Bounds3 box,
                       Affine3 toMedium) {
    return gridMedium(RgbGrid{std::move(sigmaA), std::move(sigmaS)}, g, box, toMedium);
}

void Medium::placeGrid(Bounds3 box, Affine3 toMedium) {
    box_ = box;
    toMedium_ = toMedium;
    // A sparse grid's cells bound σt by its blocks' maxima, and below by 0 (residual ratio
    // tracking then is ratio tracking there).
    std::vector<float> sparseMaxima;
    if (const auto* s = std::get_if<SparseDensityGrid>(&data_))
        sparseMaxima = s->density.cellMaxima(MajorantGrid::kResolution);
    // Each majorant cell bounds σt over every voxel sample a lookup inside it blends (and 0
    // where it blends in the outside of the grid).
    auto cellRange = [&](Vec3 lo, Vec3 hi, RGB& sigmaMin, RGB& sigmaMax) {
        if (const auto* s = std::get_if<SparseDensityGrid>(&data_)) {
            constexpr int n = MajorantGrid::kResolution;
            // lo is the cell's corner, (x, y, z) / n: round it back to the cell's index.
            const auto cell = [&](int a) {
                return static_cast<size_t>(std::clamp(int(std::lround(lo[a] * n)), 0, n - 1));
            };
            const float dmax = sparseMaxima[(cell(2) * n + cell(1)) * n + cell(0)];
            sigmaMin = RGB(0.0f);
            sigmaMax = (s->sigmaA + s->sigmaS) * dmax;
            return;
        }
        if (const auto* d = std::get_if<DensityGrid>(&data_)) {
            float dmin = std::numeric_limits<float>::infinity(), dmax = 0;
            const bool outside = d->density.forEachSampleIn(lo, hi, [&](float v) {
                dmin = std::min(dmin, v);
                dmax = std::max(dmax, v);
            });
            if (outside) dmin = 0;
            const RGB sigmaT = d->sigmaA + d->sigmaS;
            sigmaMin = sigmaT * std::max(dmin, 0.0f);
            sigmaMax = sigmaT * dmax;
            return;
        }
        const auto& g = std::get<RgbGrid>(data_);
        const float inf = std::numeric_limits<float>::infinity();
        RGB lo3(inf), hi3(0.0f);
        // Both grids have the same size (checked by the reader), so one walk visits both.
        std::vector<RGB> sa;
        const bool outside = g.sigmaA.forEachSampleIn(lo, hi, [&](RGB v) { sa.push_back(v); });
        size_t i = 0;
        g.sigmaS.forEachSampleIn(lo, hi, [&](RGB v) {
            const RGB t = sa[i++] + v;
            for (int c = 0; c < 3; ++c) {
                lo3[c] = std::min(lo3[c], t[c]);
                hi3[c] = std::max(hi3[c], t[c]);
            }
        });
        sigmaMin = outside ? RGB(0.0f) : lo3;
        sigmaMax = hi3;
    };
    majorants_ = MajorantGrid(cellRange);
}

Vec3 Medium::unitPoint(Vec3 p) const {
    const Vec3 q = toMedium_.point(p) - box_.lo, s = box_.diagonal();
    return {q.x / s.x, q.y / s.y, q.z / s.z};
}

MediumPoint Medium::at(Vec3 p) const {
    if (const auto* u = std::get_if<Uniform>(&data_)) return {u->sigmaA, u->sigmaS, Le_};
    const Vec3 u = unitPoint(p);
    if (u.x < 0 || u.y < 0 || u.z < 0 || u.x > 1 || u.y > 1 || u.z > 1) return {};
    if (const auto* d = std::get_if<DensityGrid>(&data_)) {
        const float density = std::max(0.0f, d->density.lookup(u));
        return {d->sigmaA * density, d->sigmaS * density, RGB(0.0f)};
    }
    if (const auto* s = std::get_if<SparseDensityGrid>(&data_)) {
        const float density = std::max(0.0f, s->density.lookup(u));
        return {s->sigmaA * density, s->sigmaS * density, RGB(0.0f)};
    }
    const auto& g = std::get<RgbGrid>(data_);
    return {g.sigmaA.lookup(u), g.sigmaS.lookup(u), RGB(0.0f)};
}

bool Medium::scatters() const {
    if (const auto* u = std::get_if<Uniform>(&data_)) return !u->sigmaS.isBlack();
    if (const auto* d = std::get_if<DensityGrid>(&data_)) return !d->sigmaS.isBlack();
    if (const auto* s = std::get_if<SparseDensityGrid>(&data_)) return !s->sigmaS.isBlack();
    return true;  // an RGB grid: assume some voxel scatters
}

std::optional<MediumEvent> Medium::sampleCollision(const Ray& ray, float tmax, Rng& rng, int hero,
                                                   RGB& ratio) const {
    std::optional<MediumEvent> event;
    sampleCollisions(ray, tmax, rng, [&](const MediumCollision& c) {
        // The null-collision integral of channel c weighs a tentative collision by P_c = σt_c/σ̄
        // if real and 1 − P_c if null; the hero's are the probabilities used.
        const RGB p = (c.at.sigmaA + c.at.sigmaS) / c.sigmaMaj;
        const float ph = p[hero];
        if (rng.uniform() < ph) {
            ratio *= p / ph;
            event = MediumEvent{c.p, c.t, c.at};
            return false;
        }
        ratio *= (RGB(1.0f) - p) / (1 - ph);
        return true;
    });
    return event;
}

RGB Medium::transmittance(const Ray& ray, float tmax, Rng& rng) const {
    if (const auto* u = std::get_if<Uniform>(&data_)) {
        // Beer–Lambert: T = exp(−σt d) per channel.
        const RGB sigmaT = u->sigmaA + u->sigmaS;
        if (!std::isfinite(tmax)) return sigmaT.isBlack() ? RGB(1.0f) : RGB(0.0f);
        return {std::exp(-sigmaT.r * tmax), std::exp(-sigmaT.g * tmax), std::exp(-sigmaT.b * tmax)};
    }
    // Residual ratio tracking per majorant cell: the control σc = the cell's smallest σt is
    // integrated exactly, the residual σt − σc by ratio tracking against σr = max_c(σmax −
    // σmin): T = e^{−σc (t1 − t0)} Π (1 − (σt(x_i) − σc) / σr), each factor in [0, 1].
    RGB T(1.0f);
    forEachSegment(ray, tmax, [&](const MajorantSegment& s) {
        const float len = s.t1 - s.t0;
        for (int c = 0; c < 3; ++c) T[c] *= std::exp(-s.sigmaMin[c] * len);
        const float sigmaR = (s.sigmaMax - s.sigmaMin).maxComponent();
        if (sigmaR > 0) {
            float t = s.t0;
            for (;;) {
                t -= std::log1p(-rng.uniform()) / sigmaR;
                if (!(t < s.t1)) break;
                const MediumPoint mp = at(ray.o + ray.d * t);
                const RGB residual = mp.sigmaA + mp.sigmaS - s.sigmaMin;
                for (int c = 0; c < 3; ++c)
                    T[c] *= std::clamp(1 - residual[c] / sigmaR, 0.0f, 1.0f);
                // Russian roulette once little is left: unbiased, and ends long dense rays.
                const float tmaxc = T.maxComponent();
                if (tmaxc < 0.1f) {
                    if (!(rng.uniform() < tmaxc)) {
                        T = RGB(0.0f);
                        return false;
                    }
                    T = T / tmaxc;
                }
            }
        }
        return !T.isBlack();
    });
    return T;
}

}  // namespace pm
