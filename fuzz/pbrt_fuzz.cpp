// libFuzzer target for the pbrt reader's front end: tokenizer, parameter lists and the typed
// getters. Any input is read or refused with pm::Error, never a crash, hang, leak or other
// exception. (The whole parser is not fuzzed here: Include would read arbitrary files.)
// Build and run: see fuzz/CMakeLists.txt.
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "io/pbrt/parameters.h"

namespace {

class Source : public pm::pbrt::TokenSource {
  public:
    explicit Source(std::string text) : t_(std::move(text), "fuzz.pbrt") {}
    std::optional<pm::pbrt::Token> next() override {
        if (peeked_) return std::exchange(peeked_, std::nullopt);
        return t_.next();
    }
    const pm::pbrt::Token* peek() override {
        if (!peeked_) peeked_ = t_.next();
        return peeked_ ? &*peeked_ : nullptr;
    }

  private:
    pm::pbrt::Tokenizer t_;
    std::optional<pm::pbrt::Token> peeked_;
};

/// Every getter on every parameter: the wrong type must be an Error, not a crash.
void readAll(const pm::pbrt::ParameterDictionary& d, const std::vector<std::string>& names) {
    using pm::pbrt::SpectrumUse;
    for (const std::string& n : names) {
        auto attempt = [](auto&& f) {
            try {
                f();
            } catch (const pm::Error&) {
            }
        };
        attempt([&] { d.getFloat(n, 0); });
        attempt([&] { d.getInt(n, 0); });
        attempt([&] { d.getBool(n, false); });
        attempt([&] { d.getString(n, ""); });
        attempt([&] { d.getPoint3(n); });
        attempt([&] { d.getFloats(n); });
        attempt([&] { d.getInts(n); });
        attempt([&] { d.getPoint3s(n); });
        attempt([&] { d.getNormals(n); });
        attempt([&] { d.getPoint2s(n); });
        attempt([&] { d.getSpectrum(n, SpectrumUse::Illuminant); });
        attempt([&] { d.getSpectrum(n, SpectrumUse::Reflectance); });
        attempt([&] { d.getTexture(n); });
        attempt([&] { d.getFloatOrSpectrum(n); });
    }
    d.reportUnused("fuzz");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    Source tokens(std::string(reinterpret_cast<const char*>(data), size));
    std::vector<std::string> warnings;
    pm::pbrt::Diagnostics diag(&warnings, false);
    try {
        // Directive words are skipped; each run of declarations after one is parsed.
        while (tokens.peek()) {
            if (tokens.peek()->kind != pm::pbrt::TokenKind::String) {
                tokens.next();
                continue;
            }
            std::vector<pm::pbrt::Parameter> params = pm::pbrt::parseParameters(tokens);
            std::vector<std::string> names;
            for (const auto& p : params) names.push_back(p.name);
            readAll(pm::pbrt::ParameterDictionary(std::move(params), diag), names);
        }
    } catch (const pm::Error&) {
        // Refusing is a correct answer; anything else escapes and fails the run.
    }
    return 0;
}
