// Fuzz target: scenario files (io/Scenario), including their
// `parameters:` overrides and `checks:` block. Accepted → a positive finite
// duration, input tables finite with strictly increasing times inside
// validation, a gear schedule strictly increasing within the duration, and
// overrides that leave a valid parameter set (or are rejected naming the file).
#include "FuzzSupport.h"
#include "io/Scenario.h"
#include "model/Parameters.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace amt;
    const std::string text(reinterpret_cast<const char*>(data), size);
    const std::string origin = "fuzz_scenario.yaml";
    Scenario sc;
    try {
        sc = Scenario::loadString(text, origin);
    } catch (const InputError& e) {
        fuzz::checkRejection(e, {origin});
        return 0;
    }
    fuzz::require(std::isfinite(sc.duration) && sc.duration > 0, "accepted a non-positive duration");
    fuzz::require(sc.gear0 >= 0 && sc.gear0 <= 6, "accepted initial gear outside 0..6");
    fuzz::require(std::isfinite(sc.omegaE0), "accepted a non-finite initial engine speed");
    for (const auto& [name, table] : sc.inputs) {
        fuzz::require(!table.empty(), "accepted an empty table " + name);
        for (std::size_t k = 0; k < table.size(); ++k) {
            fuzz::require(std::isfinite(table.x()[k]) && std::isfinite(table.y()[k]), "non-finite row in " + name);
            if (k > 0) fuzz::require(table.x()[k] > table.x()[k - 1], "non-increasing time in " + name);
        }
        fuzz::require(std::isfinite(sc.input(name, 0.5 * sc.duration)), "non-finite input " + name);
    }
    for (std::size_t k = 0; k < sc.gearSchedule.size(); ++k) {
        fuzz::require(sc.gearSchedule[k].first <= sc.duration, "gear schedule beyond the duration");
        if (k > 0) fuzz::require(sc.gearSchedule[k].first > sc.gearSchedule[k - 1].first, "gear schedule order");
    }
    Parameters p = Parameters::defaults();
    try {
        sc.applyParameterOverrides(p);
        p.validate();
    } catch (const InputError& e) {
        fuzz::checkRejection(e, {origin, ""});
    }
    return 0;
}
