// Inputs the fuzz targets (fuzz/, docs/reliability.md) found to crash, hang or leak a reader,
// kept in tests/data/regressions/: each must now be refused with its message, by the reader's
// entry point and by the CLI (exit 1, one error naming the file, nothing written).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/scene_json.h"
#include "temp_dir.h"

namespace {

namespace fs = std::filesystem;

const fs::path kRegressions = fs::path(PM_SOURCE_DIR) / "tests" / "data" / "regressions";

struct Regression {
    const char* file;     ///< in tests/data/regressions/
    const char* message;  ///< what the error says after the file name
    const char* finding;  ///< what the input did before the fix
};

void PrintTo(const Regression& r, std::ostream* os) { *os << r.file; }

const Regression kRegressionCases[] = {
    // scene_json_fuzz: a delimiter where a value belongs ("[" then "}") made JsonLocations,
    // which places the syntax error, loop forever without consuming input.
    {"json_locations_spin.json", ":5:1: invalid JSON: ", "timeout (infinite loop)"},
};

class FuzzRegression : public ::testing::TestWithParam<Regression> {};

TEST_P(FuzzRegression, ReaderRefusesWithItsMessage) {
    const Regression& r = GetParam();
    const fs::path file = kRegressions / r.file;
    ASSERT_TRUE(fs::is_regular_file(file)) << file;
    try {
        std::vector<std::string> warnings;
        pm::loadScene(file, &warnings);
        FAIL() << r.file << " was accepted (before its fix: " << r.finding << ")";
    } catch (const pm::Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(file.string() + r.message), std::string::npos) << what;
    }
}

TEST_P(FuzzRegression, CliExitsOneWithOneError) {
    const Regression& r = GetParam();
    const fs::path dir = fs::temp_directory_path() /
                         ("pm-fuzz-regression-" + std::to_string(getpid()) + "-" + r.file);
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path err = dir / "err.txt";
    const std::string cmd = "cd '" + dir.string() + "' && '" + PM_CLI_PATH + "' render '" +
                            (kRegressions / r.file).string() + "' -q -o out.pfm 2>'" +
                            err.string() + "'";
    const int status = std::system(cmd.c_str());
    const std::string text = pm::test::readFile(err);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << status << ": " << text;
    EXPECT_EQ(text.find("error:"), text.rfind("error:")) << text;
    EXPECT_NE(text.find(r.file + std::string(r.message)), std::string::npos) << text;
    EXPECT_FALSE(fs::exists(dir / "out.pfm"));
    fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Inputs, FuzzRegression, ::testing::ValuesIn(kRegressionCases),
                         [](const auto& info) {
                             std::string name = fs::path(info.param.file).stem().string();
                             for (char& c : name)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return name;
                         });

}  // namespace
