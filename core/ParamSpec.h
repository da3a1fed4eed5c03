/** @file
The vocabulary of a parameter declaration (MODEL.md §10): where a value comes
from, the rule it must obey, and the macro that turns a parameter list into the
members of a params struct.

An element declares each of its parameters once, as one line of a list macro

    #define AMT_OIL_PARAMS(X) \
        X(double, rho, 846, "kg/m^3", Paper, Positive, "oil density") ...

X(type, symbol, default, unit, source, rule, doc): unit in ASCII ("-" for
dimensionless), source a ParamSource, rule a ParamRule, doc one line. The
element's params struct expands its list with AMT_PARAM_FIELD; the model's
registry (model/Parameters.cpp) expands the same lists into its `section.symbol`
keys, so a member, its default and its registry entry cannot drift apart. A
default with commas (a list) is a named constant. Comments inside a list are
C comments: a `//` would swallow the line continuation. */
#pragma once

namespace amt {

/// Where a parameter's value comes from.
enum class ParamSource { Paper, Chosen, Derived };

/// The rule a parameter's value must obey.
enum class ParamRule {
    Positive,            ///< > 0
    NonNegative,         ///< >= 0
    Negative,            ///< < 0
    Finite,              ///< any finite number
    AtLeastOne,          ///< >= 1
    Fraction01,          ///< in [0, 1]
    FractionHalfOpen01,  ///< in [0, 1)
    Accuracy,            ///< in (0, 0.1)
    AboveVacuum,         ///< > -101325 Pa (gauge pressure above absolute vacuum)
    Integrator,          ///< one of cvode | cpodes | rkmerson
    JacobianKind,        ///< one of structured | dense
    StopLaw,             ///< one of rigid | compliant
    Polynomial,          ///< non-empty list of finite coefficients
    TableNonNegative,    ///< table (may be empty) with y >= 0
    TableIncreasing,     ///< table (may be empty) with y strictly increasing
    TableFromZero,       ///< table (may be empty) with y >= 0, and y = 0 for every x <= 0
};

/// "paper" | "chosen" | "derived"
const char* paramSourceName(ParamSource s);
/// The rule in words, e.g. "must be > 0".
const char* paramRuleText(ParamRule r);

}  // namespace amt

/// One member of a params struct, from one line of its parameter list.
#define AMT_PARAM_FIELD(type, symbol, def, unit, source, rule, doc) type symbol = def;
