#include "io/nanovdb_grid.h"

#include <nanovdb/NanoVDB.h>
#include <nanovdb/util/IO.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <memory>
#include <type_traits>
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

/// NanoVDB's tree behind a SparseGrid: the file's grid, kept in memory as read.
class NanoVdbTree final : public SparseGrid::Tree {
  public:
    explicit NanoVdbTree(nanovdb::GridHandle<> handle)
        : handle_(std::move(handle)), grid_(*handle_.grid<float>()) {}

    // VoxelGrid::lookup's interpolation, over the tree's values (the background beyond them).
    float trilinear(float x, float y, float z) const override {
        const int ix = int(std::floor(x)), iy = int(std::floor(y)), iz = int(std::floor(z));
        const float dx = x - float(ix), dy = y - float(iy), dz = z - float(iz);
        auto accessor = grid_.getAccessor();
        auto at = [&](int i, int j, int k) { return accessor.getValue(nanovdb::Coord(i, j, k)); };
        auto lerp = [](float t, float a, float b) { return a * (1 - t) + b * t; };
        auto x0 = [&](int j, int k) { return lerp(dx, at(ix, j, k), at(ix + 1, j, k)); };
        auto y0 = [&](int k) { return lerp(dy, x0(iy, k), x0(iy + 1, k)); };
        return lerp(dz, y0(iz), y0(iz + 1));
    }

    void forEachBlock(const std::function<void(const std::array<int, 3>&, const std::array<int, 3>&,
                                               float)>& f) const override {
        auto block = [&](const nanovdb::Coord& origin, uint32_t dim, float max) {
            const std::array<int, 3> lo{origin[0], origin[1], origin[2]};
            const int d = int(dim) - 1;
            f(lo, {lo[0] + d, lo[1] + d, lo[2] + d}, max);
        };
        visit(block, [&](const Leaf& leaf) {
            float max = 0;
            for (uint32_t i = 0; i < Leaf::SIZE; ++i) max = std::max(max, leaf.getValue(i));
            block(leaf.origin(), Leaf::dim(), max);
        });
    }

    /// Calls f(ijk, value) for every stored value: each voxel of every leaf, and every tile at
    /// its origin.
    template <typename F>
    void forEachValue(F&& f) const {
        if (const float b = grid_.tree().background(); !(b >= 0) || !std::isfinite(b))
            f(grid_.indexBBox().min(), b);
        visit([&](const nanovdb::Coord& origin, uint32_t, float v) { f(origin, v); },
              [&](const Leaf& leaf) {
                  for (uint32_t i = 0; i < Leaf::SIZE; ++i)
                      f(leaf.offsetToGlobalCoord(i), leaf.getValue(i));
              });
    }

  private:
    using Leaf = nanovdb::NanoLeaf<float>;

    /// tile(origin, dim, value) for the root's, upper and lower nodes' tiles, leaf(leaf) for
    /// every leaf. Through the nodes' tables: the tile iterators' getOrigin() does not compile
    /// or lacks its return in NanoVDB 32.4.
    template <typename Tile, typename LeafF>
    void visit(Tile&& tile, LeafF&& leaf) const {
        auto internal = [&](const auto& node, auto&& child) {
            using Node = std::decay_t<decltype(node)>;
            for (uint32_t i = 0; i < Node::SIZE; ++i) {
                if (node.childMask().isOn(i))
                    child(*node.data()->getChild(i));
                else
                    tile(node.offsetToGlobalCoord(i), Node::ChildNodeType::dim(),
                         node.data()->getValue(i));
            }
        };
        const auto& root = grid_.tree().root();
        for (uint32_t t = 0; t < root.tileCount(); ++t) {
            const auto* rootTile = root.data()->tile(t);
            if (!rootTile->isChild()) {
                tile(rootTile->origin(), nanovdb::NanoUpper<float>::dim(), rootTile->value);
                continue;
            }
            internal(*root.data()->getChild(rootTile),
                     [&](const nanovdb::NanoLower<float>& lower) { internal(lower, leaf); });
        }
    }

    nanovdb::GridHandle<> handle_;
    const nanovdb::FloatGrid& grid_;
};

}  // namespace

bool nanoVdbHasGrid(const std::filesystem::path& file, const std::string& gridName) {
    try {
        return nanovdb::io::hasGrid(file.string(), gridName);
    } catch (const std::exception&) {
        return false;
    }
}

NanoVdbDensity readNanoVdbGrid(const std::filesystem::path& file, const std::string& gridName,
                               long long maxDenseVoxels) {
    nanovdb::GridHandle<> handle = readHandle(file, gridName);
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
    // voxels on the axes of the lookup's box.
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

    NanoVdbDensity out;
    if (grid->isEmpty()) {
        // No active voxel: nothing scatters (a grid of one background voxel at the origin).
        out.values = VoxelGrid<float>(1, 1, 1, {0.0f});
        out.box.lo = Vec3(0, 0, 0);
        out.box.hi = Vec3(1, 1, 1);
        return out;
    }
    auto badValue = [&](const nanovdb::Coord& ijk) {
        fail(file, "the grid \"" + gridName + "\" has a negative or non-finite value at voxel (" +
                       std::to_string(ijk[0]) + ", " + std::to_string(ijk[1]) + ", " +
                       std::to_string(ijk[2]) + ")");
    };
    // The active box and one voxel of background around it, so that the lookup fades to the
    // background as NanoVDB's trilinear sampler does.
    const nanovdb::CoordBBox ib = grid->indexBBox();
    std::array<int, 3> lo, n;
    long long count = 1;
    for (int a = 0; a < 3; ++a) {
        lo[a] = ib.min()[a] - 1;
        n[a] = ib.max()[a] - ib.min()[a] + 3;
        count *= n[a];
    }
    // Voxel ijk's value sits at index coordinate ijk: the lookup's centres lo + k, so its box
    // runs from lo − ½ to lo + n − ½ in index space.
    for (int a = 0; a < 3; ++a) {
        const double s = matrix(a, a), t = map.mVecD[a];
        out.box.lo[a] = float(s * (lo[a] - 0.5) + t);
        out.box.hi[a] = float(s * (lo[a] + n[a] - 0.5) + t);
    }
    if (count > maxDenseVoxels) {
        // Every stored value, tiles and leaves, is checked once, as the dense copy checks its.
        auto tree = std::make_shared<const NanoVdbTree>(std::move(handle));
        tree->forEachValue([&](const nanovdb::Coord& ijk, float v) {
            if (!(v >= 0) || !std::isfinite(v)) badValue(ijk);
        });
        out.values = SparseGrid(std::move(tree), lo, n);
        return out;
    }
    std::vector<float> values(static_cast<size_t>(count));
    auto accessor = grid->getAccessor();
    size_t i = 0;
    for (int z = 0; z < n[2]; ++z)
        for (int y = 0; y < n[1]; ++y)
            for (int x = 0; x < n[0]; ++x) {
                const nanovdb::Coord ijk(lo[0] + x, lo[1] + y, lo[2] + z);
                const float v = accessor.getValue(ijk);
                if (!(v >= 0) || !std::isfinite(v)) badValue(ijk);
                values[i++] = v;
            }
    out.values = VoxelGrid<float>(n[0], n[1], n[2], std::move(values));
    return out;
}

}  // namespace pm
