// Atomic file output: write beside the target under a temporary name, fsync, rename over it.
// A reader (or a crash) sees either the old file or the complete new one, never a partial file.
#pragma once

#include <filesystem>
#include <functional>
#include <string_view>

namespace pm {

/// Creates a fresh temporary file in target's directory (named target + ".tmp-<pid>-<n>"),
/// calls writer(tmp) to fill it (the writer may truncate or reopen it), fsyncs it and renames it
/// over target. On any failure the temporary is removed, target is left as it was, and a
/// pm::Error naming target and the reason is thrown (a pm::Error from the writer passes through
/// unchanged).
void writeFileAtomically(const std::filesystem::path& target,
                         const std::function<void(const std::filesystem::path& tmp)>& writer);

/// Writes bytes as the whole new content of target, atomically as above.
void writeFileAtomically(const std::filesystem::path& target, std::string_view bytes);

/// Throws a pm::Error naming target unless a file could be created there now: its directory
/// exists, is a directory and is writable, and target is not a directory itself. Called before a
/// long render so that a bad output path fails fast; it leaves no file behind.
void checkWritable(const std::filesystem::path& target);

}  // namespace pm
