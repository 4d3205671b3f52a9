// libFuzzer target for the PLY reader: any input is read or refused with pm::Error, never a
// crash, hang, leak or other exception. Build and run: see fuzz/CMakeLists.txt.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "io/ply_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        pm::readPly(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.ply");
    } catch (const pm::Error&) {
        // Refusing is a correct answer; anything else escapes and fails the run.
    }
    return 0;
}
