#include "io/checkpoint.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/file_bytes.h"

namespace pm {
namespace {

static_assert(std::endian::native == std::endian::little, "checkpoints are little-endian");

constexpr char kMagic[8] = {'P', 'M', 'S', 'P', 'P', 'M', 'C', 'K'};
constexpr uint32_t kVersion = 3;  // 3: guided emission's credit; 2: every scene input's hash
/// magic, version, total size; the CRC-32 of everything before it ends the file.
constexpr size_t kHeaderBytes = sizeof kMagic + 4 + 8;

class Writer {
  public:
    template <typename T>
    void put(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        const char* p = reinterpret_cast<const char*>(&v);
        bytes.append(p, sizeof v);
    }
    void put(const std::string& s) {
        put(static_cast<uint32_t>(s.size()));
        bytes += s;
    }
    template <typename T>
    void putAll(const std::vector<T>& v) {
        if (v.empty()) return;  // data() may be null
        const char* p = reinterpret_cast<const char*>(v.data());
        bytes.append(p, v.size() * sizeof(T));
    }
    std::string bytes;
};

class Reader {
  public:
    Reader(const std::filesystem::path& path, std::string_view bytes)
        : path_(path), bytes_(bytes) {}
    template <typename T>
    T get() {
        T v;
        std::memcpy(&v, take(sizeof v), sizeof v);
        return v;
    }
    std::string getString() {
        auto n = get<uint32_t>();
        return std::string(take(n), n);
    }
    template <typename T>
    void getAll(std::vector<T>& v, size_t n) {
        if (n > (bytes_.size() - at_) / sizeof(T)) fail();
        v.resize(n);
        if (n > 0) std::memcpy(v.data(), take(n * sizeof(T)), n * sizeof(T));
    }
    bool done() const { return at_ == bytes_.size(); }

  private:
    const char* take(size_t n) {
        if (n > bytes_.size() - at_) fail();
        const char* p = bytes_.data() + at_;
        at_ += n;
        return p;
    }
    // The checksum matched, so a layout error means a writer of another layout.
    [[noreturn]] void fail() const {
        throw Error(FileLoc{path_.string()}, "malformed SPPM checkpoint (fields overrun the file)");
    }
    const std::filesystem::path& path_;
    std::string_view bytes_;
    size_t at_ = 0;
};

}  // namespace

SppmCheckpointSettings SppmCheckpointSettings::of(const CameraDesc& camera, const RenderSettings& r,
                                                  float initialRadius, int targetPasses,
                                                  double targetSeconds) {
    SppmCheckpointSettings s;
    s.width = camera.width;
    s.height = camera.height;
    s.seed = r.seed;
    s.maxDepth = r.maxDepth;
    s.projectionMaps = r.projectionMaps;
    s.projectionResolution = r.projectionResolution;
    s.photonsPerPass = r.photonsPerPass;
    s.alpha = r.alpha;
    s.initialRadius = initialRadius;
    s.targetPasses = targetPasses;
    s.targetSeconds = targetSeconds;
    s.exposure = r.exposure;
    s.guideEmission = r.guidesEmission(Integrator::Sppm);
    return s;
}

void SppmCheckpointSettings::applyTo(SceneDescription& desc) const {
    RenderSettings& r = desc.render;
    desc.camera.width = width;
    desc.camera.height = height;
    r.integrator = Integrator::Sppm;
    r.seed = seed;
    r.maxDepth = maxDepth;
    r.projectionMaps = projectionMaps;
    r.projectionResolution = projectionResolution;
    r.photonsPerPass = photonsPerPass;
    r.alpha = alpha;
    r.initialRadius = initialRadius;
    r.passes = targetPasses;
    r.exposure = exposure;
    r.guideEmission = guideEmission;
}

uint64_t fnv1a64(std::string_view bytes) {
    uint64_t h = 0xcbf29ce484222325ULL;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 0x100000001b3ULL;
    }
    return h;
}

uint32_t crc32(std::string_view bytes) {
    static const std::array<uint32_t, 256> table = [] {
        std::array<uint32_t, 256> t{};
        for (uint32_t i = 0; i < 256; ++i) {
            uint32_t c = i;
            for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[i] = c;
        }
        return t;
    }();
    uint32_t c = 0xffffffffu;
    for (unsigned char b : bytes) c = table[(c ^ b) & 0xff] ^ (c >> 8);
    return c ^ 0xffffffffu;
}

std::vector<SceneInput> hashSceneInputs(const std::vector<std::filesystem::path>& files) {
    std::vector<SceneInput> inputs;
    for (const std::filesystem::path& file : files) {
        const std::string path = std::filesystem::absolute(file).lexically_normal().string();
        inputs.push_back({path, fnv1a64(readFileBytes(file))});
    }
    return inputs;
}

void checkSceneInputs(const std::filesystem::path& checkpoint,
                      const std::vector<SceneInput>& recorded, const std::vector<SceneInput>& now) {
    auto refuse = [&](const std::string& why) {
        throw Error(FileLoc{checkpoint.string()},
                    "was written for another scene: " + why + "; not resuming");
    };
    for (size_t i = 0; i < std::max(recorded.size(), now.size()); ++i) {
        if (i == now.size()) refuse("the scene no longer reads " + recorded[i].path);
        if (i == recorded.size()) refuse("the scene now also reads " + now[i].path);
        if (recorded[i].path != now[i].path)
            refuse("the scene now reads " + now[i].path + " where it read " + recorded[i].path);
        if (recorded[i].hash != now[i].hash) refuse(now[i].path + " has changed since");
    }
}

void writeCheckpoint(const std::filesystem::path& path, const SppmCheckpoint& checkpoint) {
    const SppmState& st = checkpoint.state;
    const SppmCheckpointSettings& s = checkpoint.settings;
    Writer w;
    w.bytes.append(kMagic, sizeof kMagic);
    w.put(kVersion);
    w.put(uint64_t{0});  // total size, set below
    w.put(checkpoint.scenePath);
    w.put(static_cast<uint32_t>(checkpoint.inputs.size()));
    for (const SceneInput& in : checkpoint.inputs) {
        w.put(in.path);
        w.put(in.hash);
    }
    w.put(checkpoint.output);
    w.put(s.width);
    w.put(s.height);
    w.put(s.seed);
    w.put(s.maxDepth);
    w.put(static_cast<uint8_t>(s.projectionMaps));
    w.put(s.projectionResolution);
    w.put(s.photonsPerPass);
    w.put(s.alpha);
    w.put(s.initialRadius);
    w.put(s.targetPasses);
    w.put(s.targetSeconds);
    w.put(s.exposure);
    w.put(static_cast<uint8_t>(s.guideEmission));
    w.put(st.width);
    w.put(st.height);
    w.put(st.pass);
    w.putAll(st.radius);
    w.putAll(st.count);
    w.putAll(st.flux);
    w.putAll(st.direct);
    w.put(static_cast<uint64_t>(st.emissionVisible.size()));
    w.putAll(st.emissionVisible);
    w.putAll(st.emissionPhotons);
    const uint64_t total = w.bytes.size() + 4;
    std::memcpy(w.bytes.data() + sizeof kMagic + 4, &total, sizeof total);
    w.put(crc32(w.bytes));
    writeFileAtomically(path, w.bytes);
}

SppmCheckpoint readCheckpoint(const std::filesystem::path& path) {
    const FileLoc where{path.string()};
    // A directory opens as a stream that reads nothing, which would pass for an empty file.
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw Error(where, "cannot open the checkpoint: it is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(where, "cannot open the checkpoint");
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw Error(where, "cannot read the checkpoint");
    if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
        throw Error(where, "not an SPPM checkpoint (no PMSPPMCK magic)");
    if (bytes.size() < kHeaderBytes + 4)
        throw Error(where, "truncated SPPM checkpoint (" + std::to_string(bytes.size()) +
                               " bytes, shorter than its header)");
    uint32_t version;
    uint64_t total;
    std::memcpy(&version, bytes.data() + sizeof kMagic, 4);
    std::memcpy(&total, bytes.data() + sizeof kMagic + 4, 8);
    if (version != kVersion)
        throw Error(where, "SPPM checkpoint version " + std::to_string(version) +
                               ", this photonmap reads version " + std::to_string(kVersion));
    if (bytes.size() < total)
        throw Error(where, "truncated SPPM checkpoint (" + std::to_string(bytes.size()) + " of " +
                               std::to_string(total) + " bytes)");
    if (bytes.size() > total)
        throw Error(where, "corrupted SPPM checkpoint (" + std::to_string(bytes.size() - total) +
                               " bytes after its end)");
    uint32_t stored;
    std::memcpy(&stored, bytes.data() + bytes.size() - 4, 4);
    const std::string_view body(bytes.data(), bytes.size() - 4);
    if (crc32(body) != stored) throw Error(where, "corrupted SPPM checkpoint (checksum mismatch)");

    Reader r(path, body.substr(kHeaderBytes));
    SppmCheckpoint ck;
    ck.scenePath = r.getString();
    // A count larger than the file holds fails in take() once the bytes run out (each input
    // takes at least 12).
    for (auto n = r.get<uint32_t>(); n > 0; --n) {
        SceneInput& in = ck.inputs.emplace_back();
        in.path = r.getString();
        in.hash = r.get<uint64_t>();
    }
    ck.output = r.getString();
    SppmCheckpointSettings& s = ck.settings;
    s.width = r.get<int>();
    s.height = r.get<int>();
    s.seed = r.get<uint64_t>();
    s.maxDepth = r.get<int>();
    s.projectionMaps = r.get<uint8_t>() != 0;
    s.projectionResolution = r.get<int>();
    s.photonsPerPass = r.get<int64_t>();
    s.alpha = r.get<float>();
    s.initialRadius = r.get<float>();
    s.targetPasses = r.get<int>();
    s.targetSeconds = r.get<double>();
    s.exposure = r.get<float>();
    s.guideEmission = r.get<uint8_t>() != 0;
    SppmState& st = ck.state;
    st.width = r.get<int>();
    st.height = r.get<int>();
    st.pass = r.get<int>();
    if (st.width != s.width || st.height != s.height || st.width < 1 || st.height < 1 ||
        st.pass < 0)
        throw Error(where, "malformed SPPM checkpoint (state size or pass count)");
    const size_t n = static_cast<size_t>(st.width) * static_cast<size_t>(st.height);
    r.getAll(st.radius, n);
    r.getAll(st.count, n);
    r.getAll(st.flux, n);
    r.getAll(st.direct, n);
    // A count beyond the bytes left fails in getAll.
    const auto cells = static_cast<size_t>(r.get<uint64_t>());
    r.getAll(st.emissionVisible, cells);
    r.getAll(st.emissionPhotons, cells);
    if (!r.done()) throw Error(where, "malformed SPPM checkpoint (bytes after the state)");
    return ck;
}

}  // namespace pm
