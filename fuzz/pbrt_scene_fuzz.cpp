// libFuzzer target for the whole pbrt parser, through parsePbrtScene as loadPbrtScene (the
// CLI's entry) calls it: directives, graphics state, shapes, materials, lights. Include,
// Import and plymesh paths resolve in tests/data/pbrt (PM_FUZZ_PBRT_DIR), whose parts/ the
// seeds include. Any input is read or refused with pm::Error, never a crash, hang, leak or
// other exception. Build and run: see fuzz/CMakeLists.txt.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "io/pbrt/pbrt_scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::vector<std::string> warnings;
    try {
        pm::parsePbrtScene(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.pbrt",
                           PM_FUZZ_PBRT_DIR, &warnings);
    } catch (const pm::Error&) {
        // Refusing is a correct answer; anything else escapes and fails the run.
    }
    return 0;
}
