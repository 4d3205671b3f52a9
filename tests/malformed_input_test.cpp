// A corpus of hand-written malformed inputs for every format the renderer reads (JSON scene,
// pbrt, PLY, OBJ/MTL, SPPM checkpoint): each must be refused with one pm::Error naming the file
// and the problem, through the entry point the CLI uses; a few go through the CLI binary
// itself (exit 1, one "error:" line naming the file, nothing written). docs/reliability.md.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/checkpoint.h"
#include "io/obj_loader.h"
#include "io/pbrt/pbrt_scene.h"
#include "io/ply_reader.h"
#include "io/scene_json.h"
#include "temp_dir.h"

namespace {

namespace fs = std::filesystem;
using pm::test::readFile;
using pm::test::writeFile;

enum class Format { Json, Pbrt, Ply, Obj, Checkpoint };

const char* extension(Format f) {
    switch (f) {
        case Format::Json:
            return ".json";
        case Format::Pbrt:
            return ".pbrt";
        case Format::Ply:
            return ".ply";
        case Format::Obj:
            return ".obj";
        case Format::Checkpoint:
            return ".ck";
    }
    return "";
}

/// What the CLI calls for each format (scene loading, mesh loading, `photonmap resume`).
void load(Format f, const fs::path& file) {
    std::vector<std::string> warnings;
    switch (f) {
        case Format::Json:
            pm::loadScene(file, &warnings);
            return;
        case Format::Pbrt:
            pm::loadPbrtScene(file, &warnings);
            return;
        case Format::Ply:
            pm::readPly(file);
            return;
        case Format::Obj:
            pm::loadObj(file, &warnings);
            return;
        case Format::Checkpoint:
            pm::readCheckpoint(file);
            return;
    }
}

std::string repeat(const std::string& s, size_t n) {
    std::string out;
    out.reserve(s.size() * n);
    for (size_t i = 0; i < n; ++i) out += s;
    return out;
}

/// Bytes that are no format at all: a fixed pseudo-random sequence (LCG), NULs included.
std::string garbage(size_t n, uint32_t seed) {
    std::string out(n, '\0');
    for (char& c : out) {
        seed = seed * 1664525u + 1013904223u;
        c = static_cast<char>(seed >> 24);
    }
    return out;
}

// ---- A valid SPPM checkpoint, then broken in one field ----------------------------------------

/// Offsets into a checkpoint written by checkpointOf(): magic (8), version (4), total size (8),
/// scenePath (4 + 0), scene inputs (count 4 + none), output (4 + 7 "out.pfm"), width, height ...
constexpr size_t kVersionAt = 8, kScenePathLenAt = 20, kInputsAt = 24,
                 kWidthAt = 20 + 4 + 4 + 4 + 7;

std::string checkpointOf(int width, int height) {
    pm::SppmCheckpoint ck;
    ck.output = "out.pfm";
    ck.settings.width = width;
    ck.settings.height = height;
    ck.state.width = width;
    ck.state.height = height;
    ck.state.pass = 1;
    const size_t n = static_cast<size_t>(width) * height;
    ck.state.radius.assign(n, 0.1f);
    ck.state.count.assign(n, 0.0);
    ck.state.flux.assign(n, {0, 0, 0});
    ck.state.direct.assign(n, {0, 0, 0});
    const fs::path tmp = fs::temp_directory_path() / ("pm-malformed-" + std::to_string(getpid()));
    pm::writeCheckpoint(tmp, ck);
    std::string bytes = readFile(tmp);
    fs::remove(tmp);
    return bytes;
}

/// Writes `v` at `at` and stamps the checksum again: a file whose corruption the CRC misses.
template <typename T>
std::string withField(std::string bytes, size_t at, T v) {
    std::memcpy(bytes.data() + at, &v, sizeof v);
    const uint32_t crc = pm::crc32(std::string_view(bytes).substr(0, bytes.size() - 4));
    std::memcpy(bytes.data() + bytes.size() - 4, &crc, sizeof crc);
    return bytes;
}

// ---- The corpus --------------------------------------------------------------------------------

struct Malformed {
    const char* name;  ///< test name
    Format format;
    std::function<std::string()> content;  ///< the file's bytes
    const char* message;                   ///< what the error must say (after the file name)
    /// A second file beside it: the MTL "m.mtl" of an OBJ, "inc.pbrt" of a pbrt file.
    std::string companion = {};
    /// The path given is a directory, not a file.
    bool directory = false;
};

void PrintTo(const Malformed& m, std::ostream* os) { *os << m.name; }

std::function<std::string()> text(std::string s) {
    return [s] { return s; };
}

const std::string kCamera =
    R"("camera": {"position": [0, 1, 3], "look_at": [0, 1, 0], "up": [0, 1, 0], "fov": 40,
        "width": 8, "height": 8})";
const std::string kMaterial = R"("materials": {"m": {"diffuse": [0.5, 0.5, 0.5]}})";
const std::string kLight = R"("lights": [{"type": "point", "position": [0, 2, 0],
        "power": [10, 10, 10]}])";
/// A scene valid except for its shapes: `shapes` is the JSON of the "shapes" array.
std::string sceneWith(const std::string& shapes, const std::string& lights = kLight) {
    return "{" + kCamera + ", " + kMaterial + ", " + lights + ", \"shapes\": " + shapes + "}";
}
const std::string kSphere =
    R"([{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "m"}])";

/// The shipped Cornell box with the first `from` replaced by `to`: the mutation that found
/// finite coordinates Embree aborts on (issue 16).
std::string mutatedCornellBox(const std::string& from, const std::string& to) {
    std::string text = readFile(fs::path(PM_SOURCE_DIR) / "scenes" / "cornell-box.json");
    const size_t at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error("'" + from + "' not in the scene");
    return text.replace(at, from.size(), to);
}

const std::string kPlyHeader =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
    "property float y\nproperty float z\nelement face 1\n"
    "property list uchar int vertex_indices\nend_header\n";
const std::string kPbrtHead =
    "LookAt 0 0 5  0 0 0  0 1 0\nCamera \"perspective\"\n"
    "Film \"rgb\" \"integer xresolution\" 8 \"integer yresolution\" 8\n"
    "WorldBegin\n";

const std::vector<Malformed>& corpus() {
    static const std::vector<Malformed> cases = {
        // JSON scene files.
        {"JsonEmpty", Format::Json, text(""), "invalid JSON"},
        {"JsonDirectory", Format::Json, text(""), "it is a directory", {}, true},
        {"JsonTruncated", Format::Json, [] { return sceneWith("[]").substr(0, 60); },
         "invalid JSON"},
        {"JsonNested100000Arrays", Format::Json, [] { return repeat("[", 100000); },
         "invalid JSON"},
        {"JsonNested100000ArraysClosed", Format::Json,
         [] { return repeat("[", 100000) + repeat("]", 100000); }, "nested too deeply"},
        {"JsonNested100000Objects", Format::Json, [] { return repeat("{\"a\":", 100000); },
         "invalid JSON"},
        {"JsonBinaryGarbage", Format::Json, [] { return garbage(4096, 1); }, "invalid JSON"},
        {"JsonTopLevelArray", Format::Json, text("[1, 2, 3]"), "expected an object"},
        {"JsonNaNLiteral", Format::Json,
         [] {
             return sceneWith(R"([{"type": "sphere", "center": [0,0,0], "radius": NaN,
                                    "material": "m"}])");
         },
         "invalid JSON"},
        {"JsonHugeNumber", Format::Json,
         [] {
             return sceneWith(R"([{"type": "sphere", "center": [0,0,0], "radius": 1e400,
                                    "material": "m"}])");
         },
         "invalid JSON"},
        {"JsonFloatOverflow", Format::Json,
         [] {
             return sceneWith(R"([{"type": "sphere", "center": [0,0,0], "radius": 1e39,
                                    "material": "m"}])");
         },
         "out of range"},
        {"JsonNegativeRadius", Format::Json,
         [] {
             return sceneWith(R"([{"type": "sphere", "center": [0,0,0], "radius": -1,
                                    "material": "m"}])");
         },
         "radius"},
        {"JsonRadiusIsString", Format::Json,
         [] {
             return sceneWith(R"([{"type": "sphere", "center": [0,0,0], "radius": "big",
                                    "material": "m"}])");
         },
         "expected a number, got a string"},
        {"JsonCenterTooShort", Format::Json,
         [] {
             return sceneWith(R"([{"type": "sphere", "center": [0,0], "radius": 1,
                                    "material": "m"}])");
         },
         "center"},
        {"JsonShapesIsObject", Format::Json, [] { return sceneWith("{}"); }, "expected an array"},
        {"JsonNegativeWidth", Format::Json,
         text(R"({"camera": {"position": [0,1,3], "look_at": [0,1,0], "up": [0,1,0], "fov": 40,
                  "width": -8, "height": 8}})"),
         "width"},
        {"JsonHugeImage", Format::Json,
         text(R"({"camera": {"position": [0,1,3], "look_at": [0,1,0], "up": [0,1,0], "fov": 40,
                  "width": 9223372036854775807, "height": 9223372036854775807}})"),
         "width"},
        {"JsonNegativePhotons", Format::Json,
         [] { return "{" + kCamera + R"(, "render": {"photons": -5}})"; }, "photons"},
        {"JsonMeshIndexOutOfRange", Format::Json,
         [] {
             return sceneWith(R"([{"type": "mesh", "vertices": [[0,0,0],[1,0,0],[0,1,0]],
                                    "triangles": [[0, 1, 7]], "material": "m"}])");
         },
         "7"},
        {"JsonMeshNegativeIndex", Format::Json,
         [] {
             return sceneWith(R"([{"type": "mesh", "vertices": [[0,0,0],[1,0,0],[0,1,0]],
                                    "triangles": [[0, 1, -1]], "material": "m"}])");
         },
         "-1"},
        {"JsonObjIsDirectory", Format::Json,
         [] { return sceneWith(R"([{"type": "obj", "file": ".", "material": "m"}])"); },
         "cannot open OBJ file"},
        {"JsonPlyMissing", Format::Json,
         [] { return sceneWith(R"([{"type": "ply", "file": "nope.ply", "material": "m"}])"); },
         "cannot open PLY file"},
        {"JsonInvalidUtf8", Format::Json, [] { return sceneWith("[{\"type\": \"sph\xff\xfe\"}]"); },
         "ill-formed UTF-8"},
        // Finite coordinates beyond ±1e17 (scene/coordinate_limit.h): rays from them abort
        // Embree; written, or made by a transform.
        {"JsonCoordinate1e22", Format::Json,
         [] {
             return sceneWith(R"([{"type": "sphere", "center": [1e22,0,0], "radius": 1,
                                    "material": "m"}])");
         },
         ":3:75: shapes[0].center[0]: 1e+22 is beyond ±1e17"},
        {"JsonLightCoordinate1e30", Format::Json,
         [] {
             return sceneWith(kSphere, R"("lights": [{"type": "point", "position": [0, 1e30, 0],
                                           "power": [1, 1, 1]}])");
         },
         ":2:130: lights[0].position[1]: 1e+30 is beyond ±1e17"},
        {"JsonTransformBeyondTheLimit", Format::Json,
         [] {
             return sceneWith(R"([{"type": "mesh", "vertices": [[0,0,0],[1,0,0],[0,1,0]],
                                    "triangles": [[0, 1, 2]], "material": "m",
                                    "transform": [{"scale": [1e20, 1, 1]}]}])");
         },
         "shapes[0].transform: after this transform, a vertex at (1e+20, 0, 0) is beyond"},

        // pbrt scene files.
        {"PbrtEmpty", Format::Pbrt, text(""), "no WorldBegin"},
        {"PbrtDirectory", Format::Pbrt, text(""), "not a regular file", {}, true},
        {"PbrtIncludeDevZero", Format::Pbrt, text(kPbrtHead + "Include \"/dev/zero\"\n"),
         "'/dev/zero': not a regular file"},
        {"PbrtIncludeDirectory", Format::Pbrt, text(kPbrtHead + "Include \".\"\n"),
         "not a regular file"},
        {"PbrtIncludeCycle", Format::Pbrt, text(kPbrtHead + "Include \"inc.pbrt\"\n"),
         "Include cycle", "Include \"inc.pbrt\"\n"},
        {"PbrtIncludeSelf", Format::Pbrt, text(kPbrtHead + "Include \"case.pbrt\"\n"),
         "Include cycle"},
        {"PbrtIncludeMissing", Format::Pbrt, text(kPbrtHead + "Include \"missing.pbrt\"\n"),
         "missing.pbrt"},
        {"PbrtUnterminatedString", Format::Pbrt, text("Camera \"perspective"), "unterminated"},
        {"PbrtUnterminatedBracket", Format::Pbrt,
         text(kPbrtHead + "Shape \"sphere\" \"float radius\" [ 1 "), "]"},
        {"PbrtBinaryGarbage", Format::Pbrt, [] { return garbage(2048, 2); }, ""},
        {"PbrtHugeNumber", Format::Pbrt,
         text(kPbrtHead + "Shape \"sphere\" \"float radius\" 1e400\n"), "1e400"},
        {"PbrtNaN", Format::Pbrt, text(kPbrtHead + "Shape \"sphere\" \"float radius\" nan\n"),
         "nan"},
        {"PbrtWrongType", Format::Pbrt,
         text(kPbrtHead + "Shape \"sphere\" \"float radius\" \"big\"\n"), "radius"},
        {"PbrtNegativeResolution", Format::Pbrt,
         text("Camera \"perspective\"\nFilm \"rgb\" \"integer xresolution\" -8\nWorldBegin\n"),
         "xresolution"},
        {"PbrtTriangleIndexOutOfRange", Format::Pbrt,
         text(kPbrtHead + "Shape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] "
                          "\"integer indices\" [0 1 5]\n"),
         "vertex index 5 out of range"},
        {"PbrtAttributeEndUnbalanced", Format::Pbrt, text(kPbrtHead + "AttributeEnd\n"),
         "AttributeEnd"},
        {"PbrtObjectInstanceUndefined", Format::Pbrt, text(kPbrtHead + "ObjectInstance \"nope\"\n"),
         "undefined object \"nope\""},
        {"PbrtObjectInstanceNested", Format::Pbrt,
         text(kPbrtHead + "ObjectBegin \"a\" Shape \"sphere\" ObjectEnd\n"
                          "ObjectBegin \"b\" ObjectInstance \"a\" ObjectEnd\n"),
         "objects cannot be nested"},
        {"PbrtCoordinateBeyondTheLimit", Format::Pbrt,
         text(kPbrtHead + "Shape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1e22 0]\n"),
         ":5:22: \"P\": a vertex at (0, 1e+22, 0) is beyond ±1e17"},
        {"PbrtScaleBeyondTheLimit", Format::Pbrt,
         text(kPbrtHead + "Scale 1e15 1e15 1e15 Shape \"sphere\" \"float radius\" 1e5\n"),
         ":5:22: Shape \"sphere\": the sphere at (0, 0, 0) of radius 1e+20 is beyond ±1e17"},
        {"PbrtNested100000Brackets", Format::Pbrt,
         [] { return kPbrtHead + "Shape \"sphere\" \"float radius\" " + repeat("[", 100000); },
         "["},

        // PLY meshes.
        {"PlyEmpty", Format::Ply, text(""), "not a PLY file"},
        {"PlyDirectory", Format::Ply, text(""), "not a regular file", {}, true},
        {"PlyBinaryGarbage", Format::Ply, [] { return garbage(1024, 3); }, "not a PLY file"},
        {"PlyTruncatedHeader", Format::Ply, text("ply\nformat ascii 1.0\nelement vertex 3\n"),
         "truncated header"},
        {"PlyTruncatedData", Format::Ply, text(kPlyHeader + "0 0 0\n1 0 0\n"), "truncated data"},
        {"PlyNegativeCount", Format::Ply,
         text("ply\nformat ascii 1.0\nelement vertex -3\nend_header\n"), "non-negative integer"},
        {"PlyHugeCount", Format::Ply,
         text("ply\nformat binary_little_endian 1.0\nelement vertex 99999999999999999999\n"
              "property float x\nproperty float y\nproperty float z\nend_header\n"),
         "element count"},
        {"PlyHugeBinaryCount", Format::Ply,
         text("ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
              "property float x\nproperty float y\nproperty float z\nelement face 1\n"
              "property list uchar int vertex_indices\nend_header\n\x01\x02"),
         "truncated data"},
        {"PlyNaNVertex", Format::Ply, text(kPlyHeader + "0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n"),
         "finite"},
        {"PlyVertexBeyondTheLimit", Format::Ply,
         text(kPlyHeader + "0 0 0\n1e22 0 0\n0 1 0\n3 0 1 2\n"),
         "a vertex at (1e+22, 0, 0) is beyond ±1e17"},
        {"PlyIndexOutOfRange", Format::Ply, text(kPlyHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n"),
         "vertex index 9"},
        {"PlyNegativeListCount", Format::Ply,
         text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
              "property float z\nelement face 1\nproperty list char int vertex_indices\n"
              "end_header\n0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n"),
         "negative list count"},
        {"PlyWordForNumber", Format::Ply, text(kPlyHeader + "0 zero 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
         "is not a number"},

        // OBJ meshes and their MTL files.
        {"ObjEmpty", Format::Obj, text(""), "no triangles"},
        {"ObjDirectory", Format::Obj, text(""), "cannot open OBJ file", {}, true},
        {"ObjBinaryGarbage", Format::Obj, [] { return garbage(1024, 4); }, ""},
        {"ObjIndexOutOfRange", Format::Obj, text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"),
         "refers to vertex 9, but the file has 3 vertices"},
        {"ObjRelativeIndexBeforeStart", Format::Obj, text("v 0 0 0\nv 1 0 0\nf -1 -2 -3\n"),
         "refers to vertex"},
        {"ObjHugeIndex", Format::Obj, text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999\n"),
         "refers to vertex"},
        {"ObjHugeVertex", Format::Obj, text("v 1e39 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
         ":1: v coordinate '1e39' is not a finite number"},
        {"ObjVertexBeyondTheLimit", Format::Obj, text("v 0 0 0\nv -1e22 0 0\nv 0 1 0\nf 1 2 3\n"),
         ":2: v coordinate '-1e22' is beyond ±1e17"},
        {"ObjNanVertex", Format::Obj, text("v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n"),
         ":3: v coordinate 'nan' is not a finite number"},
        {"ObjWordForANormal", Format::Obj,
         text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 one\nf 1//1 2//1 3//1\n"),
         ":4: vn coordinate 'one' is not a finite number"},
        {"ObjZeroNormal", Format::Obj,
         text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nf 1//1 2//1 3//1\n"), "normal 1 is zero"},
        {"ObjNormalOutOfRange", Format::Obj,
         text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//4\n"), "refers to normal 4"},
        {"ObjOnlyLines", Format::Obj, text("v 0 0 0\nv 1 0 0\nl 1 2\n"), "no triangles"},
        {"ObjMtlBinaryGarbage", Format::Obj,
         text("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl x\nf 1 2 3 9\n"),
         "refers to vertex 9", garbage(512, 5)},

        // SPPM checkpoints.
        {"CheckpointEmpty", Format::Checkpoint, text(""), "not an SPPM checkpoint"},
        {"CheckpointDirectory", Format::Checkpoint, text(""), "it is a directory", {}, true},
        {"CheckpointBinaryGarbage", Format::Checkpoint, [] { return garbage(256, 6); },
         "not an SPPM checkpoint"},
        {"CheckpointOnlyMagic", Format::Checkpoint, text("PMSPPMCK"), "truncated SPPM checkpoint"},
        {"CheckpointTruncated", Format::Checkpoint,
         [] {
             std::string b = checkpointOf(2, 2);
             return b.substr(0, b.size() / 2);
         },
         "truncated SPPM checkpoint"},
        {"CheckpointFlippedByte", Format::Checkpoint,
         [] {
             std::string b = checkpointOf(2, 2);
             b[b.size() / 2] ^= 0x40;
             return b;
         },
         "checksum mismatch"},
        {"CheckpointOtherVersion", Format::Checkpoint,
         [] { return withField(checkpointOf(2, 2), kVersionAt, uint32_t{7}); },
         "SPPM checkpoint version 7"},
        {"CheckpointHugeString", Format::Checkpoint,
         [] { return withField(checkpointOf(2, 2), kScenePathLenAt, uint32_t{0xffffffffu}); },
         "fields overrun the file"},
        {"CheckpointHugeInputCount", Format::Checkpoint,
         [] { return withField(checkpointOf(2, 2), kInputsAt, uint32_t{0xffffffffu}); },
         "fields overrun the file"},
        {"CheckpointNegativeWidth", Format::Checkpoint,
         [] { return withField(checkpointOf(2, 2), kWidthAt, int32_t{-2}); },
         "state size or pass count"},
        {"CheckpointHugeImage", Format::Checkpoint,
         [] {
             std::string b = checkpointOf(2, 2);
             // Before the CRC: the (empty) guided-emission counts, 4 pixels' arrays, the
             // state's width, height and passes.
             const size_t stateAt = b.size() - 4 - 8 - 4 * (4 + 8 + 24 + 24) - 12;
             b = withField(b, kWidthAt, int32_t{2147483647});
             b = withField(b, kWidthAt + 4, int32_t{2147483647});
             b = withField(b, stateAt, int32_t{2147483647});
             return withField(b, stateAt + 4, int32_t{2147483647});
         },
         "fields overrun the file"},
        {"CheckpointTrailingBytes", Format::Checkpoint, [] { return checkpointOf(2, 2) + "xx"; },
         "bytes after its end"},
    };
    return cases;
}

class MalformedInput : public ::testing::TestWithParam<Malformed> {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("pm-malformed-" + std::to_string(getpid()) + "-" + GetParam().name);
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

TEST_P(MalformedInput, RefusedWithOneErrorNamingTheFile) {
    const Malformed& m = GetParam();
    const fs::path file = dir_ / (std::string("case") + extension(m.format));
    if (m.directory) {
        fs::create_directories(file);
    } else {
        writeFile(file, m.content());
    }
    if (!m.companion.empty())
        writeFile(dir_ / (m.format == Format::Obj ? "m.mtl" : "inc.pbrt"), m.companion);
    try {
        load(m.format, file);
        FAIL() << m.name << " was accepted";
    } catch (const pm::Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(file.filename().string()), std::string::npos) << what;
        EXPECT_NE(what.find(m.message), std::string::npos)
            << "expected '" << m.message << "' in: " << what;
    }
}

INSTANTIATE_TEST_SUITE_P(Corpus, MalformedInput, ::testing::ValuesIn(corpus()),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(MalformedInputCorpus, HasAtLeastFiftyCasesInEveryFormat) {
    EXPECT_GE(corpus().size(), 50u);
    for (Format f : {Format::Json, Format::Pbrt, Format::Ply, Format::Obj, Format::Checkpoint})
        EXPECT_GE(std::count_if(corpus().begin(), corpus().end(),
                                [f](const Malformed& m) { return m.format == f; }),
                  5);
}

// ---- Through the CLI binary: exit 1, one error naming the file, no output -------------------

struct CliCase {
    const char* name;
    const char* command;  ///< "render" or "resume"
    Format format;
    std::function<std::string()> content;
    const char* message;
};

void PrintTo(const CliCase& c, std::ostream* os) { *os << c.name; }

class MalformedCli : public ::testing::TestWithParam<CliCase> {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("pm-malformed-cli-" + std::to_string(getpid()) + "-" + GetParam().name);
        fs::remove_all(dir_);
        fs::create_directories(dir_ / "work");
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

TEST_P(MalformedCli, ExitsOneWithOneErrorAndNoOutput) {
    const CliCase& c = GetParam();
    const fs::path work = dir_ / "work";
    const std::string file = std::string("case") + extension(c.format);
    writeFile(work / file, c.content());
    const std::string args = std::string(c.command) + " " + file +
                             (std::string(c.command) == "render" ? " -q -o out.pfm" : " -q");
    const std::string cmd = "cd '" + work.string() + "' && '" + PM_CLI_PATH + "' " + args + " >'" +
                            (dir_ / "out.txt").string() + "' 2>'" + (dir_ / "err.txt").string() +
                            "'";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 1);
    const std::string err = readFile(dir_ / "err.txt");
    size_t errors = 0;
    for (size_t at = err.find("error:"); at != std::string::npos; at = err.find("error:", at + 1))
        ++errors;
    EXPECT_EQ(errors, 1u) << err;
    EXPECT_NE(err.find(file), std::string::npos) << err;
    EXPECT_NE(err.find(c.message), std::string::npos) << err;
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(work)) left.push_back(e.path().filename());
    EXPECT_EQ(left, std::vector<std::string>{file}) << "the run wrote files";
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, MalformedCli,
    ::testing::Values(
        CliCase{"JsonNested", "render", Format::Json,
                [] { return repeat("[", 100000) + repeat("]", 100000); }, "nested too deeply"},
        CliCase{"JsonGarbage", "render", Format::Json, [] { return garbage(4096, 7); },
                "invalid JSON"},
        // The two mutations of the shipped scene that aborted in Embree (exit 134).
        CliCase{"JsonCornellBoxShape1e22", "render", Format::Json,
                [] { return mutatedCornellBox("[-1, 0, -1]", "[1e22, 0, -1]"); },
                ":12:33: shapes[0].corner[0]: 1e+22 is beyond ±1e17"},
        CliCase{"JsonCornellBoxLight1e30", "render", Format::Json,
                [] { return mutatedCornellBox("[-0.25, 1.98, -0.25]", "[-0.25, 1e30, -0.25]"); },
                ":21:40: lights[0].corner[1]: 1e+30 is beyond ±1e17"},
        CliCase{
            "PbrtScaleBeyondTheLimit", "render", Format::Pbrt,
            [] { return kPbrtHead + "LightSource \"point\"\nScale 1e20 1 1 Shape \"sphere\"\n"; },
            ":6:16: Shape \"sphere\": the sphere at (0, 0, 0) of radius"},
        // Every coordinate within the limit, but Embree inverts the instance's transform in
        // single precision (here to NaN), and carries the rays into its space (here 1e19 out):
        // refused when the scene is built, at the instance.
        CliCase{"JsonInstanceScaleEmbreeCannotInvert", "render", Format::Json,
                [] {
                    return sceneWith(R"([{"type": "instance", "object": "big",
                                          "transform": [{"scale": 1e-16}]}])")
                        .insert(1, R"("objects": {"big": [{"type": "sphere", "center": [0,0,0],
                                       "radius": 1e16, "material": "m"}]}, )");
                },
                "instance 0 (object 'big'): its transform scales volumes by 1e-48"},
        CliCase{"PbrtInstanceShrinksALargeObject", "render", Format::Pbrt,
                [] {
                    return "LookAt 0 0 1e7  0 0 0  0 1 0\nCamera \"perspective\"\nWorldBegin\n"
                           "LightSource \"point\"\n"
                           "ObjectBegin \"big\" Shape \"sphere\" \"float radius\" 1e12 ObjectEnd\n"
                           "Scale 1e-12 1e-12 1e-12 ObjectInstance \"big\"\n";
                },
                ":6:25: instance 0 (object 'big'): its transform shrinks the object so much"},
        CliCase{"PbrtSelfInclude", "render", Format::Pbrt,
                [] { return kPbrtHead + "Include \"case.pbrt\"\n"; }, "Include cycle"},
        CliCase{"CheckpointTruncated", "resume", Format::Checkpoint,
                [] { return checkpointOf(2, 2).substr(0, 30); }, "truncated SPPM checkpoint"},
        CliCase{"CheckpointFlipped", "resume", Format::Checkpoint,
                [] {
                    std::string b = checkpointOf(2, 2);
                    b[40] ^= 1;
                    return b;
                },
                "checksum mismatch"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
