// A fresh scratch directory per test, for tests that write files.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace pm::test {

/// temp/PREFIX-PID-TEST, emptied and created: the process id keeps parallel ctest runs apart,
/// the test's name keeps the tests of one run apart. The caller removes it in TearDown.
inline std::filesystem::path freshTestDirectory(const std::string& prefix) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                (prefix + "-" + std::to_string(::getpid()) + "-" + info->name());
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace pm::test
