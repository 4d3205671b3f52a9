// photonmap for Python: load, render, read, write, compare (this file); photon maps as numpy
// arrays (photon_maps.cpp). Every render option is the command line's, read from the library's
// table (render/render_options.h). docs/python.md.
#include <pybind11/stl.h>
#include <tbb/global_control.h>

#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>
#include <type_traits>

#include "bindings.h"
#include "core/error.h"
#include "core/image_compare.h"
#include "distributed/cluster.h"
#include "io/comparison_report.h"
#include "io/image_io.h"
#include "io/scene_file.h"
#include "io/scene_json.h"
#include "io/stats_json.h"
#include "render/memory_estimate.h"
#include "render/progressive.h"
#include "render/sppm_run.h"
#include "scene/scene.h"

namespace pm::python {
namespace {

static_assert(sizeof(RGB) == 3 * sizeof(float), "an image is a float32 array of H × W × 3");

/// Thrown for a scene that cannot be read: photonmap.SceneError.
struct SceneLoadError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

py::object fromJson(const nlohmann::json& json) {
    return py::module_::import("json").attr("loads")(json.dump());
}

std::string typeName(py::handle v) { return py::str(v.get_type().attr("__name__")); }

/// "spp (int in [1, 65536]): Jittered camera samples per pixel": the docstring's line of one
/// option.
std::string describe(const RenderOption& o) {
    std::string type = std::visit(
        [](auto field) -> std::string {
            using T = std::remove_reference_t<decltype(RenderOverrides{}.*field)>;
            if constexpr (std::is_same_v<T, bool>) {
                return "bool";
            } else {
                using V = typename T::value_type;
                if constexpr (std::is_same_v<V, std::string>) return "str";
                if constexpr (std::is_integral_v<V>) return "int";
                return "float";
            }
        },
        o.field);
    switch (o.bound) {
        case OptionBound::Range:
            type += " in [" + std::to_string(o.min) + ", " + std::to_string(o.max) + "]";
            break;
        case OptionBound::Positive:
            type += " > 0";
            break;
        case OptionBound::OpenUnit:
            type += " in (0, 1)";
            break;
        case OptionBound::NonNegative:
            type += " >= 0";
            break;
        case OptionBound::ByteSize:
            type += " >= 1, bytes";
            break;
        case OptionBound::Choice:
            for (size_t i = 0; i < o.choices.size(); ++i)
                type.append(i == 0 ? ": " : " | ").append(o.choices[i]);
            break;
        case OptionBound::Finite:
        case OptionBound::None:
            break;
    }
    return "    " + o.keyword() + " (" + type + "): " + std::string(o.help) + "\n";
}

std::string optionsDoc() {
    std::string doc;
    for (const RenderOption& o : renderOptions()) doc += describe(o);
    return doc;
}

py::list optionTable() {
    py::list table;
    for (const RenderOption& o : renderOptions()) {
        py::dict d;
        d["name"] = std::string(o.name);
        d["keyword"] = o.keyword();
        d["help"] = std::string(o.help);
        d["description"] = describe(o);
        std::vector<std::string> choices(o.choices.begin(), o.choices.end());
        d["choices"] = choices;
        if (o.bound == OptionBound::Range) d["range"] = py::make_tuple(o.min, o.max);
        table.append(d);
    }
    return table;
}

/// A scene from a path (str or os.PathLike), a dict in the JSON schema, or None (built-in).
SceneHandle load(const py::object& source, bool strict) {
    SceneHandle scene;
    try {
        if (source.is_none()) {
            scene.desc = loadSceneFile("", &scene.warnings);
        } else if (py::isinstance<py::dict>(source)) {
            // Indented, so that an error's line and column point at one key of the dict.
            const std::string text = py::str(py::module_::import("json").attr("dumps")(
                source, py::arg("indent") = 2, py::arg("allow_nan") = false));
            scene.desc =
                parseScene(text, "<dict>", std::filesystem::current_path(), &scene.warnings);
        } else if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
            scene.path = py::str(py::module_::import("os").attr("fspath")(source));
            scene.desc = loadSceneFile(scene.path, &scene.warnings, strict);
        } else {
            throw py::type_error("load() takes a path, a dict or None, not " + typeName(source));
        }
    } catch (const Error& e) {
        throw SceneLoadError(e.what());
    }
    py::object warn = py::module_::import("warnings").attr("warn");
    for (const std::string& w : scene.warnings) warn(w, py::arg("stacklevel") = 2);
    return scene;
}

struct RenderOutput {
    py::array_t<float> image;
    py::object stats;
};

RenderOutput render(const SceneHandle& scene, const py::object& progress,
                    const py::kwargs& kwargs) {
    const RenderOverrides o = overridesFrom(kwargs, "render");
    SceneDescription desc = withOverrides(scene, o);
    const bool sppm = desc.render.integrator == Integrator::Sppm;
    for (const RenderOption* unread : optionsNotReadBy(o, desc.render.integrator))
        py::module_::import("warnings")
            .attr("warn")(unread->keyword() + " is not read by integrator='" +
                              std::string(integratorName(desc.render.integrator)) + "': ignored",
                          py::arg("stacklevel") = 2);
    const bool callback = !progress.is_none() && !py::isinstance<py::bool_>(progress);
    if (callback && !PyCallable_Check(progress.ptr()))
        throw py::type_error("progress must be None, a bool or a callable, not " +
                             typeName(progress));
    const Progress::Style style =
        !callback && progress.cast<bool>() ? Progress::defaultStyle(false) : Progress::Style::Quiet;
    const int passes = passTarget(o, desc.render);
    std::atomic<bool> cancel{false};
    std::atomic<int> done{0};
    RenderResult result;
    auto work = [&] {
        std::optional<tbb::global_control> threads;
        if (o.threads) threads.emplace(tbb::global_control::max_allowed_parallelism, *o.threads);
        const LocalCluster local;
        if (sppm) {
            // No files: the job's checkpoint records nothing that is written.
            SppmJob job = freshSppmJob(std::move(desc), "", "", passes);
            job.seconds = o.seconds;
            SppmRun run(std::move(job), local, local);
            result.stats = run.run(&cancel, style, [&done](int p) { done = p; });
            result.image = run.image();
            done = run.state().pass;
            return;
        }
        const Scene built(std::move(desc));
        checkMemory(built, built.settings().maxMemoryBytes);
        ProgressiveControl control;
        control.passes = passes;
        control.seconds = o.seconds;
        control.cancel = &cancel;
        if (callback) {  // the mean image of a snapshot costs a pass over the pixels
            control.snapshotSeconds = 0.25;
            control.onSnapshot = [&done](const Image&, int p) { done = p; };
        }
        result = renderProgressive(built, control, style, &local);
        done = result.stats.passes;
    };
    int reported = 0;
    auto poll = [&] {
        if (!callback || done.load() == reported) return;
        reported = done.load();
        progress(reported, passes == std::numeric_limits<int>::max() ? py::object(py::none())
                                                                     : py::int_(passes));
    };
    runInterruptibly(work, cancel, poll);
    poll();
    return {toArray(std::move(result.image)), fromJson(statsToJson(result.stats))};
}

/// An image argument of compare(): a path (read) or an array; its name in the report.
std::pair<Image, std::string> imageArgument(const py::object& v, const char* name) {
    if (py::isinstance<py::str>(v) || py::hasattr(v, "__fspath__")) {
        const std::string path = py::str(py::module_::import("os").attr("fspath")(v));
        return {readImage(path), path};
    }
    return {toImage(v, name), name};
}

py::object compare(const py::object& a, const py::object& b, double clamp) {
    if (!(clamp > 0) || !std::isfinite(clamp))
        throw py::value_error("clamp: must be a finite number > 0");
    auto [imageA, nameA] = imageArgument(a, "a");
    auto [imageB, nameB] = imageArgument(b, "b");
    auto size = [](const Image& i) {
        return std::to_string(i.width) + "x" + std::to_string(i.height);
    };
    if (imageA.width != imageB.width || imageA.height != imageB.height)
        throw py::value_error(nameA + " is " + size(imageA) + " but " + nameB + " is " +
                              size(imageB) + ": compare needs images of one size");
    const ImageComparison c = compareImages(imageA, imageB, clamp);
    return fromJson(comparisonToJson(c, nameA, nameB));
}

}  // namespace

void registerExceptions(py::module_& m) {
    const py::exception<Error>& error =
        py::register_exception<Error>(m, "Error", PyExc_RuntimeError);
    py::register_exception<SceneLoadError>(m, "SceneError", error.ptr());
}

void throwSceneError(const std::string& message) { throw SceneLoadError(message); }

RenderOverrides overridesFrom(const py::kwargs& kwargs, const char* function) {
    RenderOverrides o;
    for (auto item : kwargs) {
        const std::string key = py::str(item.first);
        const RenderOption* spec = findRenderOption(key);
        if (!spec || key.find('-') != std::string::npos)
            throw py::type_error(std::string(function) + "() got an unexpected keyword argument '" +
                                 key + "'");
        const py::handle v = item.second;
        if (v.is_none()) continue;
        auto fail = [&](const char* type) {
            throw py::type_error(key + " must be " + type + ", not " + typeName(v));
        };
        auto check = [&](const std::string& problem) {
            if (!problem.empty()) throw py::value_error(key + ": " + problem);
        };
        const bool isBool = PyBool_Check(v.ptr());
        std::visit(
            [&](auto field) {
                using T = std::remove_reference_t<decltype(o.*field)>;
                if constexpr (std::is_same_v<T, bool>) {
                    if (!isBool) fail("a bool");
                    o.*field = v.cast<bool>();
                } else {
                    using V = typename T::value_type;
                    if constexpr (std::is_same_v<V, std::string>) {
                        if (!py::isinstance<py::str>(v)) fail("a str");
                        const std::string s = v.cast<std::string>();
                        check(checkChoice(*spec, s));
                        o.*field = s;
                    } else if constexpr (std::is_integral_v<V>) {
                        if (isBool || !PyIndex_Check(v.ptr())) fail("an int");
                        const py::int_ i = py::reinterpret_steal<py::int_>(PyNumber_Index(v.ptr()));
                        check(checkValue(*spec, i.cast<double>()));
                        o.*field = i.cast<V>();
                    } else {
                        if (isBool || !(PyFloat_Check(v.ptr()) || PyIndex_Check(v.ptr()) ||
                                        py::hasattr(v, "__float__")))
                            fail("a number");
                        const double x = py::float_(py::reinterpret_borrow<py::object>(v));
                        check(checkValue(*spec, x));
                        o.*field = static_cast<V>(x);
                    }
                }
            },
            spec->field);
    }
    if (const std::string conflict = conflictingOverrides(o); !conflict.empty())
        throw py::value_error(conflict);
    return o;
}

SceneDescription withOverrides(const SceneHandle& scene, const RenderOverrides& overrides) {
    SceneDescription desc = scene.desc;
    applyOverrides(overrides, desc);
    return desc;
}

py::array_t<float> toArray(Image image) {
    auto* owned = new Image(std::move(image));
    const py::capsule free(owned, [](void* p) { delete static_cast<Image*>(p); });
    const auto w = static_cast<py::ssize_t>(owned->width);
    const auto h = static_cast<py::ssize_t>(owned->height);
    constexpr auto f = static_cast<py::ssize_t>(sizeof(float));
    return py::array_t<float>({h, w, py::ssize_t{3}}, {w * 3 * f, 3 * f, f},
                              reinterpret_cast<float*>(owned->pixels.data()), free);
}

Image toImage(const py::handle& value, const char* argument) {
    using Array = py::array_t<float, py::array::c_style | py::array::forcecast>;
    if (!py::isinstance<py::array>(value) && !py::isinstance<py::sequence>(value))
        throw py::type_error(std::string(argument) + " must be an array, not " + typeName(value));
    const Array a = Array::ensure(value);
    if (!a) throw py::type_error(std::string(argument) + " must be an array of numbers");
    if (a.ndim() != 3 || a.shape(2) != 3 || a.shape(0) < 1 || a.shape(1) < 1) {
        std::string shape;
        for (py::ssize_t i = 0; i < a.ndim(); ++i)
            shape += (i ? ", " : "") + std::to_string(a.shape(i));
        throw py::value_error(std::string(argument) + " must have shape (H, W, 3), not (" + shape +
                              ")");
    }
    Image image(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)));
    std::memcpy(static_cast<void*>(image.pixels.data()), a.data(),
                image.pixels.size() * sizeof(RGB));
    return image;
}

void runInterruptibly(const std::function<void()>& work, std::atomic<bool>& cancel,
                      const std::function<void()>& poll) {
    std::exception_ptr error;
    std::mutex mutex;
    std::condition_variable finished;
    bool done = false;
    std::thread worker([&] {
        try {
            work();
        } catch (...) {
            error = std::current_exception();
        }
        const std::lock_guard lock(mutex);
        done = true;
        finished.notify_all();
    });
    auto stop = [&] {
        cancel = true;
        const py::gil_scoped_release released;
        worker.join();
    };
    try {
        for (bool over = false; !over;) {
            {
                const py::gil_scoped_release released;
                std::unique_lock lock(mutex);
                over = finished.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; });
            }
            // Python's handlers run here: SIGINT raises KeyboardInterrupt.
            if (PyErr_CheckSignals() != 0) throw py::error_already_set();
            if (!over && poll) poll();
        }
    } catch (...) {
        stop();  // the work in flight finishes its tile or pass
        throw;
    }
    worker.join();
    if (error) std::rethrow_exception(error);
}

}  // namespace pm::python

PYBIND11_MODULE(photonmap, m) {
    namespace py = pybind11;
    using namespace pm::python;
    m.doc() =
        "photonmap: global illumination by photon mapping (Jensen), its photon maps as numpy "
        "arrays. docs/python.md.";
    registerExceptions(m);

    py::class_<SceneHandle>(m, "Scene", "A loaded scene description (photonmap.load).")
        .def_readonly("path", &SceneHandle::path, "The file it was read from ('' if none).")
        .def_readonly("warnings", &SceneHandle::warnings, "What loading ignored.")
        .def_property_readonly(
            "width", [](const SceneHandle& s) { return s.desc.camera.width; }, "Image width.")
        .def_property_readonly(
            "height", [](const SceneHandle& s) { return s.desc.camera.height; }, "Image height.")
        .def("__repr__", [](const SceneHandle& s) {
            return "<photonmap.Scene " + (s.path.empty() ? std::string("(no file)") : s.path) +
                   " " + std::to_string(s.desc.camera.width) + "x" +
                   std::to_string(s.desc.camera.height) + ">";
        });

    m.def("load", &load, py::arg("source") = py::none(), py::kw_only(), py::arg("strict") = false,
          R"(load(source=None, *, strict=False) -> Scene

Loads a scene: a path (str or os.PathLike) to a JSON scene or a pbrt-v4 file (.pbrt), a dict
in the JSON schema (docs/scene-format.md), or None for the built-in Cornell box. strict: pbrt
files refuse what they would ignore. What is ignored is issued as a UserWarning and kept in
Scene.warnings.

Raises photonmap.SceneError with the command line's message (file:line:column: problem).)");

    py::class_<RenderOutput>(m, "RenderResult", "What render() returns.")
        .def_readonly("image", &RenderOutput::image,
                      "float32 array H x W x 3: linear radiance, top row first.")
        .def_readonly("stats", &RenderOutput::stats,
                      "The command line's --stats, as a dict (docs/output-formats.md).");

    m.def("render", &render, py::arg("scene"), py::kw_only(), py::arg("progress") = py::none(),
          ("render(scene, *, progress=None, **options) -> RenderResult\n\n"
           "Renders scene with the command line's options, by the same names with _ for - "
           "(spp=16, caustic_photons=10**6, integrator='sppm', time=5.0, ...); an option None "
           "or omitted keeps the scene's render block. The same options and seed give the "
           "command line's image, bit for bit. The GIL is released while rendering; Ctrl-C "
           "(KeyboardInterrupt) stops it after the tile or pass in flight.\n\n"
           "progress: None (quiet), True (a bar on stderr) or a callable(passes_done, "
           "passes_total or None), called between passes at most 4 times a second and once at "
           "the end.\n\nRaises TypeError or ValueError naming an option given a wrong value, "
           "photonmap.Error for a render that fails (the command line's message).\n\n"
           "Options:\n" +
           optionsDoc())
              .c_str());

    m.def("options", &optionTable,
          "options() -> list[dict]: the render options (name, keyword, help, description, "
          "choices, range), the table the command line reads.");

    m.def(
        "read",
        [](const py::object& path) {
            return toArray(pm::readImage(
                std::string(py::str(py::module_::import("os").attr("fspath")(path)))));
        },
        py::arg("path"),
        "read(path) -> numpy.ndarray: an .exr, .pfm or .png (sRGB) image as float32 H x W x 3, "
        "linear, top row first. Raises photonmap.Error naming the file.");
    m.def(
        "write",
        [](const py::object& path, const py::object& image, float exposure) {
            const pm::Image i = toImage(image, "image");
            pm::writeImage(std::string(py::str(py::module_::import("os").attr("fspath")(path))), i,
                           exposure);
        },
        py::arg("path"), py::arg("image"), py::kw_only(), py::arg("exposure") = 0.0f,
        "write(path, image, *, exposure=0.0): writes an H x W x 3 array of linear values as "
        ".exr, .pfm or .png (8-bit sRGB after exposure stops), atomically.");
    m.def("compare", &compare, py::arg("a"), py::arg("b"), py::kw_only(), py::arg("clamp") = 1.0,
          "compare(a, b, *, clamp=1.0) -> dict: image a (array or path) against the reference "
          "b: the numbers of `photonmap compare --json` (RMSE, clamped RMSE, relative error of "
          "the means, worst 16x16 block; docs/compare.md).");

    bindPhotonMaps(m);
}
