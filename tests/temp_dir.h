// Files in tests: a fresh scratch directory per test, a whole file written and read back.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace pm::test {

/// temp/PREFIX-PID-TEST, emptied and created: the process id keeps parallel ctest runs apart,
/// the test's name keeps the tests of one run apart (a parameterised test's "Name/3" as
/// "Name-3", one directory). The caller removes it in TearDown.
inline std::filesystem::path freshTestDirectory(const std::string& prefix) {
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::replace(name.begin(), name.end(), '/', '-');
    std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                (prefix + "-" + std::to_string(::getpid()) + "-" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

/// The bytes of file `p`; empty if it cannot be opened.
inline std::string readFile(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Writes `bytes` to file `p`, replacing it.
inline void writeFile(const std::filesystem::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
}

}  // namespace pm::test
