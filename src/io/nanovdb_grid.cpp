#include "io/nanovdb_grid.h"

#include <nanovdb/NanoVDB.h>
#include <nanovdb/util/IO.h>

#include <cmath>
#include <exception>
#include <vector>

#include "core/error.h"

namespace pm {
namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
    throw Error(FileLoc{file.string()}, what);
}

nanovdb::GridHandle<> readHandle(const std::filesystem::path& file, const std::string& gridName) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
        fail(file, std::filesystem::exists(file, ec) ? "not a regular file" : "no such file");
    try {
        return nanovdb::io::readGrid(file.string(), gridName);
    } catch (const std::exception& e) {
        fail(file, std::string("cannot read the NanoVDB file: ") + e.what());
    }
}

}  // namespace

bool nanoVdbHasGrid(const std::filesystem::path& file, const std::string& gridName) {
    try {
        return nanovdb::io::hasGrid(file.string(), gridName);
    } catch (const std::exception&) {
        return false;
    }
}

DenseGrid readNanoVdbGrid(const std::filesystem::path& file, const std::string& gridName) {
    const nanovdb::GridHandle<> handle = readHandle(file, gridName);
    if (!handle) {
        std::string names;
        try {
            for (const nanovdb::io::GridMetaData& m : nanovdb::io::readGridMetaData(file.string()))
                names += (names.empty() ? "" : ", ") + ("\"" + m.gridName + "\"");
        } catch (const std::exception&) {
        }
        if (names.empty()) fail(file, "not a NanoVDB file (no grid in it)");
        fail(file, "no grid named \"" + gridName + "\" (it has " + names + ")");
    }
    const nanovdb::FloatGrid* grid = handle.grid<float>();
    if (!grid) fail(file, "the grid \"" + gridName + "\" does not hold floats");
    if (!grid->isFogVolume() && grid->gridClass() != nanovdb::GridClass::Unknown)
        fail(file, "the grid \"" + gridName + "\" is not a fog volume (pbrt-v4 reads densities)");
    // index → world: world = M · ijk + v, M row-major. Only a scale and a translation keep the
    // voxels on the axes of a VoxelGrid's box.
    const nanovdb::Map& map = grid->map();
    auto matrix = [&](int r, int c) { return map.mMatD[static_cast<size_t>(3 * r + c)]; };
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            if (r != c && matrix(r, c) != 0)
                fail(file, "the grid \"" + gridName +
                               "\" rotates or shears its voxels (only scaled and translated "
                               "grids are read)");
    for (int a = 0; a < 3; ++a)
        if (!(matrix(a, a) > 0) || !std::isfinite(matrix(a, a)))
            fail(file, "the grid \"" + gridName + "\" has a voxel size that is not positive");

    DenseGrid out;
    if (grid->isEmpty()) {
        // No active voxel: nothing scatters (a grid of one background voxel at the origin).
        out.values = VoxelGrid<float>(1, 1, 1, {0.0f});
        out.box.lo = Vec3(0, 0, 0);
        out.box.hi = Vec3(1, 1, 1);
        return out;
    }
    // The active box and one voxel of background around it, so that the dense lookup fades to
    // the background as NanoVDB's trilinear sampler does.
    const nanovdb::CoordBBox ib = grid->indexBBox();
    int lo[3], n[3];
    long long count = 1;
    for (int a = 0; a < 3; ++a) {
        lo[a] = ib.min()[a] - 1;
        n[a] = ib.max()[a] - ib.min()[a] + 3;
        count *= n[a];
    }
    if (count > kMaxDenseVoxels)
        fail(file, "the grid \"" + gridName + "\" spans " + std::to_string(n[0]) + " x " +
                       std::to_string(n[1]) + " x " + std::to_string(n[2]) + " voxels; at most " +
                       std::to_string(kMaxDenseVoxels) + " are read (a dense copy)");
    std::vector<float> values(static_cast<size_t>(count));
    auto accessor = grid->getAccessor();
    size_t i = 0;
    for (int z = 0; z < n[2]; ++z)
        for (int y = 0; y < n[1]; ++y)
            for (int x = 0; x < n[0]; ++x) {
                const float v = accessor.getValue(nanovdb::Coord(lo[0] + x, lo[1] + y, lo[2] + z));
                if (!(v >= 0) || !std::isfinite(v))
                    fail(file, "the grid \"" + gridName +
                                   "\" has a negative or non-finite value at voxel (" +
                                   std::to_string(lo[0] + x) + ", " + std::to_string(lo[1] + y) +
                                   ", " + std::to_string(lo[2] + z) + ")");
                values[i++] = v;
            }
    out.values = VoxelGrid<float>(n[0], n[1], n[2], std::move(values));
    // Voxel ijk's value sits at index coordinate ijk: the dense grid's centres lo + k, so its
    // box runs from lo − ½ to lo + n − ½ in index space.
    for (int a = 0; a < 3; ++a) {
        const double s = matrix(a, a), t = map.mVecD[a];
        out.box.lo[a] = float(s * (lo[a] - 0.5) + t);
        out.box.hi[a] = float(s * (lo[a] + n[a] - 0.5) + t);
    }
    return out;
}

}  // namespace pm
