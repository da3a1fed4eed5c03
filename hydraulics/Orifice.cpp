#include "hydraulics/Orifice.h"

#include <cmath>

namespace amt {

double orificeFlow(double K, double dp, double dpt) {
    const double a = std::abs(dp);
    if (a >= dpt) return K * std::copysign(std::sqrt(a), dp);  // paper eqs. 7, 8
    const double x = dp / dpt;
    return K * std::sqrt(dpt) * (1.25 * x - 0.25 * x * x * x);
}

double orificeConductance(double K, double dp, double dpt) {
    const double a = std::abs(dp);
    if (a >= dpt) return 0.5 * K / std::sqrt(a);
    const double x = dp / dpt;
    return K / std::sqrt(dpt) * (1.25 - 0.75 * x * x);
}

double laminarTransitionDrop(double area, double cd, double rho, double nu, double reCritical) {
    const double d = std::sqrt(4 * area / M_PI);
    const double v = reCritical * nu / (cd * d);
    return 0.5 * rho * v * v;
}

}  // namespace amt
