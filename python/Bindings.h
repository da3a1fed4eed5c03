/** @file
The Python module `amtsim._amtsim` (docs/python.md): one registration function per topic,
called from Module.cpp. The module sits above apps/ in the layering: it calls the same
library functions as the `amtsim` commands. */
#pragma once

#include <pybind11/pybind11.h>

namespace amt::py {

/** amtsim.InputError (a ValueError) and amtsim.SimulationError (a RuntimeError), and the
translation of the library's exceptions into them. */
void registerErrors(pybind11::module_& m);
/** simulate(). */
void registerSimulate(pybind11::module_& m);
/** params(), synth(), identify(), diagnose(), sweep(). */
void registerStudies(pybind11::module_& m);

}  // namespace amt::py
