// Where each value of a JSON text sits (line:column). nlohmann-json keeps no positions, so this
// small scanner walks the (already validated) text once and indexes every value and member key
// by its JSON pointer (RFC 6901), the same pointers the parser builds from nlohmann's tree.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace pm {

/// A place in a text: 1-based line and column (columns count UTF-8 characters).
struct TextPosition {
    int line = 0;
    int column = 0;
};

/// A member key that appears twice in one object (JSON leaves that undefined; nlohmann keeps
/// the last, so the first would be silently ignored).
struct DuplicateKey {
    std::string key;
    TextPosition first;
    TextPosition second;
};

class JsonLocations {
  public:
    /// Indexes `text`, which must be valid JSON (parse it first) and must outlive this index.
    /// On invalid text the index simply stops early; lookups of missing places return {0, 0}.
    explicit JsonLocations(std::string_view text);

    /// Where the value at `pointer` (e.g. "/shapes/2/radius", "" for the root) starts.
    TextPosition value(const std::string& pointer) const;
    /// Where the key of the object member at `pointer` starts; for array elements and the
    /// root, where the value starts.
    TextPosition key(const std::string& pointer) const;
    /// Line and column of a byte offset into the text (clamped to its end).
    TextPosition position(size_t offset) const;
    /// The first key, in text order, that repeats a key of the same object.
    const std::optional<DuplicateKey>& duplicate() const { return duplicate_; }

  private:
    struct Entry {
        size_t key;
        size_t value;
    };
    void scanValue(const std::string& pointer, size_t keyOffset);
    size_t scanString();  ///< returns the offset of the opening quote; pos_ moves past the end
    void skipWhitespace();

    std::string_view text_;
    size_t pos_ = 0;
    bool ok_ = true;
    std::vector<size_t> lineStarts_;
    std::unordered_map<std::string, Entry> entries_;
    std::optional<DuplicateKey> duplicate_;
};

/// A key escaped as one RFC 6901 pointer token ("~" -> "~0", "/" -> "~1").
std::string jsonPointerToken(std::string_view key);

}  // namespace pm
