/** @file
Checks of numeric command-line options whose failure reads as one short line
("--refine: must be a number > 0, got 0"); CLI11's PositiveNumber and
NonNegativeNumber state their range up to DBL_MAX written out in full. */
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

namespace amt {

namespace detail {
/// Empty when v is a finite number above (strict) or at least 0, else the rule broken.
inline std::string checkSign(const std::string& v, bool strict) {
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    const char* rule = strict ? "a number > 0" : "a number >= 0";
    if (v.empty() || end == v.c_str() || *end != '\0' || !std::isfinite(x) || (strict ? !(x > 0) : !(x >= 0)))
        return std::string("must be ") + rule + ", got '" + v + "'";
    return {};
}
}  // namespace detail

/// A finite number > 0.
inline CLI::Validator positiveNumber() {
    return CLI::Validator([](std::string& v) { return detail::checkSign(v, true); }, "POSITIVE");
}

/// A finite number >= 0.
inline CLI::Validator nonNegativeNumber() {
    return CLI::Validator([](std::string& v) { return detail::checkSign(v, false); }, "NONNEGATIVE");
}

}  // namespace amt
