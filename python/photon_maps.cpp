// photonmap.trace_photons and the photon maps as numpy arrays: docs/python.md.
#include "bindings.h"

namespace pm::python {

void bindPhotonMaps(py::module_&) {}

}  // namespace pm::python
