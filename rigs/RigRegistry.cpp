#include "rigs/RigRegistry.h"

#include <stdexcept>

namespace amt {

namespace {
constexpr const char* kDrivelineModel = "driveline";  // `model:` default: the whole plant (model/Driveline.h)
}  // namespace

const char* rigSubsystemName(RigSubsystem s) { return s == RigSubsystem::Clutch ? "clutch" : "gearbox"; }

const std::vector<RigInfo>& rigRegistry() {
    static const std::vector<RigInfo> r{
        {RigKind::ValveBench,
         "valve_bench",
         {"i_1", "i_2"},
         true,
         "a valve bench needs the current i_1 and/or i_2",
         RigSubsystem::Gearbox,
         "valve k -> line k -> blocked outer chamber k, one bench per circuit with a current"},
        {RigKind::GearActuator,
         "gear_actuator",
         {"i_1", "i_2"},
         false,
         "the gear actuator needs both valve currents i_1 and i_2",
         RigSubsystem::Gearbox,
         "both gearbox circuits, the free piston and tappets, no automaton; from initial.gear's stop"},
        {RigKind::GearActuatorMechanics,
         "gear_actuator_mechanics",
         {"p_1", "p_2"},
         false,
         "the actuator mechanics are driven by both supply pressures p_1 and p_2",
         RigSubsystem::Gearbox,
         "piston, tappets and chambers, each outer chamber fed at a set pressure; from initial.gear's stop"},
        {RigKind::ClutchActuator,
         "clutch_actuator",
         {"p_cp"},
         false,
         "the clutch actuator needs the pressure p_cp",
         RigSubsystem::Clutch,
         "the clutch actuator alone, settled at p_cp(0)"},
        {RigKind::ClutchDyno,
         "clutch_dyno",
         {"p_cp"},
         false,
         "the clutch dyno closes its clutch with the pressure p_cp",
         RigSubsystem::Clutch,
         "the clutch between an input flywheel at initial speed and an output flywheel at rest"},
    };
    return r;
}

const RigInfo& rigInfo(RigKind kind) {
    for (const RigInfo& r : rigRegistry())
        if (r.kind == kind) return r;
    throw std::logic_error("rigInfo: a RigKind missing from the registry");
}

const RigInfo* findRig(const std::string& name) {
    for (const RigInfo& r : rigRegistry())
        if (name == r.name) return &r;
    return nullptr;
}

const std::vector<std::string>& modelNames() {
    static const std::vector<std::string> n = [] {
        std::vector<std::string> v{kDrivelineModel};
        for (const RigInfo& r : rigRegistry()) v.push_back(r.name);
        return v;
    }();
    return n;
}

const char* modelName(const std::optional<RigKind>& rig) { return rig ? rigInfo(*rig).name : kDrivelineModel; }

}  // namespace amt
