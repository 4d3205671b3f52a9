#include "io/ply_reader.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "io/words.h"
#include "scene/coordinate_limit.h"

namespace pm {
namespace {

// ---- Types and header ----------------------------------------------------------------------

enum class Type : uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

struct TypeInfo {
    std::string_view name, alias;
    int size;
    bool integer;
    double lo, hi;  ///< the range of an integer type
};

constexpr TypeInfo kTypes[] = {
    {"char", "int8", 1, true, -128.0, 127.0},
    {"uchar", "uint8", 1, true, 0.0, 255.0},
    {"short", "int16", 2, true, -32768.0, 32767.0},
    {"ushort", "uint16", 2, true, 0.0, 65535.0},
    {"int", "int32", 4, true, -2147483648.0, 2147483647.0},
    {"uint", "uint32", 4, true, 0.0, 4294967295.0},
    {"float", "float32", 4, false, 0.0, 0.0},
    {"double", "float64", 8, false, 0.0, 0.0},
};

const TypeInfo& info(Type t) { return kTypes[static_cast<int>(t)]; }

std::optional<Type> typeNamed(std::string_view name) {
    for (size_t i = 0; i < std::size(kTypes); ++i)
        if (kTypes[i].name == name || kTypes[i].alias == name) return static_cast<Type>(i);
    return std::nullopt;
}

struct Property {
    std::string name;
    Type type;                  ///< the item type of a list
    std::optional<Type> count;  ///< the count type of a list; empty for a scalar
};

struct Element {
    std::string name;
    uint64_t count = 0;
    std::vector<Property> properties;
    int line = 0;  ///< the header line declaring it
};

enum class Format { Ascii, BinaryLittle, BinaryBig };

struct Header {
    Format format = Format::Ascii;
    std::vector<Element> elements;
    size_t dataStart = 0;  ///< byte offset just after the end_header line
    int dataLine = 0;      ///< the line number of dataStart
    int endLine = 0;       ///< the end_header line
};

/// A piece of the input fit for a message: at most 24 characters, unprintable ones as '?'.
std::string shown(std::string_view s) {
    std::string out(s.substr(0, 24));
    for (char& c : out)
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    return "'" + out + (s.size() > 24 ? "...'" : "'");
}

std::string knownTypes() {
    std::string out;
    for (const TypeInfo& t : kTypes)
        out += (out.empty() ? "" : ", ") + std::string(t.name) + "/" + std::string(t.alias);
    return out;
}

Header parseHeader(std::string_view bytes, const std::string& file) {
    // The magic is checked on the raw bytes so that a large non-PLY file is not scanned for
    // a line break.
    if (bytes.substr(0, 2) == "\x1f\x8b")
        throw Error(FileLoc{file, 1},
                    "bad magic: a gzip-compressed file (not read: decompress it with gunzip)");
    if (!(bytes.substr(0, 4) == "ply\n" || bytes.substr(0, 5) == "ply\r\n"))
        throw Error(FileLoc{file, 1}, "bad magic: not a PLY file (the first line is not 'ply')");
    Header h;
    bool haveFormat = false;
    size_t pos = bytes.find('\n') + 1;
    for (int line = 2;; ++line) {
        const size_t end = bytes.find('\n', pos);
        if (end == std::string_view::npos)
            throw Error(FileLoc{file, line}, "truncated header: the file ends before 'end_header'");
        std::string_view text = bytes.substr(pos, end - pos);
        pos = end + 1;
        const std::vector<std::string_view> w = words(text);
        if (w.empty()) continue;
        const FileLoc loc{file, line};
        const std::string_view key = w[0];
        if (key == "comment" || key == "obj_info") continue;
        if (key == "format") {
            if (haveFormat) throw Error(loc, "a second 'format' line");
            if (w.size() != 3)
                throw Error(loc,
                            "expected 'format <ascii|binary_little_endian|binary_big_endian> "
                            "1.0'");
            if (w[1] == "ascii")
                h.format = Format::Ascii;
            else if (w[1] == "binary_little_endian")
                h.format = Format::BinaryLittle;
            else if (w[1] == "binary_big_endian")
                h.format = Format::BinaryBig;
            else
                throw Error(loc, "unknown format " + shown(w[1]) +
                                     " (known: ascii, binary_little_endian, binary_big_endian)");
            if (w[2] != "1.0" && w[2] != "1")
                throw Error(loc, "unsupported PLY version " + shown(w[2]) + " (only 1.0 is read)");
            haveFormat = true;
        } else if (key == "element") {
            if (!haveFormat) throw Error(loc, "'element' before the 'format' line");
            if (w.size() != 3) throw Error(loc, "expected 'element <name> <count>'");
            Element e;
            e.name = std::string(w[1]);
            e.line = line;
            auto [p, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
            if (ec != std::errc{} || p != w[2].data() + w[2].size())
                throw Error(loc, "element count " + shown(w[2]) + " is not a non-negative integer");
            for (const Element& other : h.elements)
                if (other.name == e.name)
                    throw Error(loc, "element '" + e.name + "' declared twice (first on line " +
                                         std::to_string(other.line) + ")");
            h.elements.push_back(std::move(e));
        } else if (key == "property") {
            if (h.elements.empty()) throw Error(loc, "'property' before any 'element'");
            Property prop;
            const bool list = w.size() > 1 && w[1] == "list";
            if (list ? w.size() != 5 : w.size() != 3)
                throw Error(loc,
                            "expected 'property <type> <name>' or 'property list <count "
                            "type> <item type> <name>'");
            const std::string_view typeName = list ? w[3] : w[1];
            std::optional<Type> t = typeNamed(typeName);
            if (!t)
                throw Error(loc, "unknown property type " + shown(typeName) +
                                     " (known: " + knownTypes() + ")");
            prop.type = *t;
            if (list) {
                prop.count = typeNamed(w[2]);
                if (!prop.count)
                    throw Error(loc, "unknown property type " + shown(w[2]) +
                                         " (known: " + knownTypes() + ")");
                if (!info(*prop.count).integer)
                    throw Error(
                        loc, "list count type '" + std::string(w[2]) + "' is not an integer type");
            }
            prop.name = std::string(w.back());
            Element& e = h.elements.back();
            for (const Property& other : e.properties)
                if (other.name == prop.name)
                    throw Error(loc, "property '" + prop.name + "' of element '" + e.name +
                                         "' declared twice");
            e.properties.push_back(std::move(prop));
        } else if (key == "end_header") {
            if (!haveFormat) throw Error(loc, "no 'format' line before 'end_header'");
            h.dataStart = pos;
            h.dataLine = line + 1;
            h.endLine = line;
            return h;
        } else {
            throw Error(loc, "unknown header keyword " + shown(key));
        }
    }
}

// ---- Data ----------------------------------------------------------------------------------

/// Reads the values of the data section in order, in either encoding, and says where it is
/// in every message: the element and its index, the property, and the data line (ascii) or the
/// byte offset of the value (binary).
class DataReader {
  public:
    DataReader(std::string_view bytes, const Header& h, std::string file)
        : bytes_(bytes),
          pos_(h.dataStart),
          at_(h.dataStart),
          line_(h.dataLine),
          binary_(h.format != Format::Ascii),
          swap_(h.format != Format::Ascii &&
                (h.format == Format::BinaryLittle) != (std::endian::native == std::endian::little)),
          file_(std::move(file)) {}

    /// Sets the place for messages; `index` < 0 for the element as a whole.
    void at(const Element& e, int64_t index) {
        element_ = &e;
        index_ = index;
        property_ = nullptr;
    }
    void at(const Property& p) { property_ = &p; }

    /// Refuses an element whose items cannot all fit in the rest of the file, before the caller
    /// allocates for them. An element without properties occupies no bytes whatever its count.
    void checkFits(const Element& e) {
        at(e, -1);
        uint64_t minBytes = 0;  // per item, with every list empty
        for (const Property& p : e.properties)
            minBytes += binary_ ? info(p.count.value_or(p.type)).size : 1;
        if (minBytes > 0 && e.count > remaining() / minBytes)
            fail("truncated data: " + std::to_string(e.count) + " items of at least " +
                 std::to_string(minBytes) + (binary_ ? " bytes" : " values") + " each, but " +
                 std::to_string(remaining()) + " bytes remain");
    }

    double scalar(Type t) { return binary_ ? binaryValue(t) : asciiValue(t); }

    /// A list's count, refused if the rest of the file cannot hold that many items.
    uint64_t listCount(const Property& p) {
        const double n = scalar(*p.count);
        if (n < 0) fail("negative list count " + std::to_string(static_cast<int64_t>(n)));
        const auto count = static_cast<uint64_t>(n);
        // An ascii item takes at least one character and a separator but the last.
        const uint64_t room = binary_ ? remaining() / info(p.type).size : (remaining() + 1) / 2;
        if (count > room)
            fail("list count " + std::to_string(count) + " is more than the remaining " +
                 std::to_string(remaining()) +
                 " bytes can hold (truncated data or a corrupt count)");
        return count;
    }

    /// Passes over a property the mesh does not use.
    void skip(const Property& p) {
        at(p);
        at_ = pos_;
        const uint64_t n = p.count ? listCount(p) : 1;
        if (binary_) {
            pos_ += n * info(p.type).size;  // fits: checked by listCount, or below
            if (pos_ > bytes_.size()) {
                pos_ = bytes_.size();
                fail("truncated data: the file ends inside this value");
            }
        } else {
            for (uint64_t i = 0; i < n; ++i) token();
        }
    }

    /// Only whitespace may follow the last element.
    void finish() {
        element_ = nullptr;
        size_t i = pos_;
        while (i < bytes_.size() && isSpace(bytes_[i])) {
            if (bytes_[i] == '\n') ++line_;
            ++i;
        }
        if (i < bytes_.size()) {
            at_ = i;
            fail(std::to_string(bytes_.size() - i) +
                 " bytes of trailing data after the last element: " + shown(bytes_.substr(i)));
        }
    }

    [[noreturn]] void fail(const std::string& problem) const {
        std::string place;
        if (element_) {
            place = "element '" + element_->name + "'";
            if (index_ >= 0) place += " " + std::to_string(index_);
            if (property_) place += ", property '" + property_->name + "'";
        }
        if (binary_)
            place += place.empty() ? "byte offset " + std::to_string(at_)
                                   : " (byte offset " + std::to_string(at_) + ")";
        throw Error(FileLoc{file_, binary_ ? 0 : line_},
                    place.empty() ? problem : place + ": " + problem);
    }

  private:
    uint64_t remaining() const { return bytes_.size() - pos_; }

    std::string_view token() {
        while (pos_ < bytes_.size() && isSpace(bytes_[pos_])) {
            if (bytes_[pos_] == '\n') ++line_;
            ++pos_;
        }
        if (pos_ == bytes_.size()) fail("truncated data: the file ends before this value");
        const size_t start = pos_;
        while (pos_ < bytes_.size() && !isSpace(bytes_[pos_])) ++pos_;
        return bytes_.substr(start, pos_ - start);
    }

    double asciiValue(Type t) {
        std::string_view tok = token();
        const TypeInfo& ti = info(t);
        std::string_view digits = tok.size() > 1 && tok[0] == '+' ? tok.substr(1) : tok;
        const char* end = digits.data() + digits.size();
        if (ti.integer) {
            int64_t v = 0;
            auto [p, ec] = std::from_chars(digits.data(), end, v);
            if (ec != std::errc{} || p != end)
                fail(shown(tok) + " is not an integer (the property is a " + std::string(ti.name) +
                     ")");
            if (v < ti.lo || v > ti.hi)
                fail(shown(tok) + " is out of range for a " + std::string(ti.name));
            return static_cast<double>(v);
        }
        double v = 0;
        auto [p, ec] = std::from_chars(digits.data(), end, v);
        if (ec == std::errc::result_out_of_range && p == end) {
            // Underflow reads as (signed) zero, as strtod has it; overflow is refused.
            const double r = std::strtod(std::string(digits).c_str(), nullptr);
            if (std::isinf(r)) fail(shown(tok) + " is out of range for a " + std::string(ti.name));
            return r;
        }
        if (ec != std::errc{} || p != end) fail(shown(tok) + " is not a number");
        return v;
    }

    double binaryValue(Type t) {
        const int size = info(t).size;
        at_ = pos_;
        if (remaining() < static_cast<uint64_t>(size))
            fail("truncated data: a " + std::string(info(t).name) + " needs " +
                 std::to_string(size) + " bytes, " + std::to_string(remaining()) + " remain");
        std::array<unsigned char, 8> raw{};
        std::memcpy(raw.data(), bytes_.data() + pos_, size);
        if (swap_) std::reverse(raw.begin(), raw.begin() + size);
        pos_ += size;
        auto as = [&raw](auto v) {
            std::memcpy(&v, raw.data(), sizeof v);
            return static_cast<double>(v);
        };
        switch (t) {
            case Type::Int8:
                return as(int8_t{});
            case Type::UInt8:
                return as(uint8_t{});
            case Type::Int16:
                return as(int16_t{});
            case Type::UInt16:
                return as(uint16_t{});
            case Type::Int32:
                return as(int32_t{});
            case Type::UInt32:
                return as(uint32_t{});
            case Type::Float32:
                return as(float{});
            case Type::Float64:
                return as(double{});
        }
        return 0;
    }

    std::string_view bytes_;
    size_t pos_, at_;
    int line_;
    bool binary_, swap_;
    std::string file_;
    const Element* element_ = nullptr;
    int64_t index_ = -1;
    const Property* property_ = nullptr;
};

// ---- The mesh ------------------------------------------------------------------------------

/// What a vertex property becomes.
enum Role { Skip = -1, X, Y, Z, NX, NY, NZ, U, V, kRoles };

const Element* findElement(const Header& h, std::string_view name) {
    for (const Element& e : h.elements)
        if (e.name == name) return &e;
    return nullptr;
}

/// The role of each vertex property; throws for a missing position or half a normal or uv.
std::vector<Role> vertexRoles(const Element& vertex, const std::string& file, bool& normals,
                              bool& uvs) {
    const FileLoc loc{file, vertex.line};
    auto find = [&](std::string_view name) -> int {
        for (size_t i = 0; i < vertex.properties.size(); ++i)
            if (vertex.properties[i].name == name) {
                if (vertex.properties[i].count)
                    throw Error(loc, "property '" + std::string(name) +
                                         "' of element 'vertex' is a list, not a number");
                return static_cast<int>(i);
            }
        return -1;
    };
    std::vector<Role> roles(vertex.properties.size(), Skip);
    for (Role r : {X, Y, Z}) {
        const char* name[] = {"x", "y", "z"};
        int i = find(name[r]);
        if (i < 0)
            throw Error(loc, std::string("element 'vertex' has no property '") + name[r] +
                                 "' (x, y and z are required)");
        roles[i] = r;
    }
    const int n[3] = {find("nx"), find("ny"), find("nz")};
    normals = n[0] >= 0 && n[1] >= 0 && n[2] >= 0;
    if (!normals && (n[0] >= 0 || n[1] >= 0 || n[2] >= 0))
        throw Error(loc, "element 'vertex' has only some of nx, ny, nz (a normal needs all three)");
    if (normals)
        for (int k = 0; k < 3; ++k) roles[n[k]] = static_cast<Role>(NX + k);
    uvs = false;
    for (auto [u, v] : {std::pair{"u", "v"}, std::pair{"s", "t"},
                        std::pair{"texture_u", "texture_v"}, std::pair{"texture_s", "texture_t"}}) {
        const int iu = find(u), iv = find(v);
        if ((iu >= 0) != (iv >= 0))
            throw Error(loc, std::string("element 'vertex' has '") + (iu >= 0 ? u : v) +
                                 "' without '" + (iu >= 0 ? v : u) + "'");
        if (iu >= 0 && !uvs) {
            roles[iu] = U;
            roles[iv] = V;
            uvs = true;
        }
    }
    return roles;
}

void readVertices(DataReader& in, const Element& e, const std::vector<Role>& roles, bool normals,
                  bool uvs, TriangleMesh& mesh) {
    mesh.positions.reserve(e.count);  // bounded by the file's size (DataReader::checkFits)
    if (normals) mesh.normals.reserve(e.count);
    if (uvs) mesh.uvs.reserve(e.count);
    std::array<double, kRoles> v{};
    for (uint64_t i = 0; i < e.count; ++i) {
        in.at(e, static_cast<int64_t>(i));
        for (size_t k = 0; k < roles.size(); ++k) {
            if (roles[k] == Skip) {
                in.skip(e.properties[k]);
            } else {
                in.at(e.properties[k]);
                v[roles[k]] = in.scalar(e.properties[k].type);
            }
        }
        in.at(e, static_cast<int64_t>(i));
        const Vec3 p(static_cast<float>(v[X]), static_cast<float>(v[Y]), static_cast<float>(v[Z]));
        if (!isFinite(p)) {
            std::ostringstream s;
            s << "non-finite coordinates (" << v[X] << ", " << v[Y] << ", " << v[Z] << ")";
            in.fail(s.str());
        }
        if (!withinCoordinateLimit(p))
            in.fail(beyondCoordinateLimit("a vertex at " + formatPoint(p)));
        mesh.positions.push_back(p);
        if (normals) {
            // Of any scale: the square of 1e30 would overflow to a zero normal.
            const Vec3 n = normalizeAnyScale(Vec3(
                static_cast<float>(v[NX]), static_cast<float>(v[NY]), static_cast<float>(v[NZ])));
            if (!isFinite(n) || !(lengthSquared(n) > 0)) in.fail("normal is zero or not finite");
            mesh.normals.push_back(n);
        }
        if (uvs) {
            const std::array<float, 2> uv{static_cast<float>(v[U]), static_cast<float>(v[V])};
            if (!std::isfinite(uv[0]) || !std::isfinite(uv[1]))
                in.fail("non-finite texture coordinates");
            mesh.uvs.push_back(uv);
        }
    }
}

void readFaces(DataReader& in, const Element& e, size_t indexList, uint64_t numVertices,
               TriangleMesh& mesh) {
    const Property& list = e.properties[indexList];
    for (uint64_t i = 0; i < e.count; ++i) {
        in.at(e, static_cast<int64_t>(i));
        for (size_t k = 0; k < e.properties.size(); ++k) {
            if (k != indexList) {
                in.skip(e.properties[k]);
                continue;
            }
            in.at(list);
            const uint64_t n = in.listCount(list);
            if (n < 3)
                in.fail("a face with " + std::to_string(n) + " vertices (a face needs at least 3)");
            // Fan triangulation (v0, v[j-1], v[j]) keeps the polygon's winding; it assumes a
            // convex polygon, as every PLY writer does.
            uint32_t first = 0, previous = 0;
            for (uint64_t j = 0; j < n; ++j) {
                const double index = in.scalar(list.type);
                if (index < 0 || index >= static_cast<double>(numVertices))
                    in.fail("vertex index " + std::to_string(static_cast<int64_t>(index)) +
                            " out of range (the file has " + std::to_string(numVertices) +
                            " vertices)");
                const auto vi = static_cast<uint32_t>(index);
                if (j == 0) first = vi;
                if (j >= 2) mesh.triangles.push_back({first, previous, vi});
                previous = vi;
            }
        }
    }
}

}  // namespace

TriangleMesh readPly(std::string_view bytes, const std::string& sourceName) {
    const Header h = parseHeader(bytes, sourceName);
    const FileLoc headerEnd{sourceName, h.endLine};
    const Element* vertex = findElement(h, "vertex");
    if (!vertex) throw Error(headerEnd, "no 'vertex' element");
    if (vertex->count > std::numeric_limits<uint32_t>::max())
        throw Error(FileLoc{sourceName, vertex->line},
                    "too many vertices: " + std::to_string(vertex->count) + " (at most 2^32 - 1)");
    bool normals = false, uvs = false;
    const std::vector<Role> roles = vertexRoles(*vertex, sourceName, normals, uvs);

    const Element* face = findElement(h, "face");
    if (!face) throw Error(headerEnd, "no 'face' element: a point cloud has no surface to render");
    size_t indexList = face->properties.size();
    for (size_t k = 0; k < face->properties.size() && indexList == face->properties.size(); ++k)
        if (face->properties[k].name == "vertex_indices" ||
            face->properties[k].name == "vertex_index")
            indexList = k;
    const FileLoc faceLoc{sourceName, face->line};
    if (indexList == face->properties.size())
        throw Error(faceLoc, "element 'face' has no 'vertex_indices' (or 'vertex_index') list");
    const Property& list = face->properties[indexList];
    if (!list.count || !info(list.type).integer)
        throw Error(faceLoc, "property '" + list.name +
                                 "' of element 'face' must be a list of "
                                 "integers");

    TriangleMesh mesh;
    DataReader in(bytes, h, sourceName);
    for (const Element& e : h.elements) {
        in.checkFits(e);
        if (&e == vertex) {
            readVertices(in, e, roles, normals, uvs, mesh);
        } else if (&e == face) {
            readFaces(in, e, indexList, vertex->count, mesh);
        } else if (!e.properties.empty()) {
            for (uint64_t i = 0; i < e.count; ++i) {
                in.at(e, static_cast<int64_t>(i));
                for (const Property& p : e.properties) in.skip(p);
            }
        }
    }
    in.finish();
    if (mesh.triangles.empty()) throw Error(FileLoc{sourceName}, "PLY file has no faces");
    return mesh;
}

TriangleMesh readPly(const std::filesystem::path& file) {
    const std::string name = file.string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
        throw Error(
            FileLoc{name},
            std::string("cannot open PLY file (") +
                (std::filesystem::exists(file, ec) ? "not a regular file" : "no such file") + ")");
    const uintmax_t size = std::filesystem::file_size(file, ec);
    std::ifstream in(file, std::ios::binary);
    if (ec || !in)
        throw Error(FileLoc{name}, "cannot open PLY file: " + std::string(std::strerror(errno)));
    // Read in one piece: growing a stream buffer costs more than the parse.
    std::string data(size, '\0');
    if (!in.read(data.data(), static_cast<std::streamsize>(size)))
        throw Error(FileLoc{name}, "cannot read PLY file");
    return readPly(std::string_view(data), name);
}

}  // namespace pm
