#include "io/file_bytes.h"

#include <cerrno>
#include <cstdio>
#include <system_error>

#include "core/error.h"

namespace pm {

std::string readFileBytes(const std::filesystem::path& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f)
        throw Error(FileLoc{path.string()},
                    "cannot open: " + std::generic_category().message(errno));
    std::string bytes;
    char buffer[1 << 16];
    size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) bytes.append(buffer, n);
    const int err = std::ferror(f) ? errno : 0;
    std::fclose(f);
    if (err != 0)
        throw Error(FileLoc{path.string()}, "cannot read: " + std::generic_category().message(err));
    return bytes;
}

}  // namespace pm
