#include "python/Bindings.h"

PYBIND11_MODULE(_amtsim, m) {
    m.doc() = "amtsim: car driveline / AMT gear-shift simulator (the C++ extension; import amtsim)";
    amt::py::registerErrors(m);
    amt::py::registerSimulate(m);
    amt::py::registerStudies(m);
}
