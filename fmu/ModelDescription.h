/** @file
ModelDescription: modelDescription.xml of the driveline FMU (FMI 2.0,
co-simulation), generated from fmu/FmuVariables.h — so from the parameter
registry — when the FMU is built (fmu/describe_main.cpp), and its GUID, which
fmi2Instantiate checks. */
#pragma once

#include <array>
#include <optional>
#include <string>

namespace amt {

/** Exponents of kg, m, s, A, K, mol, cd, rad (FMI 2.0 BaseUnit) of an SI unit. */
using BaseUnitExponents = std::array<int, 8>;

/** The base-unit exponents of a unit as the registry writes it ("N m/rad",
"kg m^2", "N/(N m)", "Pa", "1/m"); nothing for a unit this reader does not know
(e.g. "N/m^k", a table's "m -> N"). */
std::optional<BaseUnitExponents> baseUnitOf(const std::string& unit);

/** The whole modelDescription.xml. */
std::string modelDescriptionXml();

/** "{8-4-4-4-12 hex}" from the SHA-256 of the description without its GUID: a
rebuilt FMU whose variables changed gets a new one. */
const std::string& fmuGuid();

/** The communication step and stop time of DefaultExperiment [s]. */
constexpr double kFmuDefaultStepSize = 1e-3;

}  // namespace amt
