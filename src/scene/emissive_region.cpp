#include "scene/emissive_region.h"

#include <limits>

#include "core/error.h"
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
        // Φ = ∫∫ σa Le dω dV over the box: 4π σa Le V (in double: a large box's volume
        // overflows a float before the coefficients scale it down).
        const double volume = 4.0 * kPi * double(d.x) * double(d.y) * double(d.z);
        RGB power;
        for (int c = 0; c < 3; ++c) {
            const double p = double(at.sigmaA[c]) * double(at.Le[c]) * volume;
            if (!(p <= double(std::numeric_limits<float>::max())))
                throw Error(FileLoc{desc.source},
                            "medium \"" + m.name +
                                "\": the power it emits, 4π σa Le times the volume of the shapes "
                                "it fills, is too large for a float");
            power[c] = static_cast<float>(p);
        }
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
