// amtsim.simulate: `amtsim simulate` (apps/SimulateRun.h) with the results as Python objects,
// the inputs as arrays or callables and a Python callback as the controller.
#include "apps/SimulateRun.h"
#include "core/InputError.h"
#include "io/ParameterFile.h"
#include "io/Scenario.h"
#include "python/Bindings.h"
#include "python/Json.h"
#include "python/PyController.h"

#include <fmt/format.h>
#include <pybind11/numpy.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace amt::py {

namespace pyb = pybind11;
using namespace pybind11::literals;

namespace {

/** One `inputs=` entry as a time table: a number (constant), a pair (t, v) of sequences, or a
callable of time tabulated every `dt` [s] from 0 to `duration` (so the run needs no GIL).
Returns what summary.json records of it. */
std::string inputTable(const std::string& name, const pyb::handle v, double dt, double duration, Table1D& out) {
    try {
        if (PyCallable_Check(v.ptr())) {
            std::vector<double> t, y;
            const long n = std::lround(std::ceil(duration / dt - 1e-9));
            for (long k = 0; k <= n; ++k) {
                t.push_back(std::min(k * dt, duration));
                y.push_back(v(t.back()).cast<double>());
            }
            out = Table1D(t, y);
            return fmt::format("a callable of time, tabulated every {:.17g} s", dt);
        }
        if (pyb::isinstance<pyb::float_>(v) || pyb::isinstance<pyb::int_>(v)) {
            out = Table1D::constant(v.cast<double>());
            return "a constant";
        }
        const pyb::sequence pair = pyb::reinterpret_borrow<pyb::sequence>(v);
        if (!pyb::isinstance<pyb::sequence>(v) || pair.size() != 2)
            throw std::invalid_argument("give (t, values) arrays, a number or a callable of time");
        using Array = pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast>;
        const Array t = Array::ensure(pair[0]), y = Array::ensure(pair[1]);
        if (!t || !y || t.ndim() != 1 || y.ndim() != 1)
            throw std::invalid_argument("t and values must be one-dimensional arrays of numbers");
        out = Table1D(std::vector<double>(t.data(), t.data() + t.size()),
                      std::vector<double>(y.data(), y.data() + y.size()));
        return "arrays";
    } catch (const std::invalid_argument& e) {
        throw InputError("inputs", 0, name, e.what());
    } catch (const pyb::cast_error&) {
        throw InputError("inputs", 0, name, "the values must be numbers");
    }
}

pyb::dict simulate(const pyb::object& scenario, const pyb::object& params, const pyb::object& set,
                   const pyb::object& inputs, const pyb::object& controller, const pyb::object& integrator,
                   const pyb::object& accuracy) {
    SimulateRequest rq;
    rq.scenarioFile = pathOrEmpty(scenario);
    rq.paramsFile = pathOrEmpty(params);
    rq.sets = assignments(set);
    if (!integrator.is_none()) rq.integrator = integrator.cast<std::string>();
    if (!accuracy.is_none()) {
        rq.accuracy = accuracy.cast<double>();
        if (!(rq.accuracy > 0)) throw InputError("accuracy", 0, "", "must be > 0");
    }
    std::optional<PreparedSimulation> ps;
    {
        pyb::gil_scoped_release release;
        ps = prepareSimulation(rq);
    }
    nlohmann::json given;  // what the Python arguments replaced, for summary["python"]
    if (!inputs.is_none()) {
        const std::vector<std::string>& known = Scenario::knownInputs();
        const double dt = ps->replay.scenario.effectiveOutputDt(ps->params);
        for (const auto& kv : inputs.cast<pyb::dict>()) {
            const std::string name = pyb::str(kv.first);
            if (std::find(known.begin(), known.end(), name) == known.end())
                throw InputError("inputs", 0, name,
                                 "not an input: one of " + fmt::format("{}", fmt::join(known, ", ")));
            Table1D table;
            given["inputs"][name] = inputTable(name, kv.second, dt, ps->replay.scenario.duration, table);
            ps->replay.scenario.inputs[name] = table;
        }
    }
    std::unique_ptr<PyController> ctrl;
    if (!controller.is_none()) {
        ctrl = std::make_unique<PyController>(controller);
        given["controller"] = {{"type", "python"}, {"period_s", ctrl->period()}};
    }
    std::vector<CheckResult> checks;
    std::optional<ScenarioRunResult> r;
    try {
        pyb::gil_scoped_release release;  // threads run cases in parallel; a callback takes it back
        r = runSimulation(*ps, rq, checks, {}, ctrl.get(), ctrl ? ctrl->period() : 0.0);
    } catch (const std::invalid_argument& e) {  // ControlLoop: a channel or command the plant lacks
        if (ctrl) ctrl->rethrowPending();
        throw InputError("controller", 0, "", e.what());
    } catch (...) {
        if (ctrl) ctrl->rethrowPending();
        throw;
    }
    if (ctrl) ctrl->rethrowPending();
    if (!given.is_null()) r->summary["python"] = given;

    pyb::dict out = traceToPython(r->trace);
    pyb::list events;
    for (const LoggedEvent& e : r->events.getEvents())
        events.append(pyb::dict("time"_a = e.time, "subsystem"_a = e.subsystem, "from"_a = e.from, "to"_a = e.to));
    out["events"] = events;
    out["summary"] = toPython(r->summary);
    out["params"] = toPython(parametersToJson(ps->params));
    out["timing"] = toPython(r->timing);
    return out;
}

}  // namespace

void registerSimulate(pyb::module_& m) {
    m.def("_simulate", &simulate, "scenario"_a = pyb::none(), "params"_a = pyb::none(), "set"_a = pyb::none(),
          "inputs"_a = pyb::none(), "controller"_a = pyb::none(), "integrator"_a = pyb::none(),
          "accuracy"_a = pyb::none(),
          "The run of `amtsim simulate` as a dict (trace, units, events, summary, params, timing); "
          "amtsim.simulate wraps it in a Result.");
}

}  // namespace amt::py
