// Typed, located access to the values of a JSON scene file (after pbrt's ParameterDictionary):
// every read knows where its value came from, a wrong type or range throws pm::Error at the
// value's line:column, and keys that are never read are reported as unknown.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/rgb.h"
#include "core/vec3.h"
#include "io/json_locations.h"

namespace pm {

/// The document-wide part: file name, position index and the warning sink.
class JsonContext {
  public:
    JsonContext(std::string file, const JsonLocations& locations,
                std::vector<std::string>* warnings)
        : file_(std::move(file)), locations_(locations), warnings_(warnings) {}

    const std::string& file() const { return file_; }
    /// The place of the value at `pointer`, or of its key if `atKey`.
    FileLoc loc(const std::string& pointer, bool atKey = false) const;
    void warn(const FileLoc& loc, const std::string& message) const;

  private:
    std::string file_;
    const JsonLocations& locations_;
    std::vector<std::string>* warnings_;
};

/// One JSON value with its pointer and a human-readable path for messages ("shapes[2].radius").
struct JsonValue {
    const JsonContext& ctx;
    const nlohmann::ordered_json& node;
    std::string pointer;
    std::string path;

    [[noreturn]] void fail(const std::string& problem) const;
    /// "expected <what>, got <a string>" at this value.
    [[noreturn]] void expected(const std::string& what) const;

    /// A finite number that fits a float.
    float number() const;
    /// A number within ±kMaxCoordinate (scene/coordinate_limit.h): a coordinate, an offset or
    /// a length in the scene, which rays start from or reach.
    float coordinate() const;
    /// An integer in [lo, hi] (written as an integer or an integral float such as 2e5).
    int64_t integer(int64_t lo, int64_t hi) const;
    bool boolean() const;
    std::string string() const;
    /// An array of exactly n values (n < 0: any length); throws otherwise.
    size_t arraySize(int n) const;
    JsonValue operator[](size_t index) const;
    Vec3 vec3() const;
    /// Three coordinate()s: a position or an offset in the scene.
    Vec3 point() const;
    /// Three numbers, each >= 0 (power, radiance, irradiance).
    RGB nonNegativeRgb() const;
};

/// A JSON object read field by field.
class JsonObject {
  public:
    /// Throws unless `value` is an object. `title` names it in messages about the whole object
    /// ("shapes[1] (sphere)"); fields are named path.key.
    JsonObject(const JsonValue& value, std::string title);
    JsonObject(const JsonValue& value) : JsonObject(value, value.path) {}

    const std::string& title() const { return title_; }
    void setTitle(std::string title) { title_ = std::move(title); }
    const JsonValue& self() const { return value_; }
    FileLoc loc() const { return value_.ctx.loc(value_.pointer); }
    [[noreturn]] void fail(const std::string& problem) const;

    bool has(const std::string& key) const { return value_.node.contains(key); }
    /// The field; throws "<title>: missing '<key>'" if absent. Marks the key as known.
    JsonValue operator[](const std::string& key) const;
    /// Every key of the object in order, each marked as known (for name -> value maps).
    std::vector<std::string> keys() const;

    float number(const std::string& key, float fallback) const;
    int64_t integer(const std::string& key, int64_t fallback, int64_t lo, int64_t hi) const;
    bool boolean(const std::string& key, bool fallback) const;

    /// Warns "file:line:col: unknown key 'k' in <title> (ignored)" for every key never read.
    void warnUnknownKeys() const;

  private:
    JsonValue value_;
    std::string title_;
    mutable std::set<std::string> used_;
};

}  // namespace pm
