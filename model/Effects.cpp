#include "model/Effects.h"

#include "core/InputError.h"

#include <algorithm>

namespace amt {

const std::vector<EffectInfo>& effectCatalogue() {
    // Ranges: what a real driveline or rig plausibly shows; typical: a clearly
    // visible but realistic magnitude.
    static const std::vector<EffectInfo> c{
        {"backlash",
         "drivetrain",
         "free play (dead zone) in the secondary/axle shaft gw, total angle referred to the secondary shaft",
         {{"lash", "effects.backlash_lash", "rad", 0, 0, 0.2, 0.04}},
         {"lash"}},
        {"tyre",
         "drivetrain",
         "tyre/road compliance: wheels (a share of Jw) and vehicle joined by a spring-damper",
         {{"stiffness", "effects.tyre_stiffness", "N m/rad", 0, 2e3, 2e5, 2e4, 0, true},  // compliance is the size
          {"damping", "effects.tyre_damping", "N m s/rad", 0, 0, 2e3, 200}},
         {"stiffness"}},
        {"engine_delay",
         "drivetrain",
         "engine torque delay: the engine delivers Te(t - delay)",
         {{"delay", "effects.engine_delay", "s", 0, 0, 0.05, 0.015}},
         {"delay"}},
        {"clutch_mu_slip",
         "clutch",
         "clutch friction coefficient depending on slip speed: mu = muc (1 + slope |dw|)",
         {{"slope", "effects.clutch_mu_slip_slope", "s/rad", 0, -3e-3, 3e-3, 2e-3}},
         {"slope"}},
        {"oil_air",
         "gearbox",
         "entrained free air in the oil (pressure-dependent bulk modulus, Boyle law)",
         {{"fraction", "effects.oil_air_fraction", "-", 0, 0, 0.05, 0.01}},
         {"fraction"}},
        {"valve_deadtime",
         "gearbox",
         "dead time between the commanded and the acting valve current",
         {{"delay", "effects.valve_deadtime", "s", 0, 0, 0.03, 0.008}},
         {"delay"}},
        {"valve_hysteresis",
         "gearbox",
         "magnetic hysteresis of both valves: a play of the given width on the current",
         {{"width", "effects.valve_hysteresis_width", "A", 0, 0, 0.3, 0.1}},
         {"width"}},
        {"seal_friction",
         "gearbox",
         "Coulomb seal friction on the gear actuator piston",
         {{"force", "effects.seal_friction_force", "N", 0, 0, 100, 20}},
         {"force"}},
        {"sync_mu",
         "gearbox",
         "synchroniser cone friction variation: torque kgS |fg| scaled by factor",
         {{"factor", "effects.sync_mu_factor", "-", 1, 0.4, 1.6, 0.7, 0.1}},
         {"factor"}},  // kgS is known to ±5 %: twice that
        {"sensor_delay",
         "sensors",
         "delay of every measured channel (acquisition latency)",
         {{"delay", "effects.sensor_delay", "s", 0, 0, 0.03, 0.01}},
         {"delay"}},
    };
    return c;
}

double valueAtMagnitude(const EffectParam& p, double m) {
    const double v = p.inverse ? p.typical / m : p.off + m * (p.typical - p.off);
    return std::clamp(v, p.min, p.max);
}

double magnitudeOf(const EffectParam& p, double v) {
    if (p.inverse) return v > 0 ? p.typical / v : 0.0;
    return (v - p.off) / (p.typical - p.off);
}

const EffectInfo& findEffect(const std::string& name, const std::string& origin) {
    for (const EffectInfo& e : effectCatalogue())
        if (e.name == name) return e;
    std::string list;
    for (const EffectInfo& e : effectCatalogue()) list += (list.empty() ? "" : ", ") + e.name;
    throw InputError(origin, 0, name, "unknown effect (known: " + list + "; `amtsim effects` lists them)");
}

void setEffectOff(Parameters& p, const EffectInfo& e) {
    for (const EffectParam& ep : e.params) p.setScalar(ep.key, ep.off);
}

bool isEffectOn(const Parameters& p, const EffectInfo& e) {
    for (const EffectParam& ep : e.params)
        if (std::find(e.primary.begin(), e.primary.end(), ep.name) != e.primary.end() && p.get(ep.key) != ep.off)
            return true;
    return false;
}

std::vector<std::string> activeEffects(const Parameters& p) {
    std::vector<std::string> on;
    for (const EffectInfo& e : effectCatalogue())
        if (isEffectOn(p, e)) on.push_back(e.name);
    return on;
}

}  // namespace amt
