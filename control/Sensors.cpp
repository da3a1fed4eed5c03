#include "control/Sensors.h"

#include <cmath>

namespace amt {

double SensorSpec::totalSigma() const { return std::sqrt(sigma * sigma + quantum * quantum / 12.0); }

double SensorSpec::read(double x, double n, bool quantise) const {
    double v = x + sigma * n;
    if (quantise && quantum > 0) v = quantum * std::round(v / quantum);
    return v;
}

const std::vector<SensorSpec>& sensorSpecs() {
    // See the table of the file comment for the sensors behind the figures.
    static const std::vector<SensorSpec> s{
        {"omega_e", 0.3, 0.1, false},
        {"omega_c2", 0.3, 0.1, false},
        {"omega_g1", 0.3, 0.1, false},
        {"omega_w", 0.1, 0.05, false},
        {"x_c2", 5e-6, 10e-3 / 4096, false},
        {"x_p", 10e-6, 30e-3 / 4096, false},
        {"p_u1", 5e3, 10e6 / 4096, false},
        {"p_u2", 5e3, 10e6 / 4096, false},
        {"p_1", 5e3, 10e6 / 4096, false},
        {"p_2", 5e3, 10e6 / 4096, false},
        {"T_e", 0, 0, true},
        {"p_cp", 0, 0, true},
        {"i_1", 0, 0, true},
        {"i_2", 0, 0, true},
    };
    return s;
}

const SensorSpec* findSensor(const std::string& channel) {
    for (const SensorSpec& s : sensorSpecs())
        if (s.channel == channel) return &s;
    return nullptr;
}

}  // namespace amt
