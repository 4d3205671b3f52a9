// A density grid too large to copy onto a dense VoxelGrid (NanoVDB's sparse tree: pbrt-v4's
// "nanovdb" medium, io/nanovdb_grid.h), looked up as VoxelGrid is: trilinear between voxel
// centres over the unit cube of an index box, blending toward the background outside the
// stored voxels. Its majorants come from the tree's blocks, not from every voxel.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <vector>

#include "core/vec3.h"

namespace pm {

class SparseGrid {
  public:
    /// The tree a reader keeps in memory.
    class Tree {
      public:
        virtual ~Tree() = default;
        /// The trilinear value at index-space point (x, y, z): voxel ijk's value sits at ijk.
        virtual float trilinear(float x, float y, float z) const = 0;
        /// Calls f(lo, hi, max) for boxes of voxels (inclusive index ranges) that together
        /// hold every value that is not 0, each with the largest value inside it.
        virtual void forEachBlock(
            const std::function<void(const std::array<int, 3>& lo, const std::array<int, 3>& hi,
                                     float max)>& f) const = 0;
    };

    SparseGrid() = default;
    /// The unit cube spans voxel centres lo .. lo + n − 1 as VoxelGrid's (i + ½) / n do.
    SparseGrid(std::shared_ptr<const Tree> tree, std::array<int, 3> lo, std::array<int, 3> n)
        : tree_(std::move(tree)), lo_(lo), n_(n) {}

    /// The value at u in [0, 1]³ (VoxelGrid::lookup's arithmetic).
    float lookup(Vec3 u) const {
        return tree_->trilinear(float(lo_[0]) + (u.x * float(n_[0]) - 0.5f),
                                float(lo_[1]) + (u.y * float(n_[1]) - 0.5f),
                                float(lo_[2]) + (u.z * float(n_[2]) - 0.5f));
    }

    /// The largest value a lookup inside each cell of a resolution³ partition of the unit
    /// cube can blend, cells x fastest: a block's values reach one voxel past it.
    std::vector<float> cellMaxima(int resolution) const;

  private:
    std::shared_ptr<const Tree> tree_;
    std::array<int, 3> lo_{}, n_{};
};

}  // namespace pm
