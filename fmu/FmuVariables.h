/** @file
FmuVariables: the scalar variables of the driveline FMU (docs/fmu.md) — the
plant's inputs, its measured channels as outputs, the scenario and every
registry parameter (model/Parameters.h) — with the value references, causality,
variability, unit and start value that modelDescription.xml declares
(fmu/ModelDescription.h) and the FMU's functions check (fmu/DrivelineFmu.h). */
#pragma once

#include <string>
#include <vector>

namespace amt {

struct ParamInfo;
struct Parameters;
struct Scenario;

enum class FmuType { Real, Integer, String };
/** "Real", "Integer" or "String", as modelDescription.xml names the type. */
const char* fmuTypeName(FmuType t);
enum class FmuCausality { Parameter, Input, Output };

/** One ScalarVariable. Value references are unique over all types; the
position in fmuVariables() is the 0-based ModelVariables index. */
struct FmuVariable {
    std::string name;
    unsigned vr = 0;
    FmuType type = FmuType::Real;
    FmuCausality causality = FmuCausality::Parameter;
    std::string variability;  ///< fixed (parameters), continuous (Real inputs, outputs), discrete (Integer outputs)
    std::string unit;         ///< SI unit as the registry writes it ("N*m"); empty: dimensionless or none
    std::string description;
    bool hasStart = false;  ///< parameters and inputs; outputs are calculated
    std::string start;      ///< the start value as written in the XML (a number with 17 digits, or the text)
    int input = -1;         ///< index in fmuInputNames(), else −1
    int output = -1;        ///< index in fmuOutputNames(), else −1
    int param = -1;         ///< index in Parameters::registry(), else −1 (the scenario)
};

/** Inputs in value-reference order: T_e, p_cp, i_1, i_2, T_w. */
const std::vector<std::string>& fmuInputNames();
/** Outputs (MODEL.md §9's vehicle and bench channels that are no inputs, the other
speeds, gear_state and clutch_state). */
const std::vector<std::string>& fmuOutputNames();
/** Name of the String parameter holding the scenario. */
inline const char* fmuScenarioName() { return "scenario"; }

/** Every variable, in ModelVariables order: inputs, outputs, the scenario, the
registry parameters. */
const std::vector<FmuVariable>& fmuVariables();
/** The variable of value reference `vr`, or nullptr. */
const FmuVariable* fmuVariable(unsigned vr);

/** A non-scalar registry parameter's value as its String variable holds it: a
table or vector as a YAML flow sequence ("[[0, 0], [1, 2]]"), a string as is. */
std::string fmuParameterText(const ParamInfo& info, const Parameters& p);

/** The embedded default scenario (examples/scenarios/upshift_1_2.yaml), read. */
Scenario fmuDefaultScenario();

}  // namespace amt
