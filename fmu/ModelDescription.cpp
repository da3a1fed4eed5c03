#include "fmu/ModelDescription.h"

#include "fmu/FmuVariables.h"
#include "io/Scenario.h"
#include "io/Sha256.h"

#include <fmt/format.h>

#include <cctype>
#include <map>
#include <set>
#include <sstream>

namespace amt {

namespace {

/** One factor of a unit, "sym" or "sym^n", times `sign` (−1 in the denominator). */
bool addFactor(const std::string& token, int sign, BaseUnitExponents& e) {
    // kg m s A K mol cd rad
    static const std::map<std::string, BaseUnitExponents> known = {
        {"1", {0, 0, 0, 0, 0, 0, 0, 0}},   {"kg", {1, 0, 0, 0, 0, 0, 0, 0}},   {"m", {0, 1, 0, 0, 0, 0, 0, 0}},
        {"s", {0, 0, 1, 0, 0, 0, 0, 0}},   {"A", {0, 0, 0, 1, 0, 0, 0, 0}},    {"K", {0, 0, 0, 0, 1, 0, 0, 0}},
        {"rad", {0, 0, 0, 0, 0, 0, 0, 1}}, {"N", {1, 1, -2, 0, 0, 0, 0, 0}},   {"Pa", {1, -1, -2, 0, 0, 0, 0, 0}},
        {"J", {1, 2, -2, 0, 0, 0, 0, 0}},  {"W", {1, 2, -3, 0, 0, 0, 0, 0}},   {"Hz", {0, 0, -1, 0, 0, 0, 0, 0}},
        {"V", {1, 2, -3, -1, 0, 0, 0, 0}}, {"Ohm", {1, 2, -3, -2, 0, 0, 0, 0}}};
    std::string sym = token;
    int power = 1;
    if (const auto caret = token.find('^'); caret != std::string::npos) {
        sym = token.substr(0, caret);
        const std::string n = token.substr(caret + 1);
        if (n.empty() || n.find_first_not_of("-0123456789") != std::string::npos) return false;
        power = std::stoi(n);
    }
    const auto it = known.find(sym);
    if (it == known.end()) return false;
    for (std::size_t k = 0; k < e.size(); ++k) e[k] += sign * power * it->second[k];
    return true;
}

bool addProduct(std::string part, int sign, BaseUnitExponents& e) {
    if (part.size() >= 2 && part.front() == '(' && part.back() == ')') part = part.substr(1, part.size() - 2);
    for (char& c : part)
        if (c == '*') c = ' ';
    std::istringstream in(part);
    std::string token;
    bool any = false;
    while (in >> token) {
        if (!addFactor(token, sign, e)) return false;
        any = true;
    }
    return any;
}

std::string xmlEscape(const std::string& s) {
    std::string out;
    for (const char c : s) switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            case '\n': out += "&#10;"; break;
            default: out += c;
        }
    return out;
}

const char* causalityName(FmuCausality c) {
    return c == FmuCausality::Input ? "input" : c == FmuCausality::Output ? "output" : "parameter";
}

/** The description with `guid` in place. */
std::string describe(const std::string& guid) {
    const std::vector<FmuVariable>& vars = fmuVariables();
    const Scenario sc = fmuDefaultScenario();
    std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    x += fmt::format(
        "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"amtsim_driveline\" guid=\"{}\"\n"
        "  description=\"AMT driveline plant of amtsim (clutch actuator, gearbox hydraulics, gear automaton) on "
        "Simbody\"\n"
        "  generationTool=\"amtsim fmu/ModelDescription\" variableNamingConvention=\"flat\" "
        "numberOfEventIndicators=\"0\">\n",
        guid);
    x += "  <CoSimulation modelIdentifier=\"amtsim_driveline\" canHandleVariableCommunicationStepSize=\"true\"\n"
         "    canInterpolateInputs=\"true\" maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\"\n"
         "    canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\"\n"
         "    canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"false\" providesDirectionalDerivative=\"false\"/>\n";
    std::set<std::string> units;
    for (const FmuVariable& v : vars)
        if (!v.unit.empty()) units.insert(v.unit);
    x += "  <UnitDefinitions>\n";
    static const char* base[] = {"kg", "m", "s", "A", "K", "mol", "cd", "rad"};
    for (const std::string& u : units) {
        const auto e = baseUnitOf(u);
        if (!e) {
            x += fmt::format("    <Unit name=\"{}\"/>\n", xmlEscape(u));
            continue;
        }
        std::string attrs;
        for (std::size_t k = 0; k < e->size(); ++k)
            if ((*e)[k] != 0) attrs += fmt::format(" {}=\"{}\"", base[k], (*e)[k]);
        x += fmt::format("    <Unit name=\"{}\"><BaseUnit{}/></Unit>\n", xmlEscape(u), attrs);
    }
    x += "  </UnitDefinitions>\n";
    x += "  <LogCategories>\n"
         "    <Category name=\"logEvents\" description=\"mode switches of the plant located in a step (gear "
         "automaton, clutch, contacts)\"/>\n"
         "    <Category name=\"logStatusWarning\" description=\"calls that returned fmi2Warning\"/>\n"
         "    <Category name=\"logStatusError\" description=\"calls that returned fmi2Error: bad arguments, call "
         "order, solver failures\"/>\n"
         "    <Category name=\"logCalls\" description=\"initialisation and step calls\"/>\n"
         "  </LogCategories>\n";
    x += fmt::format("  <DefaultExperiment startTime=\"0\" stopTime=\"{}\" stepSize=\"{}\"/>\n", sc.duration,
                     kFmuDefaultStepSize);
    x += "  <ModelVariables>\n";
    for (std::size_t i = 0; i < vars.size(); ++i) {
        const FmuVariable& v = vars[i];
        x += fmt::format("    <!-- {} -->\n", i + 1);
        x += fmt::format(
            "    <ScalarVariable name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" "
            "variability=\"{}\"{}>\n",
            xmlEscape(v.name), v.vr, xmlEscape(v.description), causalityName(v.causality), v.variability,
            v.causality == FmuCausality::Parameter ? " initial=\"exact\""
            : v.causality == FmuCausality::Output  ? " initial=\"calculated\""
                                                   : "");
        std::string attrs;
        if (!v.unit.empty()) attrs += fmt::format(" unit=\"{}\"", xmlEscape(v.unit));
        if (v.hasStart) attrs += fmt::format(" start=\"{}\"", xmlEscape(v.start));
        x += fmt::format("      <{}{}/>\n    </ScalarVariable>\n", fmuTypeName(v.type), attrs);
    }
    x += "  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n";
    for (std::size_t i = 0; i < vars.size(); ++i)
        if (vars[i].causality == FmuCausality::Output) x += fmt::format("      <Unknown index=\"{}\"/>\n", i + 1);
    x += "    </Outputs>\n    <InitialUnknowns>\n";
    for (std::size_t i = 0; i < vars.size(); ++i)
        if (vars[i].causality == FmuCausality::Output) x += fmt::format("      <Unknown index=\"{}\"/>\n", i + 1);
    x += "    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n";
    return x;
}

}  // namespace

std::optional<BaseUnitExponents> baseUnitOf(const std::string& unit) {
    if (unit.find("->") != std::string::npos) return std::nullopt;
    BaseUnitExponents e{};
    const auto slash = unit.find('/');
    if (!addProduct(unit.substr(0, slash), 1, e)) return std::nullopt;
    if (slash != std::string::npos) {
        const std::string den = unit.substr(slash + 1);
        if (den.find('/') != std::string::npos || !addProduct(den, -1, e)) return std::nullopt;
    }
    return e;
}

const std::string& fmuGuid() {
    static const std::string guid = [] {
        const std::string h = sha256Hex(describe(""));
        return "{" + h.substr(0, 8) + "-" + h.substr(8, 4) + "-" + h.substr(12, 4) + "-" + h.substr(16, 4) + "-" +
               h.substr(20, 12) + "}";
    }();
    return guid;
}

std::string modelDescriptionXml() { return describe(fmuGuid()); }

}  // namespace amt
