// Fuzz target: command-line values. The input is split at newlines into
// arguments. The first line picks what is driven:
//   "params" / "effects" / "simulate": the amtsim program itself
//     (apps/Amtsim.h) with that subcommand and the remaining lines as its
//     arguments (--set, --params, --scenario, --accuracy, --format, unknown
//     options ...; simulate always with --check, so nothing runs): the exit
//     status must be 0 or 2 (bad input), never 1 (an exception without a
//     clear message) or a crash;
//   anything else: every line is an `--effect NAME:param=value,...` value
//     (io/ParameterFile applyEffectSpec, as for `amtsim synth`) applied in turn,
//     then a `--set section.key=value` (setParameter) with validate().
// Other subcommands that run the model are left out: a valid input would simulate.
#include "FuzzSupport.h"
#include "apps/Amtsim.h"
#include "io/ParameterFile.h"
#include "model/Effects.h"
#include "model/Parameters.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace amt;
    const std::string all(reinterpret_cast<const char*>(data), size);
    std::vector<std::string> lines;
    std::size_t b = 0;
    while (b <= all.size()) {
        const std::size_t e = std::min(all.find('\n', b), all.size());
        lines.push_back(all.substr(b, e - b));
        b = e + 1;
    }
    if (lines.size() > 64) return 0;  // argument lists of a person, not of a file
    const std::string mode = lines.front();
    if (mode == "params" || mode == "effects" || mode == "simulate") {
        for (const std::string& a : lines)
            if (a.find("signatures") != std::string::npos || a.find('\0') != std::string::npos) return 0;
        std::vector<std::string> args = {"amtsim"};
        args.insert(args.end(), lines.begin(), lines.end());
        if (mode == "simulate") args.insert(args.end(), {"--check", "--out", "/nonexistent/never-written"});
        std::vector<char*> argv;
        for (std::string& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        const int rc = amtsimMain(int(args.size()), argv.data());
        fuzz::require(rc == 0 || rc == 2, "amtsim " + mode + " exited with status " + std::to_string(rc));
        return 0;
    }
    Parameters p = Parameters::defaults();
    for (std::size_t k = 1; k < lines.size(); ++k) {
        const std::string before = parametersToYaml(p);
        try {
            applyEffectSpec(p, lines[k]);
        } catch (const InputError& e) {
            fuzz::checkRejection(e, {"--effect"});
            fuzz::require(parametersToYaml(p) == before, "a rejected --effect changed the parameters");
        }
    }
    try {
        setParameter(p, mode);
        p.validate();
    } catch (const InputError& e) {
        fuzz::checkRejection(e, {"--set", ""});
    }
    return 0;
}
