// A whole file's bytes, for the readers that parse from memory.
#pragma once

#include <filesystem>
#include <string>

namespace pm {

/// The bytes of `path`. Throws pm::Error naming the file: "cannot open: <reason>" or
/// "cannot read: <reason>".
std::string readFileBytes(const std::filesystem::path& path);

}  // namespace pm
