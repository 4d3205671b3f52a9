// What a render will need in memory, estimated from the scene before anything is allocated, so
// that a photon count far beyond the machine is refused with a message instead of swapping or
// being killed.
#pragma once

#include <cstdint>
#include <string>

namespace pm {

class Scene;

struct MemoryEstimate {
    uint64_t bytes = 0;
    std::string breakdown;  ///< the largest parts, e.g. "global photons 6.4 GB, image 3.0 MB"
};

/// The memory the scene's render (its integrator and settings) is expected to need at its peak.
/// Photon maps are estimated at 1 / (1 − a) stored photons per emitted global photon, a the
/// largest diffuse + glossy albedo of the scene's materials (capped at 0.95), one per caustic
/// photon, 32 B each plus kd-tree nodes and precomputed irradiance.
MemoryEstimate estimateMemory(const Scene& scene);

/// Throws pm::Error when estimateMemory(scene) exceeds `limitBytes` (0: the memory the machine
/// has available now), naming the estimate, the limit and what to change.
void checkMemory(const Scene& scene, uint64_t limitBytes);

/// "1.5 GB", "320 MB", "12 kB": decimal units, three significant digits.
std::string formatBytes(double bytes);

}  // namespace pm
