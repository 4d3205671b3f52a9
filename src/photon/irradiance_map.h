// Precomputed irradiance (Christensen 1999): irradiance estimated once at a subset of the global
// photons' positions, so that final gathering looks up the nearest precomputed value instead of
// running a k-nearest radiance estimate per gather ray.
#pragma once

#include <span>

#include "core/rgb.h"
#include "core/vec3.h"
#include "photon/photon_map.h"
#include "photon/radiance_estimate.h"

namespace pm {

class Cluster;
class Scene;

/// A point on a surface with its unit normal (on the side the photon arrived from).
struct SurfacePoint {
    Vec3 position;
    Vec3 normal;
};

class IrradianceMap {
  public:
    IrradianceMap() = default;
    /// Estimates irradiance E = (1 / πr²) Σ ΔΦ_p (eq. 7 with f_r = 1) from `global` at every
    /// site, in parallel, from the photons of at most options.maxPhotonDepth events. With a
    /// `cluster` of several ranks, each rank estimates a contiguous share of the sites and the
    /// estimates are gathered in rank order: every rank builds the single process's map. With
    /// `scene` and options.discCoverage, radius-limited estimates are divided by their disc's
    /// coverage (photon/disc_coverage.h).
    IrradianceMap(const PhotonMap& global, std::span<const SurfacePoint> sites,
                  const EstimateOptions& options, const Cluster* cluster = nullptr,
                  const Scene* scene = nullptr);

    bool empty() const { return points_.empty(); }
    size_t size() const { return points_.size(); }

    /// Irradiance of the nearest site within maxRadius whose normal is within ~25° of n;
    /// false when there is none (the caller then estimates from the photons).
    bool lookup(Vec3 x, Vec3 n, float maxRadius, RGB& irradiance) const;

  private:
    /// Sites as photon records: position, normal in the direction slot, irradiance as power.
    PhotonMap points_;
};

}  // namespace pm
