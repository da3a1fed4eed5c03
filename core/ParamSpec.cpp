#include "core/ParamSpec.h"

namespace amt {

const char* paramSourceName(ParamSource s) {
    switch (s) {
        case ParamSource::Paper: return "paper";
        case ParamSource::Chosen: return "chosen";
        case ParamSource::Derived: return "derived";
    }
    return "?";
}

const char* paramRuleText(ParamRule r) {
    switch (r) {
        case ParamRule::Positive: return "must be > 0";
        case ParamRule::NonNegative: return "must be >= 0";
        case ParamRule::Negative: return "must be < 0";
        case ParamRule::Finite: return "must be finite";
        case ParamRule::AtLeastOne: return "must be >= 1";
        case ParamRule::Fraction01: return "must be in [0, 1]";
        case ParamRule::FractionHalfOpen01: return "must be in [0, 1)";
        case ParamRule::Accuracy: return "must be in (0, 0.1)";
        case ParamRule::AboveVacuum: return "must be > -101325 Pa (gauge pressure above absolute vacuum)";
        case ParamRule::Integrator: return "must be one of cvode|cpodes|rkmerson";
        case ParamRule::JacobianKind: return "must be one of structured|dense";
        case ParamRule::StopLaw: return "must be one of rigid|compliant";
        case ParamRule::Polynomial: return "must be a non-empty list of finite coefficients";
        case ParamRule::TableNonNegative: return "table values must be >= 0";
        case ParamRule::TableIncreasing: return "table values must be strictly increasing";
        case ParamRule::TableFromZero: return "table values must be >= 0, and 0 at every x <= 0 (start it at [0, 0])";
    }
    return "?";
}

}  // namespace amt
