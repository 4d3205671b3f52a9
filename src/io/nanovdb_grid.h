// NanoVDB files (.nvdb) as pbrt-v4's "nanovdb" medium reads them: one float grid by name,
// looked up by trilinear interpolation between voxel centres with the background (0 in a fog
// volume) outside the active voxels. Read through Debian's libnanovdb-dev (header-only).
#pragma once

#include <filesystem>
#include <string>
#include <variant>

#include "core/bounds.h"
#include "medium/sparse_grid.h"
#include "medium/voxel_grid.h"

namespace pm {

/// A grid's values over its active voxels' index box (one voxel of background around it), and
/// where that box lies in the grid's world space: the lookup's centres at (i + ½) / n of `box`
/// are the voxel centres, so it is NanoVDB's trilinear sampler exactly (both blend toward the
/// background outside). Copied onto a dense VoxelGrid (the faster lookup) up to a voxel count,
/// kept as NanoVDB's sparse tree above it.
struct NanoVdbDensity {
    std::variant<VoxelGrid<float>, SparseGrid> values;
    Bounds3 box;
};

/// The most voxels copied onto a dense grid (1 GiB of floats); larger boxes stay sparse.
constexpr long long kMaxDenseVoxels = 1LL << 28;

/// Reads the float grid `gridName` of `file`, dense if its box has at most `maxDenseVoxels`
/// voxels. Throws pm::Error naming the file for a missing or unreadable file, no grid of that
/// name, a grid that is not of floats or not a fog volume (pbrt-v4 takes FogVolume and
/// Unknown), a negative or non-finite value, or a voxel map that rotates or shears.
NanoVdbDensity readNanoVdbGrid(const std::filesystem::path& file, const std::string& gridName,
                               long long maxDenseVoxels = kMaxDenseVoxels);

/// Whether `file` has a grid named `gridName` (false for an unreadable file).
bool nanoVdbHasGrid(const std::filesystem::path& file, const std::string& gridName);

}  // namespace pm
