#include "fmu/FmuVariables.h"

#include "DefaultScenario.h"
#include "io/Scenario.h"
#include "model/Parameters.h"

#include <fmt/format.h>

#include <map>

namespace amt {

namespace {

std::string number(double v) { return fmt::format("{:.17g}", v); }

/** A table or vector as the YAML flow sequence io/ParameterFile's setParameter reads. */
std::string flowText(const ParamInfo& info, const Parameters& p) {
    std::string s = "[";
    if (info.type == ParamInfo::Type::Table) {
        const Table1D& t = info.tableOf(p);
        for (std::size_t i = 0; i < t.x().size(); ++i)
            s += fmt::format("{}[{}, {}]", i ? ", " : "", number(t.x()[i]), number(t.y()[i]));
    } else {
        const std::vector<double>& v = info.vectorOf(p);
        for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + number(v[i]);
    }
    return s + "]";
}

std::string siUnit(const std::string& unit) { return unit == "-" ? "" : unit; }

std::vector<FmuVariable> makeVariables() {
    std::vector<FmuVariable> vars;
    auto add = [&vars](FmuVariable v) {
        v.vr = unsigned(vars.size());
        vars.push_back(std::move(v));
    };
    const Scenario sc = fmuDefaultScenario();
    static const std::map<std::string, std::pair<std::string, std::string>> inputs = {
        {"T_e", {"N*m", "engine torque on the engine inertia"}},
        {"p_cp", {"Pa", "clutch actuator pressure"}},
        {"i_1", {"A", "gearbox valve 1 current"}},
        {"i_2", {"A", "gearbox valve 2 current"}},
        {"T_w", {"N*m", "road load torque against the wheels"}}};
    for (std::size_t k = 0; k < fmuInputNames().size(); ++k) {
        const std::string& n = fmuInputNames()[k];
        FmuVariable v;
        v.name = n;
        v.type = FmuType::Real;
        v.causality = FmuCausality::Input;
        v.variability = "continuous";
        v.unit = inputs.at(n).first;
        v.description = inputs.at(n).second + " (start: the default scenario's value at t = 0)";
        v.hasStart = true;
        v.start = number(sc.hasInput(n) ? sc.input(n, 0.0) : 0.0);
        v.input = int(k);
        add(v);
    }
    for (std::size_t k = 0; k < fmuOutputNames().size(); ++k) {
        const std::string& n = fmuOutputNames()[k];
        FmuVariable v;
        v.name = n;
        v.causality = FmuCausality::Output;
        v.output = int(k);
        if (n == "gear_state" || n == "clutch_state") {
            v.type = FmuType::Integer;
            v.variability = "discrete";
            v.description = n == "gear_state"
                                ? "gear automaton state 10*phase + gear (phase 0 Neutral, 1 Engaged, 2 Disengagement, "
                                  "3 Synchro; MODEL.md section 5)"
                                : "clutch mode: 0 locked, +1 slipping forward, -1 slipping backward";
        } else {
            v.type = FmuType::Real;
            v.variability = "continuous";
            v.unit = n.rfind("omega_", 0) == 0 ? "rad/s" : n.rfind("x_", 0) == 0 ? "m" : "Pa";
            v.description = "MODEL.md section 9 signal " + n;
        }
        add(v);
    }
    {
        FmuVariable v;
        v.name = fmuScenarioName();
        v.type = FmuType::String;
        v.causality = FmuCausality::Parameter;
        v.variability = "fixed";
        v.description =
            "scenario giving the initial state, the rank table and parameter overrides: YAML text, or a file (relative "
            "to the resources folder); empty: the embedded default upshift_1_2";
        v.hasStart = true;
        add(v);
    }
    const Parameters defaults = Parameters::defaults();
    const std::vector<ParamInfo>& reg = Parameters::registry();
    for (std::size_t i = 0; i < reg.size(); ++i) {
        const ParamInfo& info = reg[i];
        FmuVariable v;
        v.name = info.key;
        v.causality = FmuCausality::Parameter;
        v.variability = "fixed";
        v.description = info.doc;
        v.hasStart = true;
        v.param = int(i);
        if (info.type == ParamInfo::Type::Scalar) {
            v.type = FmuType::Real;
            v.unit = siUnit(info.unit);
            v.start = number(info.scalarOf(defaults));
        } else {
            v.type = FmuType::String;
            v.description += " [" + info.unit + "]";
            v.start = fmuParameterText(info, defaults);
        }
        add(v);
    }
    return vars;
}

}  // namespace

const std::vector<std::string>& fmuInputNames() {
    static const std::vector<std::string> names = {"T_e", "p_cp", "i_1", "i_2", "T_w"};
    return names;
}

const std::vector<std::string>& fmuOutputNames() {
    static const std::vector<std::string> names = {"omega_e", "omega_c1", "omega_c2",   "omega_g1",    "omega_g2",
                                                   "omega_w", "x_c2",     "x_p",        "p_u1",        "p_u2",
                                                   "p_1",     "p_2",      "gear_state", "clutch_state"};
    return names;
}

const std::vector<FmuVariable>& fmuVariables() {
    static const std::vector<FmuVariable> vars = makeVariables();
    return vars;
}

const FmuVariable* fmuVariable(unsigned vr) {
    const std::vector<FmuVariable>& v = fmuVariables();
    return vr < v.size() ? &v[vr] : nullptr;
}

std::string fmuParameterText(const ParamInfo& info, const Parameters& p) {
    return info.type == ParamInfo::Type::String ? info.stringOf(p) : flowText(info, p);
}

Scenario fmuDefaultScenario() { return Scenario::loadString(defaultScenarioText(), "<default upshift_1_2>"); }

const char* fmuTypeName(FmuType t) {
    return t == FmuType::Real ? "Real" : t == FmuType::Integer ? "Integer" : "String";
}

}  // namespace amt
