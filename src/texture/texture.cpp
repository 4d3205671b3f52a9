#include "texture/texture.h"

#include <set>

namespace pm {

int TextureSet::add(FloatTexture texture) {
    floats_.push_back(std::move(texture));
    empty_ = false;
    return static_cast<int>(floats_.size() - 1);
}

int TextureSet::add(RGBTexture texture) {
    rgbs_.push_back(std::move(texture));
    empty_ = false;
    return static_cast<int>(rgbs_.size() - 1);
}

int TextureSet::addImage(std::shared_ptr<const MipMap> image) {
    images_.push_back(std::move(image));
    empty_ = false;
    return static_cast<int>(images_.size() - 1);
}

float TextureSet::evaluateFloat(int i, const TextureContext& ctx) const {
    return std::visit([&](const auto& t) -> float { return t.evaluate(ctx, *this); },
                      floats_[static_cast<size_t>(i)]);
}

RGB TextureSet::evaluateRgb(int i, const TextureContext& ctx) const {
    return std::visit([&](const auto& t) -> RGB { return t.evaluate(ctx, *this); },
                      rgbs_[static_cast<size_t>(i)]);
}

size_t TextureSet::imageBytes() const {
    std::set<const MipMap*> seen;
    auto note = [&](const auto& t) {
        if constexpr (requires { t.image; }) seen.insert(t.image.get());
    };
    for (const FloatTexture& t : floats_) std::visit(note, t);
    for (const RGBTexture& t : rgbs_) std::visit(note, t);
    for (const auto& image : images_) seen.insert(image.get());
    size_t bytes = 0;
    for (const MipMap* m : seen) bytes += m->bytes();
    return bytes;
}

}  // namespace pm
