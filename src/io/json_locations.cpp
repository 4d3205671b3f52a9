#include "io/json_locations.h"

#include <algorithm>
#include <nlohmann/json.hpp>

namespace pm {

std::string jsonPointerToken(std::string_view key) {
    std::string out;
    for (char c : key) {
        if (c == '~')
            out += "~0";
        else if (c == '/')
            out += "~1";
        else
            out += c;
    }
    return out;
}

JsonLocations::JsonLocations(std::string_view text) : text_(text) {
    lineStarts_.push_back(0);
    for (size_t i = 0; i < text.size(); ++i)
        if (text[i] == '\n') lineStarts_.push_back(i + 1);
    skipWhitespace();
    scanValue("", pos_);
}

void JsonLocations::skipWhitespace() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' ||
                                   text_[pos_] == '\n' || text_[pos_] == '\r'))
        ++pos_;
}

size_t JsonLocations::scanString() {
    size_t start = pos_++;  // opening quote
    while (pos_ < text_.size() && text_[pos_] != '"') pos_ += text_[pos_] == '\\' ? 2 : 1;
    if (pos_ >= text_.size()) ok_ = false;
    ++pos_;  // closing quote
    return start;
}

void JsonLocations::scanValue(const std::string& pointer, size_t keyOffset) {
    if (!ok_ || pos_ >= text_.size()) {
        ok_ = false;
        return;
    }
    entries_[pointer] = {keyOffset, pos_};
    char c = text_[pos_];
    if (c == '{' || c == '[') {
        const char close = c == '{' ? '}' : ']';
        ++pos_;
        skipWhitespace();
        for (size_t index = 0; ok_ && pos_ < text_.size() && text_[pos_] != close; ++index) {
            std::string child = pointer + "/";
            size_t childKey = pos_;
            if (c == '{') {
                if (text_[pos_] != '"') break;
                childKey = scanString();
                std::string_view literal = text_.substr(childKey, pos_ - childKey);
                if (!ok_) break;
                std::string key(literal.substr(1, literal.size() - 2));
                if (key.find('\\') != std::string::npos) {
                    // Keys with escapes are rare: let nlohmann decode them exactly as it did.
                    auto decoded = nlohmann::json::parse(literal, nullptr, false);
                    if (!decoded.is_string()) break;
                    key = decoded.get<std::string>();
                }
                child += jsonPointerToken(key);
                auto seen = entries_.find(child);
                if (seen != entries_.end() && !duplicate_)
                    duplicate_ = DuplicateKey{key, position(seen->second.key), position(childKey)};
                skipWhitespace();
                if (pos_ >= text_.size() || text_[pos_] != ':') break;
                ++pos_;
                skipWhitespace();
            } else {
                child += std::to_string(index);
            }
            scanValue(child, c == '{' ? childKey : pos_);
            skipWhitespace();
            if (pos_ < text_.size() && text_[pos_] == ',') {
                ++pos_;
                skipWhitespace();
            }
        }
        if (pos_ >= text_.size() || text_[pos_] != close) ok_ = false;
        ++pos_;
    } else if (c == '"') {
        scanString();
    } else {
        // Number or literal: runs to the next delimiter.
        const size_t start = pos_;
        while (pos_ < text_.size() &&
               std::string_view(",]} \t\r\n").find(text_[pos_]) == std::string_view::npos)
            ++pos_;
        // A delimiter where a value belongs ("[}"): the enclosing loop would spin on it.
        if (pos_ == start) ok_ = false;
    }
}

TextPosition JsonLocations::position(size_t offset) const {
    offset = std::min(offset, text_.size());
    auto next = std::upper_bound(lineStarts_.begin(), lineStarts_.end(), offset);
    size_t lineStart = *(next - 1);
    int column = 1;
    for (size_t i = lineStart; i < offset; ++i)
        if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) ++column;  // skip UTF-8 tails
    return {static_cast<int>(next - lineStarts_.begin()), column};
}

TextPosition JsonLocations::value(const std::string& pointer) const {
    auto it = entries_.find(pointer);
    return it == entries_.end() ? TextPosition{} : position(it->second.value);
}

TextPosition JsonLocations::key(const std::string& pointer) const {
    auto it = entries_.find(pointer);
    return it == entries_.end() ? TextPosition{} : position(it->second.key);
}

}  // namespace pm
