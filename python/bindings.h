// What the Python module's files share: the scene object, the render options from keyword
// arguments, images as numpy arrays, and the exceptions (docs/python.md).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "core/image.h"
#include "render/render_options.h"
#include "scene/scene_description.h"

namespace pm::python {

namespace py = pybind11;

/// photonmap.Scene: a loaded scene description (a value: every render builds its own Scene
/// from a copy with the options applied).
struct SceneHandle {
    SceneDescription desc;
    std::string path;  ///< as given to load(); empty for the built-in scene or a dict
    std::vector<std::string> warnings;
};

/// The render options among `kwargs` (render/render_options.h, by their Python keywords):
/// TypeError for an unknown keyword or a value of the wrong type, ValueError naming the option
/// for a value out of its bounds. None leaves an option unset.
RenderOverrides overridesFrom(const py::kwargs& kwargs, const char* function);

/// `scene` with `overrides` applied, as a render or a photon tracing reads it.
SceneDescription withOverrides(const SceneHandle& scene, const RenderOverrides& overrides);

/// The image as an H × W × 3 float32 array that owns it (no copy).
py::array_t<float> toArray(Image image);
/// An H × W × 3 array (any real dtype, converted to float32) as an image; ValueError naming
/// `argument` for another shape.
Image toImage(const py::handle& array, const char* argument);

/// Runs `work` on a thread of its own with the GIL released, checking for signals every 50 ms
/// on the calling thread: on KeyboardInterrupt (or any exception a signal handler raises) it
/// sets `cancel`, waits for `work` to stop and re-raises. `poll` runs with the GIL held between
/// checks (progress callbacks). Exceptions from `work` are rethrown on the calling thread.
void runInterruptibly(const std::function<void()>& work, std::atomic<bool>& cancel,
                      const std::function<void()>& poll);

/// pm::Error → photonmap.Error (photonmap.SceneError while loading).
void registerExceptions(py::module_& m);
[[noreturn]] void throwSceneError(const std::string& message);

void bindPhotonMaps(py::module_& m);

}  // namespace pm::python
