#include "io/image_cache.h"

#include "io/pbrt/image_texture.h"

namespace pm {

std::shared_ptr<const MipMap> ImageCache::get(const std::filesystem::path& file,
                                              const ColorEncoding& encoding) {
    std::error_code ec;
    std::filesystem::path key = std::filesystem::weakly_canonical(file, ec);
    if (ec) key = file;
    const float gamma = encoding.kind == ColorEncoding::Kind::Gamma ? encoding.gamma : 0;
    auto [it, added] = images_.try_emplace({key.string(), int(encoding.kind), gamma}, nullptr);
    if (added) {
        try {
            it->second = std::make_shared<const MipMap>(pbrt::readTexelImage(file), encoding);
        } catch (...) {
            images_.erase(it);
            throw;
        }
        ++reads_;
    }
    return it->second;
}

}  // namespace pm
