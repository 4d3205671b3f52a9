// photonmap.trace_photons and the photon maps as numpy arrays: positions and powers are views
// of the maps' own photon records (no copy), directions and normals decoded copies (stored
// octahedral, photon/photon.h); estimate() and nearest() query the kd-tree for many points in
// parallel with the GIL released. docs/python.md.
#include <pybind11/stl.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>

#include "bindings.h"
#include "core/parallel.h"
#include "io/stats_json.h"
#include "photon/radiance_estimate.h"
#include "render/photon_integrator.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace pm::python {
namespace {

/// A trace's scene and maps, shared by the maps' Python objects and every array viewing them.
struct Traced {
    Traced(SceneDescription desc) : scene(std::move(desc)) {}
    Scene scene;
    PhotonMaps maps;
    Stats stats;
};

/// photonmap.PhotonMap: one of the maps, with the estimate the renderer makes of it.
struct MapHandle {
    std::shared_ptr<const Traced> traced;
    const PhotonMap* map;
    EstimateOptions defaults;
    const char* name;
};

constexpr auto kFloat = static_cast<py::ssize_t>(sizeof(float));
constexpr auto kPhoton = static_cast<py::ssize_t>(sizeof(Photon));

/// Byte offset of a public field in a photon record (Photon has private fields, so offsetof is
/// only conditionally supported).
template <class T>
size_t fieldOffset(T Photon::*field) {
    const Photon probe;
    return static_cast<size_t>(reinterpret_cast<const std::byte*>(&(probe.*field)) -
                               reinterpret_cast<const std::byte*>(&probe));
}

/// The N × 3 float32 columns at byte `offset` of every photon record: a read-only view that
/// keeps `owner` (the map's Python object) alive.
py::array_t<float> photonColumn(const MapHandle& m, py::handle owner, size_t offset) {
    const auto n = static_cast<py::ssize_t>(m.map->size());
    const auto* base = reinterpret_cast<const std::byte*>(m.map->photons().data());
    py::array_t<float> a({n, py::ssize_t{3}}, {kPhoton, kFloat},
                         reinterpret_cast<const float*>(base + offset), owner);
    py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return a;
}

/// Decoded unit vectors, one per photon (a copy: they are stored in 4 bytes each).
template <class Get>
py::array_t<float> decoded(const MapHandle& m, Get&& get) {
    const size_t n = m.map->size();
    py::array_t<float> a({static_cast<py::ssize_t>(n), py::ssize_t{3}});
    float* out = a.mutable_data();
    {
        const py::gil_scoped_release released;
        parallelFor(n, [&](size_t i) {
            const Vec3 v = get((*m.map)[i]);
            out[3 * i] = v.x;
            out[3 * i + 1] = v.y;
            out[3 * i + 2] = v.z;
        });
    }
    return a;
}

using Points = py::array_t<float, py::array::c_style | py::array::forcecast>;

std::string shapeText(const py::array& a) {
    std::string s;
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return "(" + s + (a.ndim() == 1 ? ",)" : ")");
}

/// An M × 3 array of floating-point numbers (converted to float32), else TypeError (not an
/// array of floats) or ValueError (another shape) naming `argument`.
Points points(const py::handle& value, const char* argument, py::ssize_t rows = -1) {
    if (!py::isinstance<py::array>(value))
        throw py::type_error(std::string(argument) + " must be a numpy array, not " +
                             std::string(py::str(value.get_type().attr("__name__"))));
    const auto a = py::reinterpret_borrow<py::array>(value);
    if (a.dtype().kind() != 'f')
        throw py::type_error(std::string(argument) + " must be an array of floats, not " +
                             std::string(py::str(a.dtype())));
    if (a.ndim() != 2 || a.shape(1) != 3 || (rows >= 0 && a.shape(0) != rows))
        throw py::value_error(std::string(argument) + " must have shape (" +
                              (rows >= 0 ? std::to_string(rows) : std::string("M")) + ", 3), not " +
                              shapeText(a));
    return Points::ensure(value);
}

Vec3 row(const float* p, size_t i) { return {p[3 * i], p[3 * i + 1], p[3 * i + 2]}; }

EstimateFilter filterNamed(const std::string& name) {
    if (name == "box") return EstimateFilter::Box;
    if (name == "cone") return EstimateFilter::Cone;
    if (name == "gaussian") return EstimateFilter::Gaussian;
    throw py::value_error("filter: '" + name + "' is not one of box, cone, gaussian");
}

py::array_t<float> estimate(const MapHandle& m, const py::handle& pointsArg,
                            const py::handle& normalsArg, std::optional<int> k,
                            std::optional<float> maxRadius, std::optional<std::string> filter,
                            std::optional<float> maxPlaneDistance) {
    const Points x = points(pointsArg, "points");
    const Points n = points(normalsArg, "normals", x.shape(0));
    EstimateOptions o = m.defaults;
    if (k) {
        if (*k < 1) throw py::value_error("k: must be >= 1, got " + std::to_string(*k));
        o.photonCount = static_cast<uint32_t>(*k);
    }
    if (maxRadius) {
        if (!(*maxRadius > 0)) throw py::value_error("max_radius: must be > 0");
        o.maxRadius = *maxRadius;
        // The renderer's plane test scales with the radius (render/photon_integrator.cpp).
        o.maxPlaneDistance = m.defaults.maxPlaneDistance / m.defaults.maxRadius * *maxRadius;
    }
    if (maxPlaneDistance) {
        if (!(*maxPlaneDistance > 0)) throw py::value_error("max_plane_distance: must be > 0");
        o.maxPlaneDistance = *maxPlaneDistance;
    }
    if (filter) o.filter = filterNamed(*filter);
    const auto count = static_cast<size_t>(x.shape(0));
    const float* px = x.data();
    const float* pn = n.data();
    for (size_t i = 0; i < count; ++i)
        if (!(lengthSquared(row(pn, i)) > 0))
            throw py::value_error("normals[" + std::to_string(i) + "] is not a direction");
    py::array_t<float> out({static_cast<py::ssize_t>(count), py::ssize_t{3}});
    float* po = out.mutable_data();
    {
        const py::gil_scoped_release released;
        parallelForRanges(count, 256, [&](size_t begin, size_t end) {
            EstimateScratch scratch;
            for (size_t i = begin; i < end; ++i) {
                // f_r = 1: the flux density Σ ΔΦ_p w_p / (N π r²) of eq. 7.
                const RGB e = estimateRadiance(*m.map, row(px, i), normalize(row(pn, i)), o,
                                               scratch, [](Vec3) { return RGB(1.0f); });
                po[3 * i] = e.r;
                po[3 * i + 1] = e.g;
                po[3 * i + 2] = e.b;
            }
        });
    }
    return out;
}

py::tuple nearest(const MapHandle& m, const py::handle& pointsArg, int k, float maxRadius) {
    const Points x = points(pointsArg, "points");
    if (k < 1) throw py::value_error("k: must be >= 1, got " + std::to_string(k));
    if (!(maxRadius > 0)) throw py::value_error("max_radius: must be > 0");
    const auto count = static_cast<size_t>(x.shape(0));
    const auto kk = static_cast<size_t>(k);
    py::array_t<int64_t> indices({static_cast<py::ssize_t>(count), static_cast<py::ssize_t>(k)});
    py::array_t<float> distances({static_cast<py::ssize_t>(count), static_cast<py::ssize_t>(k)});
    int64_t* pi = indices.mutable_data();
    float* pd = distances.mutable_data();
    const float* px = x.data();
    {
        const py::gil_scoped_release released;
        parallelForRanges(count, 256, [&](size_t begin, size_t end) {
            std::vector<PhotonNeighbor> buffer(kk);
            for (size_t i = begin; i < end; ++i) {
                const KNearestResult r =
                    m.map->kNearest(row(px, i), static_cast<uint32_t>(k), maxRadius, buffer);
                std::vector<PhotonNeighbor> found(r.neighbors.begin(), r.neighbors.end());
                std::sort(found.begin(), found.end(), [](PhotonNeighbor a, PhotonNeighbor b) {
                    return a.distance2 < b.distance2 ||
                           (a.distance2 == b.distance2 && a.index < b.index);
                });
                for (size_t j = 0; j < kk; ++j) {
                    const bool has = j < found.size();
                    pi[i * kk + j] = has ? static_cast<int64_t>(found[j].index) : int64_t{-1};
                    pd[i * kk + j] = has ? std::sqrt(found[j].distance2)
                                         : std::numeric_limits<float>::infinity();
                }
            }
        });
    }
    return py::make_tuple(indices, distances);
}

py::object tracePhotons(const SceneHandle& scene, const py::kwargs& kwargs) {
    const RenderOverrides o = overridesFrom(kwargs, "trace_photons");
    SceneDescription desc = withOverrides(scene, o);
    desc.render.integrator = Integrator::PhotonMap;
    desc.render.precomputeIrradiance = false;  // not exposed: no need to compute it
    auto traced = std::make_shared<Traced>(std::move(desc));
    std::atomic<bool> cancel{false};  // tracing has no stopping point: it runs to the end
    runInterruptibly(
        [&] {
            std::optional<tbb::global_control> threads;
            if (o.threads)
                threads.emplace(tbb::global_control::max_allowed_parallelism, *o.threads);
            traced->maps = buildPhotonMaps(traced->scene, traced->stats);
        },
        cancel, {});
    const RenderSettings& s = traced->scene.settings();
    auto handle = [&](const PhotonMap& map, EstimateOptions options, const char* name) {
        return MapHandle{traced, &map, options, name};
    };
    py::dict result;
    result["global_map"] = handle(traced->maps.global, globalEstimateOptions(s), "global");
    result["caustic_map"] = handle(traced->maps.caustic, causticEstimateOptions(s), "caustic");
    result["volume_map"] = handle(traced->maps.volume, globalEstimateOptions(s), "volume");
    result["stats"] = py::module_::import("json").attr("loads")(statsToJson(traced->stats).dump());
    return py::module_::import("types").attr("SimpleNamespace")(**result);
}

}  // namespace

void bindPhotonMaps(py::module_& m) {
    py::class_<MapHandle>(m, "PhotonMap",
                          "One photon map of trace_photons(): its photons in the kd-tree's order "
                          "(the indices nearest() returns), and the renderer's estimate of it.")
        .def("__len__", [](const MapHandle& h) { return h.map->size(); })
        .def_property_readonly("name", [](const MapHandle& h) { return h.name; })
        .def_property_readonly(
            "positions",
            [](py::object self) {
                return photonColumn(self.cast<const MapHandle&>(), self,
                                    fieldOffset(&Photon::position));
            },
            "float32 N x 3: where each photon landed. A read-only view of the map (strides 32, "
            "4 bytes: no copy); it keeps the map alive.")
        .def_property_readonly(
            "powers",
            [](py::object self) {
                return photonColumn(self.cast<const MapHandle&>(), self,
                                    fieldOffset(&Photon::power));
            },
            "float32 N x 3: each photon's flux ΔΦ_p in W per channel (the 1/n_e of eq. 1 "
            "included). A read-only view of the map, no copy.")
        .def_property_readonly(
            "directions",
            [](const MapHandle& h) {
                return decoded(h, [](const Photon& p) { return p.direction(); });
            },
            "float32 N x 3: unit vectors toward where each photon came from (w_p of eq. 6). A "
            "copy: stored in 4 bytes per photon (octahedral), decoded on each access.")
        .def_property_readonly(
            "normals",
            [](const MapHandle& h) {
                return decoded(h, [](const Photon& p) { return p.normal(); });
            },
            "float32 N x 3: the unit surface normal at each photon, on the side it arrived. A "
            "decoded copy, like directions.")
        .def_property_readonly(
            "depths",
            [](const MapHandle& h) {
                const size_t n = h.map->size();
                py::array_t<uint8_t> a(static_cast<py::ssize_t>(n));
                uint8_t* out = a.mutable_data();
                for (size_t i = 0; i < n; ++i) out[i] = static_cast<uint8_t>((*h.map)[i].depth());
                return a;
            },
            "uint8 N: the scattering events on each photon's path, the one it is stored at "
            "included (1: straight from the light; at most 255). A copy.")
        .def("estimate", &estimate, py::arg("points"), py::arg("normals"), py::kw_only(),
             py::arg("k") = py::none(), py::arg("max_radius") = py::none(),
             py::arg("filter") = py::none(), py::arg("max_plane_distance") = py::none(),
             R"(estimate(points, normals, *, k=None, max_radius=None, filter=None,
         max_plane_distance=None) -> numpy.ndarray

The photon density estimate of Jensen's eqs. 6-7 with f_r = 1 at each of M points (float
arrays M x 3; normals need not be unit): E = sum_p w_p dPhi_p / (N pi r^2), in W/m^2 per
channel, over the k nearest photons within max_radius that arrived on the normal's side and
lie on the point's surface (within max_plane_distance of its tangent plane, normals within
60 degrees). A Lambertian surface of albedo rho reflects L = rho E / pi. Unset arguments are the
renderer's for this map (k and max_radius of the scene, the caustic map's own; filter box for the
global map, the scene's caustic filter for the caustic map). In parallel, the GIL released.
Returns float32 M x 3. TypeError or ValueError name a wrong argument.)")
        .def("nearest", &nearest, py::arg("points"), py::arg("k"), py::kw_only(),
             py::arg("max_radius") = std::numeric_limits<float>::infinity(),
             "nearest(points, k, *, max_radius=inf) -> (indices, distances): the k photons "
             "nearest to each of M points (M x 3 floats), nearest first: int64 M x k indices into "
             "positions (-1 where fewer than k lie within max_radius) and float32 M x k distances "
             "(inf there).")
        .def("__repr__", [](const MapHandle& h) {
            return "<photonmap.PhotonMap " + std::string(h.name) + ", " +
                   std::to_string(h.map->size()) + " photons>";
        });

    m.def("trace_photons", &tracePhotons, py::arg("scene"),
          "trace_photons(scene, **options) -> namespace(global_map, caustic_map, volume_map, "
          "stats): traces the photons of scene with render()'s options (photons=, "
          "caustic_photons=, seed=, no_projection_maps=, ...) and builds the maps the renderer "
          "would. The maps are photonmap.PhotonMap objects; stats is the --stats dict of the "
          "tracing.");
}

}  // namespace pm::python
