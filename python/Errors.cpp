#include "core/InputError.h"
#include "core/SimulationError.h"
#include "python/Bindings.h"

namespace amt::py {

namespace pyb = pybind11;

void registerErrors(pyb::module_& m) {
    // Created once and kept for the interpreter's life (the translator below raises them).
    static pyb::exception<InputError> inputError(m, "InputError", PyExc_ValueError);
    static pyb::exception<SimulationError> simulationError(m, "SimulationError", PyExc_RuntimeError);
    inputError.doc() =
        "Bad input (a parameter key or value, a scenario file, an input table): str(e) is the one line "
        "FILE:LINE: KEY: RULE that the amtsim command prints; e.lines holds it and any further errors found.";
    simulationError.doc() = "The solver failed (the amtsim command's exit status 3).";
    pyb::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const InputError& e) {
            pyb::object exc = pyb::handle(inputError.ptr())(e.what());  // an instance, to carry the parts
            pyb::list lines;
            for (const std::string& l : e.lines()) lines.append(l);
            exc.attr("lines") = lines;
            exc.attr("file") = e.file();
            exc.attr("line") = e.line();
            exc.attr("key") = e.key();
            exc.attr("rule") = e.rule();
            PyErr_SetObject(inputError.ptr(), exc.ptr());
        } catch (const SimulationError& e) {
            PyErr_SetString(simulationError.ptr(), e.what());
        }
    });
}

}  // namespace amt::py
