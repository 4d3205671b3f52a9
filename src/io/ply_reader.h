// Stanford PLY meshes (format 1.0: ascii, binary_little_endian, binary_big_endian), read by a
// small reader of our own: vertex positions, optional normals and texture coordinates, and
// polygon faces fan-triangulated. Every other element and property is skipped.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "scene/shape.h"

namespace pm {

/// Reads the PLY file `file`. Throws pm::Error naming the file, the place (header line, data
/// line for ascii, element and index, byte offset for binary) and the problem for any file it
/// cannot read exactly: see docs/scene-format.md ("ply") for what is refused. The mesh has no
/// material (-1); normals are normalised.
TriangleMesh readPly(const std::filesystem::path& file);

/// The same for a PLY file already in memory; `sourceName` names it in messages.
TriangleMesh readPly(std::string_view bytes, const std::string& sourceName);

}  // namespace pm
