#include "scene/emissive_region.h"

#include "core/sampling.h"
#include "scene/shape.h"

namespace pm {
namespace {

/// The box of every world shape whose inside is `medium` (empty if none).
Bounds3 insideOf(const SceneDescription& desc, int medium) {
    Bounds3 box;
    for (const TriangleMesh& m : desc.meshes)
        if (m.media.isTransition() && m.media.inside == medium) box.extend(boundsOf(m));
    for (const Sphere& s : desc.spheres)
        if (s.media.isTransition() && s.media.inside == medium) box.extend(boundsOf(s));
    return box;
}

}  // namespace

std::vector<EmissiveRegion> emissiveRegions(const SceneDescription& desc) {
    std::vector<EmissiveRegion> regions;
    for (size_t i = 0; i < desc.media.size(); ++i) {
        const Medium& m = desc.media[i];
        if (!m.emits()) continue;
        const int index = static_cast<int>(i);
        const Bounds3 box = insideOf(desc, index);
        if (box.empty()) continue;
        const Vec3 d = box.diagonal();
        const MediumPoint at = m.at(box.lo);  // homogeneous: the same everywhere
        // Φ = ∫∫ σa Le dω dV over the box: 4π σa Le V.
        const RGB power = at.sigmaA * at.Le * (4.0f * kPi * d.x * d.y * d.z);
        if (power.isBlack()) continue;
        regions.push_back({index, box, power});
    }
    return regions;
}

std::vector<std::string> emissionWarnings(const SceneDescription& desc) {
    std::vector<std::string> warnings;
    for (size_t i = 0; i < desc.media.size(); ++i) {
        const Medium& m = desc.media[i];
        if (!m.emits()) continue;
        if (!insideOf(desc, static_cast<int>(i)).empty()) continue;
        warnings.push_back("medium \"" + m.name +
                           "\" emits but is the inside of no shape: it sends no photons, and "
                           "its light is seen only along the rays that cross it");
    }
    return warnings;
}

}  // namespace pm
