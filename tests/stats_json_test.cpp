#include "io/stats_json.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "core/error.h"
#include "core/peak_memory.h"

namespace pm {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

Stats exampleStats() {
    Stats s;
    LightStats a;
    a.global = {300000, RGB(0.25f, 0.5f, 1.0f / 3.0f), 4096, 1234};
    a.caustic = {70000, RGB(0.125f, 0.0f, 2.0f), 4096, 17};
    LightStats b;
    b.global = {100000, RGB(1e-6f), 0, 0};
    b.caustic = {0, RGB(0.0f), 0, 0};
    s.lights = {a, b};
    s.globalMapPhotons = 987654;
    s.causticMapPhotons = 4321;
    s.photonsDepthLimited = 12;
    s.invalidPhotons = 5;
    s.invalidSamples = 6;
    s.pixelsSkipped = 7;
    s.passes = 3;
    s.photonTracingSeconds = 1.5;
    s.mapBuildSeconds = 0.25;
    s.irradianceSeconds = 0.5;
    s.irradiancePoints = 2468;
    s.cameraSeconds = 7.75;
    s.totalSeconds = 9.625;
    s.peakMemoryBytes = size_t(3) << 32;  // does not fit in 32 bits
    return s;
}

void expectEmission(const json& j, const EmissionStats& e) {
    ASSERT_TRUE(j.is_object());
    EXPECT_EQ(j.at("photons_emitted").get<int64_t>(), e.photonsEmitted);
    const json& power = j.at("photon_power");
    ASSERT_TRUE(power.is_array());
    ASSERT_EQ(power.size(), 3u);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(power[c].get<float>(), e.photonPower[c]) << c;
    EXPECT_EQ(j.at("projection_cells_total").get<int>(), e.cellsTotal);
    EXPECT_EQ(j.at("projection_cells_occupied").get<int>(), e.cellsOccupied);
}

TEST(StatsJson, HasEveryKeyWithTheGivenValues) {
    const Stats s = exampleStats();
    const json j = statsToJson(s);

    ASSERT_TRUE(j.at("lights").is_array());
    ASSERT_EQ(j.at("lights").size(), 2u);
    for (size_t i = 0; i < 2; ++i) {
        const json& light = j.at("lights")[i];
        expectEmission(light, s.lights[i].global);
        expectEmission(light.at("caustic"), s.lights[i].caustic);
        EXPECT_EQ(light.size(), 5u) << "four global keys and 'caustic'";
    }
    EXPECT_EQ(j.at("global_map").at("photons").get<int64_t>(), 987654);
    EXPECT_EQ(j.at("caustic_map").at("photons").get<int64_t>(), 4321);
    EXPECT_EQ(j.at("photons_depth_limited").get<int64_t>(), 12);
    EXPECT_EQ(j.at("invalid_photons").get<int64_t>(), 5);
    EXPECT_EQ(j.at("invalid_samples").get<int64_t>(), 6);
    EXPECT_EQ(j.at("pixels_skipped").get<int64_t>(), 7);
    EXPECT_EQ(j.at("passes").get<int>(), 3);
    const json& t = j.at("times_s");
    EXPECT_EQ(t.at("photon_tracing").get<double>(), 1.5);
    EXPECT_EQ(t.at("map_build").get<double>(), 0.25);
    EXPECT_EQ(t.at("precompute_irradiance").get<double>(), 0.5);
    EXPECT_EQ(j.at("irradiance_points").get<int64_t>(), 2468);
    EXPECT_EQ(t.at("camera").get<double>(), 7.75);
    EXPECT_EQ(t.at("total").get<double>(), 9.625);
    EXPECT_EQ(j.at("peak_memory_bytes").get<uint64_t>(), uint64_t(3) << 32);
    EXPECT_EQ(j.size(), 11u);
}

TEST(StatsJson, NoLightsIsAnEmptyList) {
    const json j = statsToJson(Stats{});
    EXPECT_TRUE(j.at("lights").is_array());
    EXPECT_TRUE(j.at("lights").empty());
}

TEST(StatsJson, FileReadsBackAsTheSameDocument) {
    const fs::path dir =
        fs::temp_directory_path() / ("pm_stats_json_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const Stats s = exampleStats();
    writeStatsJson(dir / "stats.json", s);
    std::ifstream in(dir / "stats.json");
    EXPECT_EQ(json::parse(in), statsToJson(s));
    EXPECT_THROW(writeStatsJson(dir / "missing" / "stats.json", s), Error);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
    fs::remove_all(dir);
}

TEST(PeakMemory, CoversAnAllocationJustTouched) {
    // 64 MiB written page by page must be resident at some point, so the peak is at least that.
    const size_t size = size_t(64) << 20;
    std::vector<char> block(size, 1);
    EXPECT_GE(peakMemoryBytes(), size);
    EXPECT_EQ(block[size / 2], 1);
}

}  // namespace
}  // namespace pm
