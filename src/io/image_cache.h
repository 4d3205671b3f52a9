// The images a scene's textures read, each file decoded once per encoding and shared by
// every texture (and normal map) that names it, however it is filtered or wrapped.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <tuple>

#include "texture/mipmap.h"

namespace pm {

class ImageCache {
  public:
    /// The MIP map of `file` with its codes decoded by `encoding`: read and built on the
    /// first request, the same one afterwards (the path compared after resolving "." and
    /// ".."). Throws pm::Error naming the file if it cannot be read as an image.
    std::shared_ptr<const MipMap> get(const std::filesystem::path& file,
                                      const ColorEncoding& encoding);
    /// Image files read so far.
    int reads() const { return reads_; }

  private:
    std::map<std::tuple<std::string, int, float>, std::shared_ptr<const MipMap>> images_;
    int reads_ = 0;
};

}  // namespace pm
