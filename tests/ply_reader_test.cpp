#include "io/ply_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "expect_error.h"
#include "io/obj_loader.h"

namespace pm {
namespace {

const std::filesystem::path kSource(PM_SOURCE_DIR);

using test::expectError;

void expectRefused(const std::string& bytes, std::initializer_list<std::string> parts) {
    expectError([&] { readPly(bytes, "bad.ply"); }, parts);
}

// ---- Writing test files --------------------------------------------------------------------

/// Appends `v` as the PLY type `type` in the chosen byte order.
void put(std::string& out, const std::string& type, double v, bool big) {
    unsigned char raw[8];
    int size = 0;
    auto as = [&](auto x) {
        size = sizeof x;
        std::memcpy(raw, &x, sizeof x);
    };
    if (type == "char" || type == "int8")
        as(static_cast<int8_t>(v));
    else if (type == "uchar" || type == "uint8")
        as(static_cast<uint8_t>(v));
    else if (type == "short" || type == "int16")
        as(static_cast<int16_t>(v));
    else if (type == "ushort" || type == "uint16")
        as(static_cast<uint16_t>(v));
    else if (type == "int" || type == "int32")
        as(static_cast<int32_t>(v));
    else if (type == "uint" || type == "uint32")
        as(static_cast<uint32_t>(v));
    else if (type == "float" || type == "float32")
        as(static_cast<float>(v));
    else if (type == "double" || type == "float64")
        as(v);
    else
        ADD_FAILURE() << "test writer: unknown type " << type;
    if (big != (std::endian::native == std::endian::big)) std::reverse(raw, raw + size);
    out.append(reinterpret_cast<const char*>(raw), size);
}

/// The binary twin of an ascii PLY file: the same header with another format line, and every
/// value of the data encoded as its declared type (an independent little writer, so that the
/// reader is checked against it rather than against itself).
std::string toBinary(const std::string& ascii, bool big) {
    const std::string endHeader = "end_header\n";
    const size_t split = ascii.find(endHeader) + endHeader.size();
    std::string header = ascii.substr(0, split);
    const std::string from = "format ascii 1.0";
    header.replace(header.find(from), from.size(),
                   big ? "format binary_big_endian 1.0" : "format binary_little_endian 1.0");
    struct Prop {
        std::string type, countType;  // countType empty for a scalar
    };
    std::vector<std::pair<int, std::vector<Prop>>> elements;
    std::istringstream lines(header);
    for (std::string line; std::getline(lines, line);) {
        std::istringstream w(line);
        std::string key, a, b, c;
        w >> key >> a >> b >> c;
        if (key == "element") elements.push_back({std::stoi(b), {}});
        if (key == "property")
            elements.back().second.push_back(a == "list" ? Prop{c, b} : Prop{a, ""});
    }
    std::string out = header;
    std::istringstream data(ascii.substr(split));
    for (const auto& [count, props] : elements)
        for (int i = 0; i < count; ++i)
            for (const Prop& p : props) {
                double v = 0;
                data >> v;
                if (p.countType.empty()) {
                    put(out, p.type, v, big);
                    continue;
                }
                put(out, p.countType, v, big);
                for (int n = static_cast<int>(v); n > 0; --n) {
                    double item = 0;
                    data >> item;
                    put(out, p.type, item, big);
                }
            }
    return out;
}

/// A unit cube of quads with corner normals, plus properties and an element the reader must
/// skip: a short and a list in every vertex, an 'edge' element with a list between the
/// vertices and the faces, and a scalar and a list of another type after each face's indices.
const std::string kCube = R"(ply
format ascii 1.0
comment a cube with everything a reader must pass over
obj_info written by ply_reader_test.cpp
element vertex 8
property float x
property float y
property float z
property short id
property list uchar double extra
property float nx
property float ny
property float nz
element edge 2
property int vertex1
property list uint int32 more
property uint8 vertex2
element face 6
property list uchar int vertex_indices
property uchar flags
property list ushort float weights
end_header
-0.5 -0.5 -0.5 0 2 1.5 2.5 -0.57735 -0.57735 -0.57735
0.5 -0.5 -0.5 1 0 0.57735 -0.57735 -0.57735
0.5 0.5 -0.5 2 1 7 0.57735 0.57735 -0.57735
-0.5 0.5 -0.5 3 0 -0.57735 0.57735 -0.57735
-0.5 -0.5 0.5 4 0 -0.57735 -0.57735 0.57735
0.5 -0.5 0.5 5 0 0.57735 -0.57735 0.57735
0.5 0.5 0.5 6 0 0.57735 0.57735 0.57735
-0.5 0.5 0.5 7 3 1 2 3 -0.57735 0.57735 0.57735
0 3 -1 -2 -3 1
4 0 5
4 0 3 2 1 0 0
4 4 5 6 7 1 1 9.5
4 0 1 5 4 2 0
4 3 7 6 2 3 0
4 0 4 7 3 4 2 1 2
4 1 2 6 5 5 0
)";

/// The first byte after the header.
size_t dataStart(const std::string& ply) { return ply.find("end_header\n") + 11; }

/// A unit square as one quad: the small valid file the error cases break.
const std::string kQuadHeader =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
const std::string kQuadData = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";

// ---- Reading -------------------------------------------------------------------------------

TEST(PlyReader, AsciiAndBothByteOrdersGiveTheSameCube) {
    const TriangleMesh ascii = readPly(kCube, "cube.ply");
    const TriangleMesh little = readPly(toBinary(kCube, false), "cube_le.ply");
    const TriangleMesh big = readPly(toBinary(kCube, true), "cube_be.ply");
    ASSERT_EQ(ascii.positions.size(), 8u);
    ASSERT_EQ(ascii.triangles.size(), 12u);  // six quads, split in two
    for (const TriangleMesh* m : {&little, &big}) {
        EXPECT_EQ(m->positions, ascii.positions);
        EXPECT_EQ(m->normals, ascii.normals);
        EXPECT_EQ(m->triangles, ascii.triangles);
        EXPECT_TRUE(m->uvs.empty());
        EXPECT_EQ(m->material, -1);
    }
    EXPECT_EQ(ascii.positions[6], Vec3(0.5f, 0.5f, 0.5f));
}

TEST(PlyReader, QuadsAreSplitAsFansKeepingTheirWinding) {
    const TriangleMesh m = readPly(kCube, "cube.ply");
    // Face 0 is (0 3 2 1): the fan (0 3 2), (0 2 1).
    EXPECT_EQ(m.triangles[0], (std::array<uint32_t, 3>{0, 3, 2}));
    EXPECT_EQ(m.triangles[1], (std::array<uint32_t, 3>{0, 2, 1}));
    // Every face is wound outward: its normal points away from the cube's centre.
    for (const auto& t : m.triangles) {
        const Vec3 a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
        EXPECT_GT(dot(cross(b - a, c - a), a + b + c), 0.0f);
    }
}

TEST(PlyReader, NormalsAreReadAndNormalised) {
    const TriangleMesh m = readPly(kCube, "cube.ply");
    ASSERT_EQ(m.normals.size(), 8u);
    for (size_t i = 0; i < 8; ++i) {
        EXPECT_NEAR(length(m.normals[i]), 1.0f, 1e-6f);
        // The cube's corner normals point along the corner's position.
        EXPECT_NEAR(dot(m.normals[i], normalize(m.positions[i])), 1.0f, 1e-6f);
    }
    EXPECT_TRUE(readPly(kQuadHeader + kQuadData, "quad.ply").normals.empty());
}

TEST(PlyReader, NormalsOfAnyScaleAreUnit) {
    // Their squares overflow or underflow a float: normalize() alone gave 0 or NaN.
    const std::string header =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const TriangleMesh m =
        readPly(header + "0 0 0 0 0 1e30\n1 0 0 0 0 1e-30\n0 1 0 0 0 1\n3 0 1 2\n", "n.ply");
    ASSERT_EQ(m.normals.size(), 3u);
    for (Vec3 n : m.normals) EXPECT_EQ(n, Vec3(0, 0, 1));
}

TEST(PlyReader, ShippedFileWithCommentsAndTextureCoordinates) {
    const TriangleMesh m = readPly(kSource / "tests/data/ply/quad_uv.ply");
    ASSERT_EQ(m.positions.size(), 5u);
    EXPECT_EQ(m.triangles.size(), 3u);  // a pentagon
    ASSERT_EQ(m.uvs.size(), 5u);
    EXPECT_EQ(m.uvs[2], (std::array<float, 2>{1.0f, 1.0f}));
    EXPECT_EQ(m.uvs[3], (std::array<float, 2>{0.5f, 1.5f}));
}

TEST(PlyReader, TextureCoordinatesUnderEveryName) {
    for (auto [u, v] : {std::pair{"u", "v"}, std::pair{"s", "t"},
                        std::pair{"texture_u", "texture_v"}, std::pair{"texture_s", "texture_t"}}) {
        std::string text = kQuadHeader;
        text.insert(text.find("element face"),
                    std::string("property float ") + u + "\nproperty float " + v + "\n");
        const TriangleMesh m =
            readPly(text + "0 0 0 0 0.25\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n4 0 1 2 3\n", "uv.ply");
        ASSERT_EQ(m.uvs.size(), 4u) << u;
        EXPECT_EQ(m.uvs[0], (std::array<float, 2>{0.0f, 0.25f})) << u;
    }
}

TEST(PlyReader, AsciiUnderflowReadsAsZero) {
    const TriangleMesh m =
        readPly(kQuadHeader + "0 0 0\n1 0 1e-400\n1 1 -1e-400\n0 1 0\n4 0 1 2 3\n", "tiny.ply");
    EXPECT_EQ(m.positions[1].z, 0.0f);
    EXPECT_EQ(m.positions[2].z, 0.0f);
}

TEST(PlyReader, WindowsLineEndsAndVertexIndexAlias) {
    std::string unix = kQuadHeader + kQuadData, text;
    unix.replace(unix.find("vertex_indices"), 14, "vertex_index");
    for (char c : unix) text += c == '\n' ? std::string("\r\n") : std::string(1, c);
    EXPECT_EQ(readPly(text, "crlf.ply").triangles.size(), 2u);
}

TEST(PlyReader, ShippedBunnyPlyIsTheBunnyObj) {
    // make_bunny.py writes both; the PLY holds the OBJ's decimal values as float32.
    const TriangleMesh ply = readPly(kSource / "scenes/meshes/bunny.ply");
    const ObjModel obj = loadObj(kSource / "scenes/meshes/bunny.obj", nullptr);
    ASSERT_EQ(obj.meshes.size(), 1u);
    const TriangleMesh& o = obj.meshes[0];
    ASSERT_EQ(ply.triangles.size(), o.triangles.size());
    ASSERT_EQ(ply.positions.size(), o.positions.size());
    ASSERT_EQ(ply.normals.size(), o.normals.size());
    // The OBJ loader renumbers vertices in order of use: compare corner by corner.
    for (size_t t = 0; t < o.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) {
            const uint32_t a = ply.triangles[t][k], b = o.triangles[t][k];
            for (int c = 0; c < 3; ++c) {
                EXPECT_FLOAT_EQ(ply.positions[a][c], o.positions[b][c]);
                EXPECT_FLOAT_EQ(ply.normals[a][c], o.normals[b][c]);
            }
        }
}

// ---- Refused headers -----------------------------------------------------------------------

TEST(PlyReader, HeaderErrorsNameTheLine) {
    expectRefused("plx\nformat ascii 1.0\n", {"bad.ply:1:", "bad magic"});
    expectRefused(std::string("\x89PNG\r\n", 6), {"bad.ply:1:", "bad magic"});
    expectRefused(std::string("\x1f\x8b\x08\x00", 4), {"bad.ply:1:", "gzip-compressed"});
    expectRefused("ply\nformat binary_middle_endian 1.0\nend_header\n",
                  {"bad.ply:2:", "unknown format 'binary_middle_endian'"});
    expectRefused("ply\nformat ascii 2.0\nend_header\n",
                  {"bad.ply:2:", "unsupported PLY version '2.0'"});
    expectRefused("ply\nformat ascii 1.0\nelement vertex 1\nproperty float16 x\nend_header\n",
                  {"bad.ply:4:", "unknown property type 'float16'"});
    expectRefused("ply\nformat ascii 1.0\nelement face 1\nproperty list float int v\n",
                  {"bad.ply:4:", "list count type 'float' is not an integer type"});
    expectRefused("ply\nformat ascii 1.0\nproperty float x\n",
                  {"bad.ply:3:", "'property' before any 'element'"});
    expectRefused("ply\nformat ascii 1.0\nelement vertex -3\n",
                  {"bad.ply:3:", "element count '-3' is not a non-negative integer"});
    expectRefused("ply\nformat ascii 1.0\nvertices 3\n",
                  {"bad.ply:3:", "unknown header keyword 'vertices'"});
    expectRefused("ply\nformat ascii 1.0\nelement vertex 3\n", {"bad.ply:4:", "truncated header"});
    expectRefused("ply\nelement vertex 3\n", {"bad.ply:2:", "'element' before the 'format' line"});
}

TEST(PlyReader, MissingVertexDataIsRefused) {
    expectRefused(
        "ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\n"
        "end_header\n",
        {"bad.ply:5:", "no 'vertex' element"});
    std::string noZ = kQuadHeader;
    noZ.erase(noZ.find("property float z\n"), 17);
    expectRefused(noZ + kQuadData, {"bad.ply:3:", "element 'vertex' has no property 'z'"});
    std::string halfNormal = kQuadHeader;
    halfNormal.insert(halfNormal.find("element face"), "property float nx\n");
    expectRefused(halfNormal, {"bad.ply:3:", "only some of nx, ny, nz"});
    std::string halfUv = kQuadHeader;
    halfUv.insert(halfUv.find("element face"), "property float t\n");
    expectRefused(halfUv, {"bad.ply:3:", "has 't' without 's'"});
    std::string noFaces = kQuadHeader.substr(0, kQuadHeader.find("element face")) + "end_header\n";
    expectRefused(noFaces + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n", {"bad.ply:7:", "no 'face' element"});
    std::string floatIndices = kQuadHeader;
    floatIndices.replace(floatIndices.find("uchar int"), 9, "uchar float");
    expectRefused(floatIndices, {"bad.ply:7:", "must be a list of integers"});
}

// ---- Refused data --------------------------------------------------------------------------

TEST(PlyReader, IndexOutOfRangeNamesFaceAndLine) {
    expectRefused(kQuadHeader + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 9 3\n",
                  {"bad.ply:14:", "element 'face' 0, property 'vertex_indices'",
                   "vertex index 9 out of range (the file has 4 vertices)"});
    expectRefused(kQuadHeader + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 -1 2 3\n",
                  {"bad.ply:14:", "vertex index -1 out of range"});
    // Binary: the byte offset of the offending index (header, 4 vertices of 12 bytes, the
    // count byte, then indices 0 and 1 before it).
    const std::string bin =
        toBinary(kQuadHeader + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 4 3\n", false);
    const size_t offset = dataStart(bin) + 48 + 1 + 8;
    expectRefused(bin, {"bad.ply: element 'face' 0, property 'vertex_indices' (byte offset " +
                        std::to_string(offset) + "): vertex index 4 out of range"});
}

TEST(PlyReader, FaceWithFewerThanThreeVerticesIsRefused) {
    expectRefused(kQuadHeader + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 1\n",
                  {"bad.ply:14:", "element 'face' 0", "a face with 2 vertices"});
}

TEST(PlyReader, NonFiniteCoordinatesAreRefused) {
    expectRefused(kQuadHeader + "0 0 0\nnan 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n",
                  {"bad.ply:11:", "element 'vertex' 1", "non-finite coordinates"});
    // 1e300 is a double but not a float: infinite once read as the declared float.
    expectRefused(kQuadHeader + "0 0 0\n1 0 0\n1 1e300 0\n0 1 0\n4 0 1 2 3\n",
                  {"bad.ply:12:", "element 'vertex' 2", "non-finite coordinates"});
    expectRefused(kQuadHeader + "0 0 0\n1 0 0\n1 1e999 0\n0 1 0\n4 0 1 2 3\n",
                  {"bad.ply:12:", "element 'vertex' 2, property 'y'", "'1e999' is out of range"});
    std::string big = toBinary(kQuadHeader + kQuadData, true);
    const float inf = std::numeric_limits<float>::infinity();
    std::string bits;
    put(bits, "float", inf, true);
    big.replace(dataStart(big) + 12 * 3 + 8, 4, bits);  // vertex 3's z
    expectRefused(big, {"bad.ply: element 'vertex' 3", "byte offset", "non-finite coordinates"});
    std::string zeroNormal = kQuadHeader;
    zeroNormal.insert(zeroNormal.find("element face"),
                      "property float nx\nproperty float ny\nproperty float nz\n");
    expectRefused(zeroNormal + "0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 0\n0 1 0 0 0 1\n4 0 1 2 3\n",
                  {"bad.ply:15:", "element 'vertex' 2", "normal is zero"});
}

TEST(PlyReader, MalformedAsciiValuesNameLineAndProperty) {
    expectRefused(
        kQuadHeader + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 x 3\n",
        {"bad.ply:14:", "element 'face' 0, property 'vertex_indices'", "'x' is not an integer"});
    expectRefused(kQuadHeader + "0 0 0\n1 0 zero\n1 1 0\n0 1 0\n4 0 1 2 3\n",
                  {"bad.ply:11:", "element 'vertex' 1, property 'z'", "'zero' is not a number"});
    expectRefused(kQuadHeader + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n300 0 1 2 3\n",
                  {"bad.ply:14:", "'300' is out of range for a uchar"});
}

TEST(PlyReader, TruncatedDataNamesThePlace) {
    expectRefused(kQuadHeader + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2",
                  {"bad.ply:14:", "element 'face' 0, property 'vertex_indices'", "truncated data"});
    const std::string bin = toBinary(kQuadHeader + kQuadData, false);
    // Cut inside vertex 2: the element cannot fit, refused before anything is read.
    expectRefused(bin.substr(0, dataStart(bin) + 30), {"bad.ply: element 'vertex' (byte offset",
                                                       "truncated data: 4 items of at least 12 "
                                                       "bytes each, but 30 bytes remain"});
    // Cut inside a list's items: its count says more than the rest of the file holds.
    expectRefused(bin.substr(0, bin.size() - 2),
                  {"bad.ply: element 'face' 0, property 'vertex_indices' (byte offset " +
                   std::to_string(dataStart(bin) + 48) +
                   "): list count 4 is more than the remaining 14 bytes can hold "
                   "(truncated data or a corrupt count)"});
    // Cut inside a scalar: the cube's last face ends with a ushort count and no items.
    const std::string cube = toBinary(kCube, true);
    expectRefused(
        cube.substr(0, cube.size() - 1),
        {"bad.ply: element 'face' 5, property 'weights' (byte offset " +
         std::to_string(cube.size() - 2) + "): truncated data: a ushort needs 2 bytes, 1 remain"});
}

TEST(PlyReader, AbsurdCountsAreRefusedBeforeAllocating) {
    // An element count no file of this size can hold.
    std::string header = kQuadHeader;
    header.replace(header.find("vertex 4"), 8, "vertex 4000000000000");
    expectRefused(header + kQuadData, {"bad.ply:3:", "too many vertices"});
    std::string hugeFaces = toBinary(kQuadHeader + kQuadData, false);
    hugeFaces.replace(hugeFaces.find("face 1"), 6, "face 18446744073709551615");
    expectRefused(hugeFaces,
                  {"element 'face' (byte offset", "truncated data: 18446744073709551615 items"});
    // A face list count of 2^32 - 1 in a binary file of a few bytes.
    std::string indices = kQuadHeader;
    indices.replace(indices.find("uchar int"), 9, "uint int");
    std::string bin = toBinary(indices + kQuadData, false);
    const size_t countAt = dataStart(bin) + 48;
    bin.replace(countAt, 4, "\xff\xff\xff\xff");
    expectRefused(bin, {"element 'face' 0, property 'vertex_indices' (byte offset " +
                        std::to_string(countAt) + "): list count 4294967295 is more than"});
    // The same in a list nobody reads, in both encodings.
    std::string skipped = kQuadHeader;
    skipped.insert(skipped.find("element face"), "property list int uchar junk\n");
    expectRefused(skipped + "0 0 0 1 7\n1 0 0 2000000000 1 2\n",
                  {"bad.ply:12:", "element 'vertex' 1, property 'junk'", "list count 2000000000"});
    expectRefused(skipped + "0 0 0 -1\n1 0 0 0\n1 1 0 0\n0 1 0 0\n4 0 1 2 3\n",
                  {"bad.ply:11:", "negative list count -1"});
    std::string skippedBin =
        toBinary(skipped + "0 0 0 0\n1 0 0 0\n1 1 0 0\n0 1 0 0\n4 0 1 2 3\n", true);
    skippedBin.replace(dataStart(skippedBin) + 16 + 12, 4, "\x7f\xff\xff\xff");
    expectRefused(skippedBin, {"element 'vertex' 1, property 'junk'", "list count 2147483647"});
}

TEST(PlyReader, TrailingWhitespaceIsToleratedAndAnythingElseRefused) {
    EXPECT_EQ(readPly(kQuadHeader + kQuadData + "\n \t\r\n", "ok.ply").triangles.size(), 2u);
    EXPECT_EQ(readPly(toBinary(kQuadHeader + kQuadData, false) + "\n", "ok.ply").triangles.size(),
              2u);
    expectRefused(kQuadHeader + kQuadData + "\n5 6\n",
                  {"bad.ply:16:", "4 bytes of trailing data after the last element: '5 6?'"});
    const std::string bin = toBinary(kQuadHeader + kQuadData, false);
    expectRefused(bin + "\x01\x02", {"bad.ply: byte offset " + std::to_string(bin.size()) +
                                     ": 2 bytes of trailing data"});
}

TEST(PlyReader, FileWithoutFacesMissingFileAndDirectory) {
    std::string header = kQuadHeader;
    header.replace(header.find("face 1"), 6, "face 0");
    expectRefused(header + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n", {"bad.ply", "PLY file has no faces"});
    expectError([] { readPly(kSource / "tests/data/ply/nope.ply"); },
                {"nope.ply", "cannot open PLY file"});
    expectError([] { readPly(kSource / "tests/data/ply"); },
                {"tests/data/ply", "cannot open PLY file (not a regular file)"});
}

// Any prefix and any few-byte corruption of a valid file in each encoding is read or refused
// with a pm::Error: no crash, hang or other exception (the suite also runs under ASan).
TEST(PlyReader, TruncatedAndCorruptedFilesAreRefusedCleanly) {
    const std::string files[] = {kCube, toBinary(kCube, false), toBinary(kCube, true)};
    Rng rng(7, 0);
    int refused = 0, read = 0;
    auto attempt = [&](const std::string& bytes) {
        try {
            readPly(bytes, "fuzz.ply");
            ++read;
        } catch (const Error&) {
            ++refused;
        }
    };
    for (const std::string& f : files) {
        for (size_t n = 0; n < f.size(); ++n) attempt(f.substr(0, n));
        for (int trial = 0; trial < 3000; ++trial) {
            std::string g = f;
            for (int k = 1 + static_cast<int>(rng.nextU32() % 4); k > 0; --k)
                g[rng.nextU32() % g.size()] = static_cast<char>(rng.nextU32());
            attempt(g);
        }
    }
    EXPECT_GT(refused, 0);
    EXPECT_GT(read, 0);  // e.g. corruptions of skipped values
}

}  // namespace
}  // namespace pm
