#include "render/memory_estimate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/peak_memory.h"
#include "photon/irradiance_map.h"
#include "photon/photon.h"
#include "render/sppm.h"
#include "scene/scene.h"

namespace pm {

std::string formatBytes(double bytes) {
    const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
    int u = 0;
    while (bytes >= 1000 && u < 6) {
        bytes /= 1000;
        ++u;
    }
    char text[32];
    std::snprintf(text, sizeof text, u == 0 ? "%.0f %s" : "%.3g %s", bytes, units[u]);
    return text;
}

MemoryEstimate estimateMemory(const Scene& scene) {
    const RenderSettings& s = scene.settings();
    const double pixels = static_cast<double>(scene.camera().width()) * scene.camera().height();
    std::vector<std::pair<std::string, double>> parts;
    // The image, and as much again for encoding it on output.
    parts.emplace_back("image", pixels * sizeof(RGB) * 2);
    if (s.integrator == Integrator::PhotonMap) {
        // Photons are stored at diffuse and glossy hits; a path makes about 1 / (1 − a) of
        // them when every surface it meets reflects a diffusely (mirrors and glass lengthen a
        // path without storing).
        float albedo = 0;
        for (const Material& m : scene.materials())
            albedo = std::max(albedo, m.storingAlbedoBound(scene.materials()));
        const double storesPerPath =
            std::min(1.0 / (1.0 - std::min(albedo, 0.95f)), static_cast<double>(s.maxDepth));
        // 32 B per photon and up to one node (8 B) per 8 photons.
        const double perPhoton = sizeof(Photon) + 1.0;
        const double global = static_cast<double>(s.photons) * storesPerPath;
        parts.emplace_back("global photons", global * perPhoton);
        if (s.mode == RenderMode::Full) {
            parts.emplace_back("caustic photons",
                               static_cast<double>(s.causticPhotons) * perPhoton);
            // A site per 4th global photon during tracing, then a 32-byte point each.
            if (s.precomputeIrradiance && s.gatherRaysPerHit() > 0)
                parts.emplace_back("precomputed irradiance",
                                   global / 4 * (sizeof(SurfacePoint) + sizeof(Photon) + 1.0));
        }
    } else if (s.integrator == Integrator::Sppm) {
        parts.emplace_back("SPPM pixel state", pixels * static_cast<double>(sppmBytesPerPixel()));
        // The pass's deposits (flux and count, 4 × int64 per pixel) and their sum over ranks.
        parts.emplace_back("SPPM deposits", pixels * 2 * 4 * sizeof(int64_t));
    }
    // The textures' images, each shared image once (the MIP pyramid included).
    if (const size_t bytes = scene.textures().imageBytes(); bytes > 0)
        parts.emplace_back("texture images", static_cast<double>(bytes));
    MemoryEstimate e;
    std::sort(parts.begin(), parts.end(),
              [](const auto& a, const auto& b) { return a.second > b.second; });
    double total = 0;
    for (const auto& [name, bytes] : parts) {
        total += bytes;
        if (bytes >= 0.01 * parts.front().second)
            e.breakdown += (e.breakdown.empty() ? "" : ", ") + name + " " + formatBytes(bytes);
    }
    e.bytes = total >= 1.8e19 ? UINT64_MAX : static_cast<uint64_t>(total);
    return e;
}

void checkMemory(const Scene& scene, uint64_t limitBytes) {
    const bool machine = limitBytes == 0;
    if (machine) limitBytes = availableMemoryBytes();
    if (limitBytes == 0) return;  // the system cannot tell: nothing to check against
    MemoryEstimate e = estimateMemory(scene);
    if (e.bytes <= limitBytes) return;
    throw Error(FileLoc{scene.source(), 0, 0},
                "this render needs an estimated " + formatBytes(static_cast<double>(e.bytes)) +
                    " of memory (" + e.breakdown + "), more than the " +
                    formatBytes(static_cast<double>(limitBytes)) +
                    (machine ? " this machine has available" : " allowed by --max-memory") +
                    ": lower --photons / --caustic-photons (or the image size), or " +
                    (machine ? "pass --max-memory to override the check" : "raise --max-memory"));
}

}  // namespace pm
