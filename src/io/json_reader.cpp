#include "io/json_reader.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "scene/coordinate_limit.h"

namespace pm {
namespace {

/// "a string", "an array", ... for "expected X, got Y" messages.
std::string describe(const nlohmann::ordered_json& v) {
    switch (v.type()) {
        case nlohmann::ordered_json::value_t::object:
            return "an object";
        case nlohmann::ordered_json::value_t::array:
            return "an array";
        case nlohmann::ordered_json::value_t::string:
            return "a string";
        case nlohmann::ordered_json::value_t::boolean:
            return "a boolean";
        case nlohmann::ordered_json::value_t::null:
            return "null";
        default:
            return v.is_number() ? "the number " + v.dump() : "a binary value";
    }
}

}  // namespace

FileLoc JsonContext::loc(const std::string& pointer, bool atKey) const {
    TextPosition p = atKey ? locations_.key(pointer) : locations_.value(pointer);
    return {file_, p.line, p.column};
}

void JsonContext::warn(const FileLoc& loc, const std::string& message) const {
    if (!warnings_) return;
    std::string where = loc.str();
    warnings_->push_back(where.empty() ? message : where + ": " + message);
}

void JsonValue::fail(const std::string& problem) const {
    throw Error(ctx.loc(pointer), (path.empty() ? "the scene" : path) + ": " + problem);
}

void JsonValue::expected(const std::string& what) const {
    std::string got = node.is_number() ? "a number" : describe(node);
    fail("expected " + what + ", got " + got);
}

float JsonValue::number() const {
    if (!node.is_number()) expected("a number");
    double v = node.get<double>();
    // The parser already rejects literals beyond double range; floats end at ~3.4e38.
    if (!std::isfinite(v) || std::abs(v) > std::numeric_limits<float>::max())
        fail("number " + node.dump() + " is out of range");
    return static_cast<float>(v);
}

float JsonValue::coordinate() const {
    const float v = number();
    if (!withinCoordinateLimit(v)) fail(beyondCoordinateLimit(node.dump()));
    return v;
}

int64_t JsonValue::integer(int64_t lo, int64_t hi) const {
    if (!node.is_number()) expected("an integer");
    if (node.is_number_unsigned() || node.is_number_integer()) {
        bool tooBig = node.is_number_unsigned() && node.get<uint64_t>() > static_cast<uint64_t>(hi);
        int64_t v = tooBig ? hi : node.get<int64_t>();
        if (!tooBig && v >= lo && v <= hi) return v;
    } else {
        double v = node.get<double>();
        if (v != std::floor(v)) fail("expected an integer, got " + node.dump());
        if (v >= static_cast<double>(lo) && v <= static_cast<double>(hi))
            return static_cast<int64_t>(v);
    }
    fail("must be an integer from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " +
         node.dump());
}

bool JsonValue::boolean() const {
    if (!node.is_boolean()) expected("true or false");
    return node.get<bool>();
}

std::string JsonValue::string() const {
    if (!node.is_string()) expected("a string");
    return node.get<std::string>();
}

size_t JsonValue::arraySize(int n) const {
    if (!node.is_array())
        expected(n < 0 ? std::string("an array") : "an array of " + std::to_string(n) + " numbers");
    if (n >= 0 && node.size() != static_cast<size_t>(n))
        fail("expected " + std::to_string(n) + " values, got " + std::to_string(node.size()));
    return node.size();
}

JsonValue JsonValue::operator[](size_t index) const {
    return {ctx, node[index], pointer + "/" + std::to_string(index),
            path + "[" + std::to_string(index) + "]"};
}

Vec3 JsonValue::vec3() const {
    arraySize(3);
    return {(*this)[0].number(), (*this)[1].number(), (*this)[2].number()};
}

Vec3 JsonValue::point() const {
    arraySize(3);
    return {(*this)[0].coordinate(), (*this)[1].coordinate(), (*this)[2].coordinate()};
}

RGB JsonValue::nonNegativeRgb() const {
    Vec3 v = vec3();
    for (int c = 0; c < 3; ++c)
        if (v[c] < 0) (*this)[c].fail("must be >= 0, got " + (*this)[c].node.dump());
    return {v.x, v.y, v.z};
}

JsonObject::JsonObject(const JsonValue& value, std::string title)
    : value_(value), title_(std::move(title)) {
    if (!value.node.is_object()) value.expected("an object");
}

void JsonObject::fail(const std::string& problem) const {
    throw Error(loc(), title_ + ": " + problem);
}

namespace {

/// Levenshtein distance, to spot a misspelled key.
size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diagonal = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            size_t above = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
            diagonal = above;
        }
    }
    return row[b.size()];
}

}  // namespace

JsonValue JsonObject::operator[](const std::string& key) const {
    if (!has(key)) {
        // A key the object has but nobody reads, close to the one wanted, is likely its typo.
        for (const auto& item : value_.node.items()) {
            if (used_.count(item.key()) || editDistance(item.key(), key) > 2) continue;
            FileLoc at = value_.ctx.loc(value_.pointer + "/" + jsonPointerToken(item.key()), true);
            fail("missing '" + key + "' (is '" + item.key() + "' at " + std::to_string(at.line) +
                 ":" + std::to_string(at.column) + " a misspelling of it?)");
        }
        fail("missing '" + key + "'");
    }
    used_.insert(key);
    return {value_.ctx, value_.node[key], value_.pointer + "/" + jsonPointerToken(key),
            value_.path.empty() ? key : value_.path + "." + key};
}

std::vector<std::string> JsonObject::keys() const {
    std::vector<std::string> out;
    for (const auto& item : value_.node.items()) out.push_back(item.key());
    used_.insert(out.begin(), out.end());
    return out;
}

float JsonObject::number(const std::string& key, float fallback) const {
    return has(key) ? (*this)[key].number() : fallback;
}

int64_t JsonObject::integer(const std::string& key, int64_t fallback, int64_t lo,
                            int64_t hi) const {
    return has(key) ? (*this)[key].integer(lo, hi) : fallback;
}

bool JsonObject::boolean(const std::string& key, bool fallback) const {
    return has(key) ? (*this)[key].boolean() : fallback;
}

void JsonObject::warnUnknownKeys() const {
    for (const auto& item : value_.node.items()) {
        if (used_.count(item.key())) continue;
        value_.ctx.warn(value_.ctx.loc(value_.pointer + "/" + jsonPointerToken(item.key()), true),
                        "unknown key '" + item.key() + "' in " + title_ + " (ignored)");
    }
}

}  // namespace pm
