// The volume photon map seen by a ray: each photon a sphere of its own radius, found along a
// whole ray segment at once (the beam radiance estimate of Jarosz, Zwicker and Jensen 2008).
#pragma once

#include <embree3/rtcore.h>

#include <cstdint>
#include <vector>

#include "core/ray.h"
#include "photon/photon_map.h"

namespace pm {

class VolumeBeamMap {
  public:
    VolumeBeamMap() = default;
    /// Radii from the volume map itself: each photon's distance to its k-th nearest neighbour
    /// (Jarosz et al. 2008, §5), at most maxRadius; an Embree scene of the spheres on `device`.
    VolumeBeamMap(RTCDevice device, const PhotonMap& volume, uint32_t k, float maxRadius);
    ~VolumeBeamMap();
    VolumeBeamMap(const VolumeBeamMap&) = delete;
    VolumeBeamMap& operator=(const VolumeBeamMap&) = delete;
    VolumeBeamMap(VolumeBeamMap&& other) noexcept;
    VolumeBeamMap& operator=(VolumeBeamMap&& other) noexcept;

    bool empty() const { return scene_ == nullptr; }
    float radius(uint32_t i) const { return spheres_[4 * size_t{i} + 3]; }

    /// The photons within their radius of the segment ray.o + t ray.d, t in [0, tEnd), whose
    /// projection onto the line lies on the segment, ordered by t. ray.d is unit.
    void along(const Ray& ray, float tEnd, std::vector<BeamPhoton>& out) const;

  private:
    RTCScene scene_ = nullptr;
    std::vector<float> spheres_;  ///< x, y, z, r per photon (Embree's RTC_FORMAT_FLOAT4)
    float largestRadius_ = 0;
};

}  // namespace pm
