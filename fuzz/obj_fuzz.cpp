// libFuzzer target for the OBJ/MTL loader (loadObj, as the JSON scene's "obj" shape calls it).
// loadObj reads files, so each input is written to a directory of this process in /tmp: the
// bytes before the first NUL become fuzz.obj, the bytes after it fuzz.mtl (an input saying
// "mtllib fuzz.mtl" loads it). Any input is read or refused with pm::Error, never a crash,
// hang, leak or other exception. Build and run: see fuzz/CMakeLists.txt.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "io/obj_loader.h"

namespace {

void writeFile(const std::filesystem::path& path, std::string_view bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), bytes.size());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::filesystem::path dir = [] {
        auto d =
            std::filesystem::temp_directory_path() / ("pm-obj-fuzz-" + std::to_string(getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    const std::string_view input(reinterpret_cast<const char*>(data), size);
    const size_t nul = input.find('\0');
    writeFile(dir / "fuzz.obj", input.substr(0, nul));
    writeFile(dir / "fuzz.mtl", nul == std::string_view::npos ? "" : input.substr(nul + 1));
    std::vector<std::string> warnings;
    try {
        pm::loadObj(dir / "fuzz.obj", &warnings);
    } catch (const pm::Error&) {
        // Refusing is a correct answer; anything else escapes and fails the run.
    }
    return 0;
}
