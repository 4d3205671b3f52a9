// NanoVDB media (src/io/nanovdb_grid.h, pbrt's "nanovdb" medium): a grid written here with
// NanoVDB's own builder reads back as its values at its voxels' world positions, trilinear
// between them and fading to 0 past the active voxels; the pbrt medium's σ = density · σ · scale
// there; and unreadable files, missing or non-float grids and bad values are errors naming
// the file and the place.
#include <gtest/gtest.h>
#include <nanovdb/util/GridBuilder.h>
#include <nanovdb/util/IO.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <variant>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "expect_error.h"
#include "io/nanovdb_grid.h"
#include "io/pbrt/pbrt_scene.h"
#include "medium/medium.h"
#include "temp_dir.h"

namespace pm {
namespace {

namespace fs = std::filesystem;

/// The density of voxel (i, j, k) of the test grid: 4 × 3 × 2 active voxels from (−1, 0, 2).
float density(int i, int j, int k) {
    return 1.0f + float(i + 1) + 10.0f * float(j) + 0.5f * float(k - 2);
}

constexpr double kVoxel = 0.25;
const nanovdb::Vec3d kOrigin(1, 2, 3);

/// World position of voxel (i, j, k): origin + voxel size · ijk.
Vec3 voxelPosition(int i, int j, int k) {
    return Vec3(float(kOrigin[0] + kVoxel * i), float(kOrigin[1] + kVoxel * j),
                float(kOrigin[2] + kVoxel * k));
}

class NanoVdb : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = test::freshTestDirectory("pm-nanovdb");
        write("density", nanovdb::GridClass::FogVolume,
              [](int i, int j, int k) { return density(i, j, k); });
    }
    void TearDown() override { fs::remove_all(dir_); }

    template <typename F>
    void write(const std::string& name, nanovdb::GridClass cls, F f,
               const std::string& file = "grid.nvdb",
               nanovdb::io::Codec codec = nanovdb::io::Codec::ZIP) {
        nanovdb::GridBuilder<float> builder(0.0f, cls);
        auto acc = builder.getAccessor();
        for (int i = -1; i <= 2; ++i)
            for (int j = 0; j <= 2; ++j)
                for (int k = 2; k <= 3; ++k) acc.setValue(nanovdb::Coord(i, j, k), f(i, j, k));
        nanovdb::io::writeGrid((dir_ / file).string(), builder.getHandle<>(kVoxel, kOrigin, name),
                               codec);
    }

    fs::path dir_;
};

/// The value of a read grid (dense or sparse) at u in its unit cube.
float lookupAt(const NanoVdbDensity& g, Vec3 u) {
    return std::visit([&](const auto& values) { return values.lookup(u); }, g.values);
}

/// Dense (the default for a grid this small) and sparse (no dense voxels allowed) read the same.
class NanoVdbBothLayouts : public NanoVdb, public ::testing::WithParamInterface<bool> {};

TEST_P(NanoVdbBothLayouts, ReadsTheValuesAtTheVoxelsAndTrilinearBetween) {
    const bool sparse = GetParam();
    const NanoVdbDensity g =
        readNanoVdbGrid(dir_ / "grid.nvdb", "density", sparse ? 0 : kMaxDenseVoxels);
    ASSERT_EQ(std::holds_alternative<SparseGrid>(g.values), sparse);
    auto lookup = [&](Vec3 p) {
        Vec3 u;
        for (int a = 0; a < 3; ++a) u[a] = (p[a] - g.box.lo[a]) / (g.box.hi[a] - g.box.lo[a]);
        return lookupAt(g, u);
    };
    for (int i = -1; i <= 2; ++i)
        for (int j = 0; j <= 2; ++j)
            for (int k = 2; k <= 3; ++k)
                EXPECT_NEAR(lookup(voxelPosition(i, j, k)), density(i, j, k), 1e-4f)
                    << i << " " << j << " " << k;
    // Halfway between two voxels: their mean; a voxel past the last one: half of it (the
    // background is 0); two voxels past: 0.
    const Vec3 mid = (voxelPosition(0, 1, 2) + voxelPosition(1, 1, 2)) * 0.5f;
    EXPECT_NEAR(lookup(mid), 0.5f * (density(0, 1, 2) + density(1, 1, 2)), 1e-4f);
    const Vec3 past = (voxelPosition(2, 1, 3) + voxelPosition(3, 1, 3)) * 0.5f;
    EXPECT_NEAR(lookup(past), 0.5f * density(2, 1, 3), 1e-4f);
    EXPECT_EQ(lookup(voxelPosition(3, 1, 3) + Vec3(0.01f, 0, 0)), 0.0f);
}

INSTANTIATE_TEST_SUITE_P(Layouts, NanoVdbBothLayouts, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "Sparse" : "Dense"; });

TEST_F(NanoVdb, SparseLookupsEqualTheDenseCopyAndItsMajorantsBoundThem) {
    const NanoVdbDensity dense = readNanoVdbGrid(dir_ / "grid.nvdb", "density");
    const NanoVdbDensity sparse = readNanoVdbGrid(dir_ / "grid.nvdb", "density", 0);
    EXPECT_EQ(sparse.box.lo, dense.box.lo);
    EXPECT_EQ(sparse.box.hi, dense.box.hi);
    const SparseGrid& s = std::get<SparseGrid>(sparse.values);
    constexpr int kCells = 4;
    const std::vector<float> maxima = s.cellMaxima(kCells);
    float largest = 0;
    Rng rng(5, 0);
    for (int i = 0; i < 20000; ++i) {
        const Vec3 u(rng.uniform(), rng.uniform(), rng.uniform());
        const float v = lookupAt(sparse, u);
        // The same arithmetic on the same values, up to the index offset's rounding.
        EXPECT_NEAR(v, lookupAt(dense, u), 1e-5f * (1 + v)) << u.x << " " << u.y << " " << u.z;
        auto cell = [&](float x) { return std::min(int(x * kCells), kCells - 1); };
        EXPECT_LE(v, maxima[size_t((cell(u.z) * kCells + cell(u.y)) * kCells + cell(u.x))] + 1e-5f);
        largest = std::max(largest, v);
    }
    // The bound is the block's maximum, not far above what lookups reach.
    EXPECT_NEAR(*std::max_element(maxima.begin(), maxima.end()), density(2, 2, 3), 1e-6f);
    EXPECT_GT(largest, 0.5f * density(2, 2, 3));
}

// Two voxels 1500 apart on each axis: an active box of 1502³ ≈ 3.4e9 voxels, 13 GB as a dense
// copy, is read as the sparse tree; a medium over it attenuates by its density where it is
// dense and not elsewhere.
TEST_F(NanoVdb, GridsBeyondADenseCopyStaySparse) {
    nanovdb::GridBuilder<float> builder(0.0f, nanovdb::GridClass::FogVolume);
    auto acc = builder.getAccessor();
    // A 16³ block of density 2 at the origin, and one voxel far away.
    for (int i = 0; i < 16; ++i)
        for (int j = 0; j < 16; ++j)
            for (int k = 0; k < 16; ++k) acc.setValue(nanovdb::Coord(i, j, k), 2.0f);
    acc.setValue(nanovdb::Coord(1500, 1500, 1500), 1.0f);
    constexpr double kSize = 1.0 / 16;
    nanovdb::io::writeGrid((dir_ / "far.nvdb").string(),
                           builder.getHandle<>(kSize, nanovdb::Vec3d(0, 0, 0), "density"));
    const NanoVdbDensity g = readNanoVdbGrid(dir_ / "far.nvdb", "density");
    ASSERT_TRUE(std::holds_alternative<SparseGrid>(g.values));
    const Medium m = Medium::densityGrid(std::get<SparseGrid>(g.values), RGB(0.5f), RGB(0.25f),
                                         0.0f, g.box, Affine3());
    auto sigmaT = [&](Vec3 p) { return (m.at(p).sigmaA + m.at(p).sigmaS).g; };
    EXPECT_NEAR(sigmaT(Vec3(0.5f, 0.5f, 0.5f)), 0.75f * 2, 1e-5f);
    EXPECT_NEAR(sigmaT(Vec3(1500 * kSize, 1500 * kSize, 1500 * kSize)), 0.75f, 1e-5f);
    EXPECT_EQ(sigmaT(Vec3(50, 50, 50)), 0.0f);
    // Along x through the block's middle (voxel centre 8 in y and z), the trilinear density
    // rises from 0 to 2 over a voxel, holds and falls: it integrates to 2 · 16 voxels of 1/16,
    // so τ = 0.75 · 2 = 1.5. Ratio
    // tracking's estimates lie in [0, 1]; their mean over 20000 rays has σ ≤ 0.5 / √20000 =
    // 0.0035, and 0.012 is 3.4σ.
    const Ray ray{Vec3(-1, 0.5f, 0.5f), Vec3(1, 0, 0)};
    Rng rng(3, 0);
    double sum = 0;
    constexpr int kRays = 20000;
    for (int i = 0; i < kRays; ++i) sum += m.transmittance(ray, 3, rng).g;
    EXPECT_NEAR(sum / kRays, std::exp(-1.5), 0.012);
    // A ray that misses the block and the far voxel crosses nothing.
    EXPECT_EQ(m.transmittance(Ray{Vec3(-1, 40, 40), Vec3(1, 0, 0)}, 200, rng).g, 1.0f);
}

TEST_F(NanoVdb, UncompressedAndBloscFilesReadTheSame) {
    // grid.nvdb is ZIP-compressed; the same grid uncompressed and in Blosc reads the same.
    const NanoVdbDensity zip = readNanoVdbGrid(dir_ / "grid.nvdb", "density");
    for (auto [codec, file] : {std::pair{nanovdb::io::Codec::NONE, "none.nvdb"},
                               std::pair{nanovdb::io::Codec::BLOSC, "blosc.nvdb"}}) {
        write(
            "density", nanovdb::GridClass::FogVolume,
            [](int i, int j, int k) { return density(i, j, k); }, file, codec);
        const NanoVdbDensity g = readNanoVdbGrid(dir_ / file, "density");
        EXPECT_EQ(g.box.lo, zip.box.lo) << file;
        EXPECT_EQ(g.box.hi, zip.box.hi) << file;
        EXPECT_EQ(lookupAt(g, Vec3(0.4f, 0.5f, 0.6f)), lookupAt(zip, Vec3(0.4f, 0.5f, 0.6f)))
            << file;
    }
}

TEST_F(NanoVdb, PbrtMediumScalesTheDensity) {
    std::vector<std::string> w;
    const SceneDescription d = parsePbrtScene(
        "MakeNamedMedium \"smoke\" \"string type\" \"nanovdb\" \"string filename\" \"grid.nvdb\" "
        "\"rgb sigma_a\" [0.5 1 2] \"rgb sigma_s\" [3 3 3] \"float scale\" 2\n"
        "Camera \"perspective\"\nWorldBegin\nLightSource \"point\" \"point3 from\" [0 1 0]\n"
        "Shape \"sphere\"\n",
        "t.pbrt", dir_, &w, false);
    EXPECT_TRUE(w.empty()) << w[0];
    ASSERT_EQ(d.media.size(), 1u);
    // pbrt's x is our −x (the handedness mirror).
    const Vec3 p = voxelPosition(1, 2, 3);
    const MediumPoint mp = d.media[0].at(Vec3(-p.x, p.y, p.z));
    EXPECT_NEAR(mp.sigmaA.b, 2 * 2 * density(1, 2, 3), 1e-3f);
    EXPECT_NEAR(mp.sigmaS.r, 3 * 2 * density(1, 2, 3), 1e-3f);
}

TEST_F(NanoVdb, BadFilesAndGridsAreErrorsNamingTheFile) {
    const fs::path file = dir_ / "grid.nvdb";
    EXPECT_EQ(test::errorMessage([&] { readNanoVdbGrid(file, "smoke"); }),
              file.string() + ": no grid named \"smoke\" (it has \"density\")");
    EXPECT_EQ(test::errorMessage([&] { readNanoVdbGrid(dir_ / "none.nvdb", "density"); }),
              (dir_ / "none.nvdb").string() + ": no such file");
    { std::ofstream(dir_ / "junk.nvdb") << "not a grid"; }
    EXPECT_EQ(test::errorMessage([&] { readNanoVdbGrid(dir_ / "junk.nvdb", "density"); }),
              (dir_ / "junk.nvdb").string() + ": not a NanoVDB file (no grid in it)");
    write(
        "density", nanovdb::GridClass::FogVolume, [](int, int, int) { return -1.0f; },
        "negative.nvdb");
    EXPECT_EQ(test::errorMessage([&] { readNanoVdbGrid(dir_ / "negative.nvdb", "density"); }),
              (dir_ / "negative.nvdb").string() +
                  ": the grid \"density\" has a negative or non-finite value at voxel (-1, 0, 2)");
    // The sparse layout checks every stored value too (the first in the tree's order).
    EXPECT_NE(test::errorMessage([&] {
                  readNanoVdbGrid(dir_ / "negative.nvdb", "density", 0);
              }).find("has a negative or non-finite value at voxel"),
              std::string::npos);
    write(
        "density", nanovdb::GridClass::LevelSet, [](int, int, int) { return 1.0f; },
        "levelset.nvdb");
    EXPECT_EQ(test::errorMessage([&] { readNanoVdbGrid(dir_ / "levelset.nvdb", "density"); }),
              (dir_ / "levelset.nvdb").string() +
                  ": the grid \"density\" is not a fog volume (pbrt-v4 reads densities)");
    // In a pbrt file: at the filename's place.
    try {
        parsePbrtScene(
            "MakeNamedMedium \"smoke\" \"string type\" \"nanovdb\" \"string filename\" "
            "\"none.nvdb\"\nCamera \"perspective\"\nWorldBegin\n",
            "t.pbrt", dir_, nullptr, false);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "t.pbrt:1:49: nanovdb medium \"smoke\": " +
                                             (dir_ / "none.nvdb").string() + ": no such file");
    }
}

}  // namespace
}  // namespace pm
