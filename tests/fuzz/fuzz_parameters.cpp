// Fuzz target: parameter files (YAML or JSON, any subset, io/ParameterFile).
// Accepted → the set validates, every registered scalar is finite, and the
// printed set reads back to the same text (loadParameterString of
// parametersToYaml is exact).
#include "FuzzSupport.h"
#include "io/ParameterFile.h"
#include "model/Parameters.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace amt;
    const std::string text(reinterpret_cast<const char*>(data), size);
    const std::string origin = "fuzz.yaml";
    Parameters p = Parameters::defaults();
    try {
        loadParameterString(p, text, origin);
    } catch (const InputError& e) {
        fuzz::checkRejection(e, {origin});
        fuzz::require(parametersToYaml(p) == parametersToYaml(Parameters::defaults()),
                      "a rejected file changed the set");
        return 0;
    }
    try {
        p.validate();
    } catch (const InputError& e) {
        fuzz::fail(std::string("accepted file fails validate(): ") + e.what());
    }
    for (const ParamInfo& info : Parameters::registry()) {
        double v = 0;
        try {
            v = p.get(info.key);
        } catch (const InputError&) {
            continue;  // tables, vectors and strings have no scalar value
        }
        fuzz::require(std::isfinite(v), "accepted non-finite " + info.key);
    }
    const std::string yaml = parametersToYaml(p);
    Parameters q = Parameters::defaults();
    try {
        loadParameterString(q, yaml, "roundtrip.yaml");
    } catch (const InputError& e) {
        fuzz::fail(std::string("printed set does not read back: ") + e.what());
    }
    fuzz::require(parametersToYaml(q) == yaml, "printed set reads back differently");
    return 0;
}
