#include "io/pbrt/parameters.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "io/pbrt/spectrum.h"

namespace pm::pbrt {
namespace {

/// Canonical type names and the aliases pbrt-v3 and v4 accept.
std::optional<std::string> canonicalType(const std::string& t) {
    static const std::pair<const char*, const char*> kTypes[] = {
        {"integer", "integer"},   {"float", "float"},
        {"point2", "point2"},     {"vector2", "vector2"},
        {"point3", "point3"},     {"point", "point3"},
        {"vector3", "vector3"},   {"vector", "vector3"},
        {"normal", "normal"},     {"normal3", "normal"},
        {"rgb", "rgb"},           {"color", "rgb"},
        {"spectrum", "spectrum"}, {"blackbody", "blackbody"},
        {"bool", "bool"},         {"string", "string"},
        {"texture", "texture"}};
    for (const auto& [name, canonical] : kTypes)
        if (t == name) return canonical;
    return std::nullopt;
}

/// Values per element: 3 for "point3", 2 for "point2", 1 otherwise.
size_t arity(const std::string& type) {
    if (type == "point2" || type == "vector2") return 2;
    if (type == "point3" || type == "vector3" || type == "normal" || type == "rgb") return 3;
    return 1;
}

double parseNumber(const Token& t, const Parameter& p) {
    const std::string what = "'" + p.name + "' is " + (p.type == "integer" ? "an " : "a ") + p.type;
    if (t.kind != TokenKind::Word)
        throw Error(t.loc, what + ": expected a number, got \"" + t.text + "\"");
    const char* begin = t.text.c_str();
    char* end = nullptr;
    double v = std::strtod(begin, &end);
    if (end == begin || *end != '\0')
        throw Error(t.loc, what + ": expected a number, got '" + t.text + "'");
    if (!std::isfinite(v) || std::abs(v) > 3.4e38)
        throw Error(t.loc, "'" + t.text + "' does not fit a 32-bit float");
    return v;
}

std::string plural(size_t n, const char* what) {
    return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

}  // namespace

std::vector<Parameter> parseParameters(TokenSource& tokens) {
    std::vector<Parameter> out;
    while (const Token* head = tokens.peek()) {
        if (head->kind != TokenKind::String) break;
        Token decl = *tokens.next();
        std::istringstream words(decl.text);
        std::string type, name, extra;
        words >> type >> name;
        if (name.empty() || (words >> extra))
            throw Error(decl.loc, "expected a parameter declaration \"type name\", got \"" +
                                      decl.text + "\"");
        std::optional<std::string> canonical = canonicalType(type);
        if (!canonical) throw Error(decl.loc, "unknown parameter type '" + type + "'");
        Parameter p{*canonical, name, decl.loc, {}, {}, {}};
        for (const Parameter& q : out)
            if (q.name == name) throw Error(decl.loc, "parameter '" + name + "' given twice");

        std::vector<Token> values;
        std::optional<Token> first = tokens.next();
        if (!first) throw Error(decl.loc, "parameter '" + name + "' has no value");
        if (first->kind == TokenKind::LBracket) {
            while (true) {
                std::optional<Token> t = tokens.next();
                if (!t) throw Error(first->loc, "unterminated '[' (no matching ']')");
                if (t->kind == TokenKind::RBracket) break;
                if (t->kind == TokenKind::LBracket) throw Error(t->loc, "'[' inside a value list");
                values.push_back(std::move(*t));
            }
        } else if (first->kind == TokenKind::RBracket) {
            throw Error(first->loc, "unexpected ']'");
        } else {
            values.push_back(std::move(*first));
        }
        if (values.empty()) throw Error(decl.loc, "parameter '" + name + "' has no value");

        const std::string& t = p.type;
        if (t == "string" || t == "texture") {
            for (const Token& v : values) {
                if (v.kind != TokenKind::String)
                    throw Error(v.loc, "'" + name + "' is a " + t +
                                           ": expected a quoted string, got '" + v.text + "'");
                p.strings.push_back(v.text);
            }
        } else if (t == "bool") {
            for (const Token& v : values) {
                if (v.text == "true") {
                    p.bools.push_back(true);
                } else if (v.text == "false") {
                    p.bools.push_back(false);
                } else {
                    throw Error(v.loc, "'" + name + "' is a bool: expected true or false, got '" +
                                           v.text + "'");
                }
            }
        } else if (t == "spectrum" && values[0].kind == TokenKind::String) {
            if (values.size() != 1) throw Error(values[1].loc, "a named spectrum takes one name");
            p.strings.push_back(values[0].text);
        } else {
            for (const Token& v : values) {
                double x = parseNumber(v, p);
                if (t == "integer" && x != std::floor(x))
                    throw Error(v.loc, "'" + name + "' is an integer, got '" + v.text + "'");
                if (t == "integer" && std::abs(x) > 2147483647.0)
                    throw Error(v.loc, "'" + v.text + "' does not fit a 32-bit integer");
                p.numbers.push_back(x);
            }
            size_t k = arity(t);
            if (p.numbers.size() % k != 0)
                throw Error(decl.loc, "'" + name + "' is a " + t + ": expected a multiple of " +
                                          std::to_string(k) + " numbers, got " +
                                          std::to_string(p.numbers.size()));
            if (t == "spectrum" && p.numbers.size() != 1 && p.numbers.size() % 2 != 0)
                throw Error(decl.loc, "a spectrum is one value or (wavelength, value) pairs, got " +
                                          plural(p.numbers.size(), "number"));
            if (t == "blackbody" && p.numbers.size() > 2)
                throw Error(decl.loc, "a blackbody takes a temperature (and, in pbrt-v3, a scale)");
        }
        out.push_back(std::move(p));
    }
    return out;
}

const Parameter* ParameterDictionary::find(const std::string& name) const {
    for (const Parameter& p : params_)
        if (p.name == name) return &p;
    return nullptr;
}

const Parameter* ParameterDictionary::typed(const std::string& name,
                                            std::initializer_list<const char*> types) const {
    const Parameter* p = find(name);
    if (!p) return nullptr;
    std::string expected;
    for (const char* t : types) {
        if (p->type == t) {
            p->used = true;
            return p;
        }
        expected += (expected.empty() ? "" : " or ") + std::string(t);
    }
    throw Error(p->loc, "parameter '" + name + "' must be " + expected + ", not " + p->type);
}

namespace {
/// The one value of a single-valued parameter.
void expectOne(const Parameter& p, size_t n) {
    if (n != 1)
        throw Error(p.loc, "parameter '" + p.name + "' takes one value, got " + std::to_string(n));
}
}  // namespace

float ParameterDictionary::getFloat(const std::string& name, float def) const {
    const Parameter* p = typed(name, {"float"});
    if (!p) return def;
    expectOne(*p, p->numbers.size());
    return float(p->numbers[0]);
}

int ParameterDictionary::getInt(const std::string& name, int def) const {
    const Parameter* p = typed(name, {"integer"});
    if (!p) return def;
    expectOne(*p, p->numbers.size());
    return int(p->numbers[0]);
}

bool ParameterDictionary::getBool(const std::string& name, bool def) const {
    const Parameter* p = typed(name, {"bool"});
    if (!p) return def;
    expectOne(*p, p->bools.size());
    return p->bools[0];
}

std::string ParameterDictionary::getString(const std::string& name, const std::string& def) const {
    const Parameter* p = typed(name, {"string"});
    if (!p) return def;
    expectOne(*p, p->strings.size());
    return p->strings[0];
}

std::optional<Vec3> ParameterDictionary::getPoint3(const std::string& name) const {
    const Parameter* p = typed(name, {"point3", "vector3", "normal"});
    if (!p) return std::nullopt;
    expectOne(*p, p->numbers.size() / 3);
    return Vec3(float(p->numbers[0]), float(p->numbers[1]), float(p->numbers[2]));
}

std::vector<float> ParameterDictionary::getFloats(const std::string& name) const {
    const Parameter* p = typed(name, {"float"});
    if (!p) return {};
    return std::vector<float>(p->numbers.begin(), p->numbers.end());
}

std::vector<int> ParameterDictionary::getInts(const std::string& name) const {
    const Parameter* p = typed(name, {"integer"});
    if (!p) return {};
    std::vector<int> out;
    for (double x : p->numbers) out.push_back(int(x));
    return out;
}

std::vector<Vec3> ParameterDictionary::getPoint3s(const std::string& name) const {
    const Parameter* p = typed(name, {"point3"});
    std::vector<Vec3> out;
    if (!p) return out;
    for (size_t i = 0; i + 2 < p->numbers.size(); i += 3)
        out.emplace_back(float(p->numbers[i]), float(p->numbers[i + 1]), float(p->numbers[i + 2]));
    return out;
}

std::vector<Vec3> ParameterDictionary::getNormals(const std::string& name) const {
    const Parameter* p = typed(name, {"normal"});
    std::vector<Vec3> out;
    if (!p) return out;
    for (size_t i = 0; i + 2 < p->numbers.size(); i += 3)
        out.emplace_back(float(p->numbers[i]), float(p->numbers[i + 1]), float(p->numbers[i + 2]));
    return out;
}

std::vector<std::array<float, 2>> ParameterDictionary::getPoint2s(const std::string& name) const {
    const Parameter* p = typed(name, {"point2"});
    std::vector<std::array<float, 2>> out;
    if (!p) return out;
    for (size_t i = 0; i + 1 < p->numbers.size(); i += 2)
        out.push_back({float(p->numbers[i]), float(p->numbers[i + 1])});
    return out;
}

std::optional<RGB> ParameterDictionary::getSpectrum(const std::string& name,
                                                    SpectrumUse use) const {
    const Parameter* p = find(name);
    if (!p || p->type == "texture") return std::nullopt;
    typed(name, {"rgb", "spectrum", "blackbody"});
    RGB c;
    if (p->type == "rgb") {
        expectOne(*p, p->numbers.size() / 3);
        c = RGB(float(p->numbers[0]), float(p->numbers[1]), float(p->numbers[2]));
    } else if (p->type == "blackbody") {
        double kelvin = p->numbers[0];
        if (!(kelvin > 0)) throw Error(p->loc, "a blackbody's temperature must be > 0 K");
        c = blackbodyRgb(kelvin);
        if (use == SpectrumUse::Reflectance) c = c / c.maxComponent();
        if (p->numbers.size() == 2) c = c * float(p->numbers[1]);  // pbrt-v3's scale
    } else if (std::optional<RGB> metal =
                   p->strings.empty() ? std::nullopt : namedSpectrumRgb(p->strings[0])) {
        c = *metal;  // a metal's η or k: its RGB mapping (io/pbrt/spectrum.h)
    } else if (!p->strings.empty()) {
        diag_.approximated(p->loc, "named or file spectrum \"" + p->strings[0] + "\" for '" + name +
                                       "' is not known: approximated by a grey of 0.5");
        c = RGB(0.5f);
    } else if (p->numbers.size() == 1) {
        c = RGB(float(p->numbers[0]));
    } else {
        // (λ, value) pairs: a constant if all values agree, else their mean over the visible
        // wavelengths as a grey.
        double sum = 0, lo = 1e300, hi = -1e300;
        size_t n = 0;
        for (size_t i = 0; i + 1 < p->numbers.size(); i += 2) {
            double v = p->numbers[i + 1];
            lo = std::min(lo, v);
            hi = std::max(hi, v);
            if (p->numbers[i] >= 380 && p->numbers[i] <= 720) {
                sum += v;
                ++n;
            }
        }
        if (n == 0) {
            sum = 0;
            for (size_t i = 0; i + 1 < p->numbers.size(); i += 2) sum += p->numbers[i + 1];
            n = p->numbers.size() / 2;
        }
        if (hi > lo)
            diag_.approximated(
                p->loc, "spectrum '" + name + "' varies with wavelength: approximated by its mean");
        c = RGB(float(sum / double(n)));
    }
    if (!c.isFinite()) throw Error(p->loc, "'" + name + "' is not finite");
    if (use == SpectrumUse::Reflectance) {
        for (int i = 0; i < 3; ++i)
            if (c[i] < 0 || c[i] > 1)
                throw Error(p->loc, "reflectance '" + name + "' must be in [0, 1], got " +
                                        std::to_string(c[i]));
    } else if (c.r < 0 || c.g < 0 || c.b < 0) {
        throw Error(p->loc, "'" + name + "' must not be negative");
    }
    return c;
}

std::optional<std::string> ParameterDictionary::getTexture(const std::string& name) const {
    const Parameter* p = find(name);
    if (!p || p->type != "texture") return std::nullopt;
    p->used = true;
    expectOne(*p, p->strings.size());
    return p->strings[0];
}

std::optional<float> ParameterDictionary::getFloatOrSpectrum(const std::string& name) const {
    const Parameter* p = find(name);
    if (!p) return std::nullopt;
    if (p->type == "float") return getFloat(name, 0);
    std::optional<RGB> c = getSpectrum(name, SpectrumUse::Unbounded);
    if (c && !(c->r == c->g && c->g == c->b))
        diag_.approximated(p->loc, "'" + name + "' varies with wavelength: its mean is used");
    return c ? std::optional<float>(c->average()) : std::nullopt;
}

void ParameterDictionary::markUsed(const std::string& name) const {
    if (const Parameter* p = find(name)) p->used = true;
}

void ParameterDictionary::reportUnused(const std::string& what) const {
    for (const Parameter& p : params_)
        if (!p.used)
            diag_.ignored(p.loc, what + ": parameter \"" + p.type + " " + p.name + "\" is ignored");
}

}  // namespace pm::pbrt
