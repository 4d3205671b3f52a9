// libFuzzer target for the JSON scene parser, through parseScene as loadScene (the CLI's entry)
// calls it. Any input is read or refused with pm::Error, never a crash, hang, leak or other
// exception. OBJ and PLY files it names are looked up in scenes/ (PM_FUZZ_SCENE_DIR), so
// "meshes/bunny.obj" and "meshes/bunny.ply" load. Build and run: see fuzz/CMakeLists.txt.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "io/scene_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::vector<std::string> warnings;
    try {
        pm::parseScene(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json",
                       PM_FUZZ_SCENE_DIR, &warnings);
    } catch (const pm::Error&) {
        // Refusing is a correct answer; anything else escapes and fails the run.
    }
    return 0;
}
