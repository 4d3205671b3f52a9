// Render parameters: read from the scene's "render" block, overridden by the command line.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>

#include "scene/pixel_filter.h"

namespace pm {

/// How a radiance estimate weighs photons by their distance within the disc (photon/
/// radiance_estimate.h).
enum class EstimateFilter {
    Box,   ///< every photon weighs 1 (eq. 7 as it stands)
    Cone,  ///< Jensen: w_p = 1 − d_p / (k r), normalised by 1 − 2/(3k)
    Gaussian,  ///< Jensen (after Pavicic): w_p = α [1 − (1 − e^{−β d²/2r²}) / (1 − e^{−β})]
};

enum class RenderMode {
    Photons,  ///< global map seen directly at the first diffuse hit
    Full,     ///< Jensen's two passes: direct + specular + caustic map + final gathering
};

/// How the photon mapper's camera rays take in-scattered light from the volume photon map
/// (docs/media.md).
enum class VolumeEstimate {
    Collision,  ///< the 3-D density estimate at one real collision per ray (the default)
    Beam,       ///< the beam radiance estimate along the whole ray (Jarosz et al. 2008)
};

/// The camera pass's estimator of radiance (render/renderer.h).
enum class Integrator {
    PhotonMap,  ///< Jensen's photon mapper (the maps, then `mode`)
    Path,       ///< the unbiased reference path tracer; traces no photons
    Light,      ///< the light tracer: photons splatted into the camera (render/light_tracer.h)
    Sppm,       ///< stochastic progressive photon mapping (render/sppm.h); builds no maps
};

struct RenderSettings {
    int64_t photons = 200000;         ///< photons emitted for the global map
    int64_t causticPhotons = 100000;  ///< photons emitted toward specular objects, caustic map
    int k = 100;                      ///< photons per radiance estimate
    float maxRadius = 0.1f;           ///< largest search radius of an estimate (scene units)
    int spp = 4;                      ///< jittered camera samples per pixel
    /// How camera samples make pixels (scene/pixel_filter.h): box for JSON scenes, pbrt-v4's
    /// Gaussian (radius 1.5, σ 0.5) unless a pbrt file says otherwise.
    PixelFilterDesc filter;
    /// Final-gathering rays per diffuse camera hit; unset: gatherRaysPerHit()'s default.
    std::optional<int> gatherRays;
    /// Diffuse or glossy vertices a final-gather ray path-traces before it looks the global
    /// map up (render/final_gather.h); 0: at its first hit, as Jensen.
    int gatherBounces = 0;
    /// SPPM by default: the lowest error at equal time on Bitterli's scenes (docs/performance.md).
    Integrator integrator = Integrator::Sppm;
    RenderMode mode = RenderMode::Full;
    bool projectionMaps = true;
    int projectionResolution = 64;  ///< cells per side of each projection map
    /// The most scattering events (surface or medium) on a path, pbrt-v4's maxdepth, in every
    /// integrator: the photon mapper and SPPM count the camera's events and each photon's
    /// (Photon::depth) together. Photons it ends are counted.
    int maxDepth = 64;
    uint64_t seed = 0;
    /// Refuse a render whose estimated memory exceeds this (bytes); 0: what the machine has
    /// available (render/memory_estimate.h).
    uint64_t maxMemoryBytes = 0;
    float exposure = 0.0f;  ///< stops applied before PNG encoding
    /// The caustic map's own estimate, sharper than the global one: its photon count and
    /// search radius (unset: k / 2 and max_radius / 4, chosen against the path tracer on the
    /// Cornell box: docs/accuracy.md) and its filter.
    std::optional<int> causticK;
    std::optional<float> causticMaxRadius;
    EstimateFilter causticFilter = EstimateFilter::Cone;
    /// Final gathering looks up irradiance precomputed at every 4th global photon
    /// (Christensen 1999) instead of estimating at each gather ray.
    bool precomputeIrradiance = true;
    /// Radius-limited estimates at surfaces divide by the part of their disc that the surface
    /// covers (photon/disc_coverage.h): no dark rims at edges and thin objects.
    bool discCoverage = true;
    /// Final-gather rays importance-sampled from the nearby photons' directions (Jensen 1995).
    bool gatherImportance = false;
    VolumeEstimate volumeEstimate = VolumeEstimate::Collision;
    /// Importance-driven emission (photon/emission_pilot.h): a pilot of photons finds which
    /// cells of each light's emission reach what the camera sees; the pass emits through them.
    /// SPPM guides each pass by the photons of the passes before it (render/sppm.h). Unset:
    /// guidesEmission()'s default.
    std::optional<bool> guideEmission;
    /// Passes to render: SPPM's (render/sppm.h) or, for the other integrators, those of the
    /// progressive renderer (render/progressive.h), averaged. Unset: passCount().
    std::optional<int> passes;
    /// Stochastic progressive photon mapping: photons emitted per pass, the first search radius
    /// (unset: sppmDefaultRadius); the fraction α of new photons kept, which also sets the
    /// progressive photon mapper's radius schedule (progressiveRadiusScale).
    int64_t photonsPerPass = 100000;
    std::optional<float> initialRadius;
    float alpha = 2.0f / 3.0f;

    /// SPPM's passes when `passes` is unset: a pbrt file's `Integrator "sppm"` iterations, which
    /// are SPPM's alone (the file rendered with --integrator path stays one pass).
    std::optional<int> sppmPasses;

    /// Whether `by` (SPPM, or the photon mapper's maps) emits photons where the camera looks:
    /// `guideEmission`, else on for SPPM (measured no worse on Bitterli's scenes, and 2× better
    /// on classroom: docs/sppm.md) and off for the photon mapper, whose one pilot per render is
    /// not yet (docs/rendering.md).
    bool guidesEmission(Integrator by) const {
        return guideEmission.value_or(by == Integrator::Sppm);
    }

    /// The passes to render: `passes`, else sppmPasses (64 unset) for SPPM and one image for
    /// the others.
    /// gatherRays, or where unset 64 up to 8 spp and 512 / spp above (at least 1): a scene
    /// file's pixelsamples are a path tracer's budget, and at 64 gather rays each they made the
    /// photon mapper's default render 8 times as long as at 8 spp.
    int gatherRaysPerHit() const {
        constexpr int kGatherRaysPerPixel = 512;
        return gatherRays.value_or(std::clamp(kGatherRaysPerPixel / std::max(spp, 1), 1, 64));
    }
    int passCount() const {
        return passes.value_or(integrator == Integrator::Sppm ? sppmPasses.value_or(64) : 1);
    }
};

}  // namespace pm
