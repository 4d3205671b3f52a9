// NanoVDB files (.nvdb) as pbrt-v4's "nanovdb" medium reads them: one float grid by name,
// looked up by trilinear interpolation between voxel centres with the background (0 in a fog
// volume) outside the active voxels. Read through Debian's libnanovdb-dev (header-only).
#pragma once

#include <filesystem>
#include <string>

#include "core/bounds.h"
#include "medium/voxel_grid.h"

namespace pm {

/// A grid's values copied onto a dense VoxelGrid over its active voxels' index box (one voxel
/// of background around it), and where that grid lies in the grid's world space: VoxelGrid's
/// centres at (i + ½) / n of `box` are the voxel centres, so its lookup is NanoVDB's trilinear
/// sampler exactly (both blend toward 0 outside).
struct DenseGrid {
    VoxelGrid<float> values;
    Bounds3 box;
};

/// At most this many voxels in the dense copy (1 GiB of floats).
constexpr long long kMaxDenseVoxels = 1LL << 28;

/// Reads the float grid `gridName` of `file`. Throws pm::Error naming the file for a missing or
/// unreadable file, no grid of that name, a grid that is not of floats or not a fog volume
/// (pbrt-v4 takes FogVolume and Unknown), a negative or non-finite value, a voxel map that
/// rotates or shears, or more than kMaxDenseVoxels voxels in the active box.
DenseGrid readNanoVdbGrid(const std::filesystem::path& file, const std::string& gridName);

/// Whether `file` has a grid named `gridName` (false for an unreadable file).
bool nanoVdbHasGrid(const std::filesystem::path& file, const std::string& gridName);

}  // namespace pm
