/** @file
Parameter files and the `--set` and `--effect` overrides (MODEL.md §8, §10):
a model/Parameters set read from YAML or JSON (any subset, nested by section)
and written as YAML or JSON. Reading is transactional: an input that fails leaves the set unchanged,
and its error names the file, line and key (InputError). */
#pragma once

#include "model/Effects.h"
#include "model/Parameters.h"

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace amt {

/** The defaults, then `file` (if not empty), then each `--set` assignment,
    then validate(): what every program's --params/--set options mean.
    @throws InputError */
Parameters parametersFromOptions(const std::string& file, const std::vector<std::string>& sets);

/** Merge a YAML or JSON file into `p`. Each value is checked against its rule
    as it is read, then the cross-field rules are checked on the merged set, so
    errors name the file and line.
    @throws InputError (p unchanged) */
void loadParameterFile(Parameters& p, const std::string& path);

/// As loadParameterFile, from memory; `origin` names the text in error messages.
void loadParameterString(Parameters& p, const std::string& text, const std::string& origin);

/** As loadParameterString, from an already parsed node (e.g. a scenario's
    `parameters:` block, whose marks still point into its file).
    @param crossCheck false: check each value's own rule only */
void loadParameterNode(Parameters& p, const YAML::Node& root, const std::string& origin, bool crossCheck = true);

/** Apply one `--set` assignment `section.symbol=value`; the value is YAML
    (a number, a string, or a flow sequence for tables and vectors, e.g.
    `clutch.fcb_coeffs=[1,2,3]`, `clutch.TcM_table=[[0,0],[8000,576]]`).
    Only the value's own rule is checked here, so that several --set may
    move related values together; call validate() after the last one.
    @throws InputError with file `--set` (p unchanged) */
void setParameter(Parameters& p, const std::string& assignment);

/** Sets the parameters of the effect `spec` ("NAME[:param=value[,param=value]]",
model/Effects.h; a value as in setParameter) in p and validates them.
@throws InputError for an unknown effect or parameter, a malformed value or a
value outside its rule (p unchanged). Returns the effect. */
const EffectInfo& applyEffectSpec(Parameters& p, const std::string& spec, const std::string& origin = "--effect");

/// The set as YAML, nested by section, each line commented with its unit and
/// source; loadParameterString(parametersToYaml(p)) reproduces the set exactly.
std::string parametersToYaml(const Parameters& p);
/// The set as JSON, nested by section (tables as [[x, y], ...]).
nlohmann::json parametersToJson(const Parameters& p);

}  // namespace amt
