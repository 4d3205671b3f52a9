// libFuzzer target for SPPM checkpoints (readCheckpoint, as `photonmap resume` calls it). The
// file is written to /tmp per input. A random body almost never matches its CRC-32, so when the
// first byte is odd the target first stamps the true size and checksum into the input (after
// dropping that byte): the fuzzer then reaches the field layout behind the checksum. Any input
// is read or refused with pm::Error, never a crash, hang, leak or other exception.
// Build and run: see fuzz/CMakeLists.txt.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "io/checkpoint.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::filesystem::path file =
        std::filesystem::temp_directory_path() /
        ("pm-checkpoint-fuzz-" + std::to_string(getpid()) + ".ck");
    if (size == 0) return 0;
    std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
    // magic (8), version (4), total size (8) ... CRC-32 (4): see src/io/checkpoint.cpp.
    if ((data[0] & 1) && bytes.size() >= 24) {
        const uint64_t total = bytes.size();
        std::memcpy(bytes.data() + 12, &total, sizeof total);
        const uint32_t crc = pm::crc32(std::string_view(bytes).substr(0, bytes.size() - 4));
        std::memcpy(bytes.data() + bytes.size() - 4, &crc, sizeof crc);
    }
    std::ofstream(file, std::ios::binary | std::ios::trunc).write(bytes.data(), bytes.size());
    try {
        pm::readCheckpoint(file);
    } catch (const pm::Error&) {
        // Refusing is a correct answer; anything else escapes and fails the run.
    }
    return 0;
}
