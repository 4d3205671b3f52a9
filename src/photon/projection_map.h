// Projection maps (Jensen eq. 2): which cells of a light's emission sample space see geometry.
// Cells are a uniform grid over the light's sample square [0,1)², which the light maps to
// directions (point, spot, area) or disc positions (directional) with equal probability per
// cell. Photons leave only through occupied cells, each carrying the factor
// cells_objects / cells_total.
#pragma once

#include <cstdint>
#include <vector>

#include "core/vec3.h"
#include "scene/light.h"

namespace pm {

class Scene;

/// A bounding sphere of some geometry, as the projection map tests it.
struct BoundingSphere {
    Vec3 center;
    float radius = 0;
};

/// Bounding spheres of the scene's geometry, meshes cut into chunks so that large meshes stay
/// tight. `specularOnly` keeps only objects with a mirror or dielectric component (the
/// caustic map's targets). Emitters are left out: photons that reach them are absorbed.
std::vector<BoundingSphere> projectionTargets(const Scene& scene, bool specularOnly);

/// Each cell of a light's emission sample square as the projection map bounds it: the photon of
/// its middle (its direction, or its origin for a directional light) and how far the cell's
/// photons reach from it (an angle, or a distance). The same for both passes' maps: only their
/// targets differ.
struct ProjectionCells {
    ProjectionCells(const Light& light, int resolution);
    int resolution;
    bool directional;
    Vec3 center;   ///< the light's projection centre
    float spread;  ///< and how far its origins spread around it
    std::vector<EmittedPhoton> mid;
    std::vector<float> extent;
};

class ProjectionMap {
  public:
    /// A map with every cell occupied: emission unchanged (projection maps switched off).
    static ProjectionMap all();
    /// The same over resolution² cells, to be weighted by an EmissionGuide.
    static ProjectionMap all(int resolution);
    /// Marks, conservatively, every cell through which a photon could reach a target.
    ProjectionMap(const Light& light, const std::vector<BoundingSphere>& targets, int resolution)
        : ProjectionMap(ProjectionCells(light, resolution), targets) {}
    ProjectionMap(const ProjectionCells& cells, const std::vector<BoundingSphere>& targets);

    int cellsTotal() const { return resolution_ * resolution_; }
    int cellsOccupied() const { return static_cast<int>(occupied_.size()); }
    /// cells_objects / cells_total of eq. 2.
    float powerScale() const {
        return static_cast<float>(cellsOccupied()) / static_cast<float>(cellsTotal());
    }
    /// Uniform point (s1, s2) in the union of occupied cells, from three uniform numbers.
    void sample(float u0, float u1, float u2, float& s1, float& s2) const;
    /// Uniform point (s1, s2) in the i-th occupied cell.
    void sampleCell(size_t i, float u1, float u2, float& s1, float& s2) const;

  private:
    ProjectionMap() = default;
    int resolution_ = 1;
    std::vector<uint32_t> occupied_{0};  ///< indices y * resolution + x of occupied cells
};

}  // namespace pm
