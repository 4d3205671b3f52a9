#include "photon/irradiance_map.h"

#include <vector>

#include "core/parallel.h"
#include "distributed/cluster.h"
#include "photon/disc_coverage.h"

namespace pm {
namespace {

/// Sites whose normals differ more than this (cos 25°) are not interchangeable.
constexpr float kMinSiteNormalCosine = 0.9f;

}  // namespace

IrradianceMap::IrradianceMap(const PhotonMap& global, std::span<const SurfacePoint> sites,
                             const EstimateOptions& options, const Cluster* cluster,
                             const Scene* scene) {
    const LocalCluster local;
    const Cluster& c = cluster ? *cluster : local;
    const Share share = shareOf(sites.size(), c.rank(), c.size());
    const size_t first = share.begin;
    sites = sites.subspan(share.begin, share.end - share.begin);
    std::vector<Photon> points(sites.size());
    parallelForRanges(sites.size(), 1024, [&](size_t begin, size_t end) {
        EstimateScratch scratch;
        for (size_t i = begin; i < end; ++i) {
            const SurfacePoint& s = sites[i];
            auto one = [](Vec3) { return RGB(1.0f); };
            RGB e;
            if (scene) {
                // The probes from the site's index: the same on any number of ranks.
                Rng rng(0, first + i);
                e = coveredEstimate(*scene, global, s.position, s.normal, options, scratch, one,
                                    false, rng);
            } else {
                e = estimateRadiance(global, s.position, s.normal, options, scratch, one);
            }
            points[i] = Photon(s.position, s.normal, e, s.normal);
        }
    });
    if (c.size() > 1) points = allgather(c, points);
    points_.append(points);
    points_.build();
}

bool IrradianceMap::lookup(Vec3 x, Vec3 n, float maxRadius, RGB& irradiance) const {
    if (points_.empty()) return false;
    PhotonNeighbor nearest[1];
    KNearestResult found = points_.kNearest(x, 1, maxRadius, nearest, [n](const Photon& p) {
        return dot(p.normal(), n) > kMinSiteNormalCosine;
    });
    if (found.empty()) return false;
    irradiance = points_[found.neighbors[0].index].power;
    return true;
}

}  // namespace pm
