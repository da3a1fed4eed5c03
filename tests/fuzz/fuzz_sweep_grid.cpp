// Fuzz target: sweep grid files (studies/SweepSpec, `amtsim sweep --grid`).
// Accepted → at least one case, every case's values can be formed, and the
// canonical text is stable. Case values are only formed for the first and
// last few cases, so a huge accepted grid is not itself a hang.
#include "FuzzSupport.h"
#include "studies/SweepSpec.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace amt;
    const std::string text(reinterpret_cast<const char*>(data), size);
    const std::string origin = "fuzz_grid.yaml";
    SweepSpec s;
    try {
        s = SweepSpec::loadString(text, origin);
    } catch (const InputError& e) {
        fuzz::checkRejection(e, {origin});
        return 0;
    }
    const std::size_t n = s.numCases();
    fuzz::require(n >= 1, "accepted a grid without cases");
    const std::size_t nk = s.keys().size();
    for (std::size_t id : {std::size_t(0), n / 2, n - 1})
        fuzz::require(s.caseValues(id).size() == nk, "case values do not match the keys");
    fuzz::require(SweepSpec::loadString(text, origin).canonical() == s.canonical(), "canonical text not stable");
    return 0;
}
