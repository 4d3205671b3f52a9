// Image files chosen by extension: .png (display-referred), .exr and .pfm (linear float RGB).
// Every write is atomic (io/atomic_file.h); formats are described in docs/output-formats.md.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/image.h"

namespace pm {

/// The extensions writeImage accepts, lower case with the dot: {".png", ".exr", ".pfm"}.
const std::vector<std::string>& supportedImageExtensions();

/// Writes image to path, the format chosen by the extension (case-insensitive):
/// .png: each value times 2^exposure, clamped to [0, 1], sRGB transfer curve, 8-bit RGB;
/// .exr: OpenEXR, 32-bit float channels R, G, B, linear, exposure ignored;
/// .pfm: "PF", little-endian 32-bit floats, rows bottom to top, linear, exposure ignored.
/// Throws pm::Error naming path for an unknown extension or any failure to write; on failure
/// an existing file at path is left untouched and no temporary file remains.
void writeImage(const std::filesystem::path& path, const Image& image, float exposure = 0);

/// Reads a .pfm ("PF" or "Pf", either byte order), .exr or .png (sRGB, as writeImage writes
/// it) file into linear RGB, top row first. A one-channel image (PFM "Pf", EXR with only Y, a
/// grey PNG) is copied to all three channels. Throws pm::Error naming path for an unknown
/// extension, a missing, truncated or malformed file.
Image readImage(const std::filesystem::path& path);

/// Throws pm::Error unless writeImage(path, ...) could succeed now: the extension is supported
/// and the directory exists and is writable (checkWritable). Leaves no file behind.
void checkImageWritable(const std::filesystem::path& path);

/// 8-bit sRGB code of a linear value already scaled by exposure: clamp to [0, 1] (NaN -> 0),
/// IEC 61966-2-1 transfer curve, round to nearest.
unsigned char linearToSrgb8(float v);

}  // namespace pm
