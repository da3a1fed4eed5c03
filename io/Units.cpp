#include "io/Units.h"

#include "core/InputError.h"
#include "io/TraceCsv.h"

#include <cmath>

namespace amt {

const std::vector<UnitFactor>& unitsOf(const std::string& si) {
    static const std::map<std::string, std::vector<UnitFactor>> table{
        {"s", {{"s", 1}, {"ms", 1e-3}}},
        {"rad/s", {{"rad/s", 1}, {"rpm", 2.0 * M_PI / 60.0}}},
        {"N·m", {{"N·m", 1}, {"Nm", 1}, {"N*m", 1}}},
        {"Pa", {{"Pa", 1}, {"kPa", 1e3}, {"MPa", 1e6}, {"bar", 1e5}}},
        {"m", {{"m", 1}, {"mm", 1e-3}, {"um", 1e-6}}},
        {"m/s", {{"m/s", 1}, {"mm/s", 1e-3}}},
        {"m³/s", {{"m³/s", 1}, {"m^3/s", 1}, {"l/min", 1e-3 / 60.0}, {"cm^3/s", 1e-6}}},
        {"A", {{"A", 1}, {"mA", 1e-3}}},
        {"N", {{"N", 1}, {"kN", 1e3}}},
    };
    static const std::vector<UnitFactor> none;
    const auto it = table.find(si);
    return it == table.end() ? none : it->second;
}

double unitToSI(const std::string& si, const std::string& unit) {
    for (const UnitFactor& f : unitsOf(si))
        if (unit == f.name) return f.toSI;
    return 0;
}

namespace {
/** The SI unit of a --units key: a whole signal name (with a '_'), or the prefix of names
"prefix_…" (without); "" for neither. */
std::string unitOfKey(const std::string& key) {
    if (key == "time" || key.back() == '_') return "";  // the abscissa is always in s
    return signalUnit(key.find('_') == std::string::npos ? key + "_" : key);
}
}  // namespace

DisplayUnits parseDisplayUnits(const std::vector<std::string>& items) {
    DisplayUnits out;
    for (const std::string& item : items) {
        const auto eq = item.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
            throw InputError("--units", 0, item, "expected prefix=unit, e.g. omega=rpm,p=bar,x=mm");
        const std::string key = item.substr(0, eq), unit = item.substr(eq + 1);
        const std::string si = unitOfKey(key);
        if (si.empty())
            throw InputError("--units", 0, item,
                             "unknown quantity prefix '" + key +
                                 "'; known: omega, T, p, x, v, q, i (MODEL.md §9 names prefix_…), n_c, f_g "
                                 "or a whole signal name");
        if (unitToSI(si, unit) == 0) {
            std::string list;
            for (const UnitFactor& f : unitsOf(si)) list += (list.empty() ? "" : ", ") + std::string(f.name);
            const std::string quantity = signalQuantity(key.find('_') == std::string::npos ? key + "_" : key);
            throw InputError(
                "--units", 0, item,
                "unknown unit '" + unit + "' for " + key + " (" + quantity + " in " + si + "); accepted: " + list);
        }
        out[key] = unit;
    }
    return out;
}

std::string displayUnitFor(const DisplayUnits& units, const std::string& signal) {
    auto it = units.find(signal);
    if (it == units.end()) it = units.find(signal.substr(0, signal.find('_')));
    return it == units.end() ? "" : it->second;
}

}  // namespace amt
