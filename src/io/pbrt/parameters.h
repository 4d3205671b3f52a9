// pbrt parameter lists ("float fov" 45  "rgb L" [1 1 1] ...) and the typed dictionary a
// directive reads them from. Each parameter keeps its place for messages; whatever a
// directive does not read is reported as ignored.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/rgb.h"
#include "core/vec3.h"
#include "io/pbrt/diagnostics.h"
#include "io/pbrt/tokenizer.h"

namespace pm::pbrt {

struct Parameter {
    std::string type;  ///< as written, aliases resolved: "point3" for "point", "rgb" for "color"
    std::string name;
    FileLoc loc;
    std::vector<double> numbers;       ///< integer, float, point*, vector*, normal, rgb, blackbody,
                                       ///< spectrum given as (wavelength, value) pairs
    std::vector<std::string> strings;  ///< string, texture, spectrum given by name or file
    std::vector<bool> bools;
    mutable bool used = false;
};

/// Reads tokens (from `next`) after a directive while they are parameter declarations
/// (strings of the form "type name"). `peek` returns the next token without consuming it.
/// Throws pm::Error at the place of a malformed declaration, an unknown type, a value of the
/// wrong kind or a count that does not fit the type.
class TokenSource {
  public:
    virtual ~TokenSource() = default;
    virtual std::optional<Token> next() = 0;
    virtual const Token* peek() = 0;
};
std::vector<Parameter> parseParameters(TokenSource& tokens);

/// How a colour parameter is used: an emitter's blackbody has luminance 1 (pbrt divides a
/// light's spectrum by its luminance), a reflectance's has its largest channel 1 (pbrt's
/// blackbody peaks at 1) and must lie in [0, 1]; unbounded values (eta, k) are only finite.
enum class SpectrumUse { Illuminant, Reflectance, Unbounded };

class ParameterDictionary {
  public:
    ParameterDictionary(std::vector<Parameter> params, const Diagnostics& diag)
        : params_(std::move(params)), diag_(diag) {}

    const Parameter* find(const std::string& name) const;
    bool has(const std::string& name) const { return find(name) != nullptr; }

    float getFloat(const std::string& name, float def) const;
    int getInt(const std::string& name, int def) const;
    bool getBool(const std::string& name, bool def) const;
    std::string getString(const std::string& name, const std::string& def) const;
    std::optional<Vec3> getPoint3(const std::string& name) const;
    std::vector<float> getFloats(const std::string& name) const;
    std::vector<int> getInts(const std::string& name) const;
    std::vector<Vec3> getPoint3s(const std::string& name) const;
    std::vector<Vec3> getNormals(const std::string& name) const;
    std::vector<std::array<float, 2>> getPoint2s(const std::string& name) const;
    /// rgb, blackbody or spectrum (a constant, (λ, value) pairs, or a name: pbrt-v4's metals'
    /// η and k by their RGB mapping (spectrum.h), other names and varying pairs approximated
    /// by a grey with a warning). nullopt if absent or given as a texture.
    std::optional<RGB> getSpectrum(const std::string& name, SpectrumUse use) const;
    /// The texture's name when the parameter is a "texture".
    std::optional<std::string> getTexture(const std::string& name) const;
    /// A float parameter or a spectrum whose channels are then averaged (eta may be either).
    std::optional<float> getFloatOrSpectrum(const std::string& name) const;

    /// Marks a parameter read without reading it (read but deliberately unused, e.g. uv).
    void markUsed(const std::string& name) const;
    /// After one message about the whole directive.
    void markAllUsed() const {
        for (const Parameter& p : params_) p.used = true;
    }
    /// One "ignored" diagnostic per parameter nobody read, naming `what` ("Shape \"sphere\"").
    void reportUnused(const std::string& what) const;

    const Diagnostics& diagnostics() const { return diag_; }

  private:
    /// The parameter if present, checked to be of one of `types` (error otherwise).
    const Parameter* typed(const std::string& name, std::initializer_list<const char*> types) const;
    std::vector<Parameter> params_;
    const Diagnostics& diag_;
};

}  // namespace pm::pbrt
