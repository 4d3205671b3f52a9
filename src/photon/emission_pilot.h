// Importance-driven photon emission: photons where the camera looks. A pilot of photons emitted
// uniformly through each light's cells finds which cells send light to the surfaces the camera
// sees (its visible points and the next bounces of camera paths); the pass then emits through
// the cells in proportion to that, mixed with a uniform share so that every cell keeps a
// probability, and each photon carries the ratio of the uniform to the actual density:
// Φ_photon = Φ_light / n_e · (cells_objects / cells_total) · (1 / n_cells) / p_cell, Jensen eq. 1
// and 2 with the importance weight (an unbiased change of density, as in Peter and Pietrek
// 1998's importance-driven photon emission; the pilot only chooses the density).
#pragma once

#include <cstdint>
#include <vector>

#include "core/vec3.h"
#include "photon/emission_guide.h"
#include "photon/photon_map.h"
#include "photon/photon_walk.h"

namespace pm {

class Scene;

/// Points where photons matter: the visible points of camera paths (their first non-specular
/// hits) and, where the integrator looks up the maps there too, the next non-specular hit; and
/// the radius within which a photon reaches an estimate at a point.
class ImportanceIndex {
  public:
    /// Traces about `paths` camera paths through a grid over the image (seeded by `seed`);
    /// `nextHits`: keep their second non-specular hits too (final gathering looks there).
    ImportanceIndex(const Scene& scene, int paths, float radius, uint64_t seed, bool nextHits);
    /// Whether p lies within the radius of a visible point.
    bool nearVisible(Vec3 p) const;
    /// Calls f(id) for every point within the radius of p: ids 0 … points() − 1, the visible
    /// points first.
    template <class F>
    void forEachNear(Vec3 p, F&& f) const {
        const auto visible = static_cast<uint32_t>(visible_.size());
        if (!visible_.empty())
            visible_.forEachInRadius(p, radius_, [&](uint32_t i, float) { f(i); });
        if (!next_.empty())
            next_.forEachInRadius(p, radius_, [&](uint32_t i, float) { f(visible + i); });
    }
    size_t points() const { return visible_.size() + next_.size(); }
    float radius() const { return radius_; }

  private:
    PhotonMap visible_, next_;  ///< the points, as photons
    float radius_;
};

/// One guide per emitter, uniform over its cells: its projection map's, times 16 × 16 cells of
/// position on the disc for the environment.
std::vector<EmissionGuide> uniformGuides(const std::vector<PhotonEmitter>& emitters);

/// Sets every emitter's guide from a pilot of `pilotPhotons` photons (shared by power as the
/// pass's are) emitted uniformly through their cells: each point the pilot reaches gives a
/// credit of 1, shared among the pilot paths that reach it, to their cells.
/// `guides` receives one guide per emitter (the emitters point into it). Returns the pilot's
/// photons stored near the points and in all.
struct PilotResult {
    int64_t near = 0, stored = 0;
};
PilotResult guideEmission(const Scene& scene, std::vector<PhotonEmitter>& emitters,
                          std::vector<EmissionGuide>& guides, PhotonPass pass,
                          const ImportanceIndex& index, int64_t pilotPhotons, int maxDepth,
                          uint64_t seed);

}  // namespace pm
