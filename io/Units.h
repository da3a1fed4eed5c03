/** @file
Units: the units a user may write or ask for besides SI, per SI unit of a
MODEL.md §9 signal (signalUnit(), io/TraceCsv.h). A data file's sidecar reads
values in them (io/MeasuredData.h); `amtsim plot --units` shows values in them
(io/TracePlot.h). */
#pragma once

#include <map>
#include <string>
#include <vector>

namespace amt {

/** One accepted unit: value_SI = toSI · value. */
struct UnitFactor {
    const char* name;
    double toSI;
};

/** The units accepted for SI unit `si` ("rad/s", "Pa", …), the SI one first; empty
for none (a state, an unknown signal). */
const std::vector<UnitFactor>& unitsOf(const std::string& si);

/** toSI of `unit` among unitsOf(si); 0 if it is not one of them. */
double unitToSI(const std::string& si, const std::string& unit);

/** Display units by quantity prefix: {"omega", "rpm"} shows every omega_* signal in
rpm; a whole signal name ({"omega_e", "rpm"}) names one signal. */
using DisplayUnits = std::map<std::string, std::string>;

/** Parses `--units` items "prefix=unit" (e.g. omega=rpm, p=bar, x=mm). @throws
InputError("--units", 0, item, rule) for an item without '=', a prefix that no
§9 signal has, or a unit not of that prefix's quantity (listing the accepted ones). */
DisplayUnits parseDisplayUnits(const std::vector<std::string>& items);

/** The display unit of `signal`: its whole name's entry, else its prefix's (the part
before the first '_'); "" when none applies (SI). */
std::string displayUnitFor(const DisplayUnits& units, const std::string& signal);

}  // namespace amt
