/** @file
Shared rules of the fuzz targets (tests/fuzz/fuzz_*.cpp).

Every target feeds bytes to one input path of the project and enforces the
robustness contract (docs/verification.md "Robustness"): an input is either accepted, and then it
satisfies the reader's documented invariants, or rejected with an
amt::InputError whose message is one line naming the origin. Any other
exception, a crash, a sanitizer report or a broken invariant is a finding:
the target aborts, libFuzzer saves the input, and the input joins
tests/fuzz/corpus/<target>/ as a regression case replayed by ctest. */
#pragma once

#include "core/InputError.h"

#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <string>

namespace amt::fuzz {

/** Aborts with `what` on stderr (a finding). */
[[noreturn]] inline void fail(const std::string& what) {
    std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
    std::abort();
}

inline void require(bool ok, const std::string& what) {
    if (!ok) fail(what);
}

/** A rejection must be one line that names the input it came from (one of
`origins`, e.g. a data file and its sidecar) and the broken rule. An empty
origin stands for the cross-field checks of Parameters::validate(), which
name the offending key instead of a file. */
inline void checkRejection(const InputError& e, std::initializer_list<std::string> origins) {
    const std::string m = e.what();
    require(m.find('\n') == std::string::npos, "multi-line error message: " + m);
    require(!e.rule().empty(), "error message without a rule: " + m);
    bool named = false;
    for (const std::string& o : origins) named = named || (e.file() == o && (!o.empty() || !e.key().empty()));
    require(named, "error message does not name the input: " + m);
}

}  // namespace amt::fuzz
