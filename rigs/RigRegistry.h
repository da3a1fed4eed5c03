/** @file
RigRegistry: the benches a scenario may drive instead of the whole driveline
(its `model:` key, io/Scenario.h) — the enum of them and their registry: the
name written in `model:`, the input tables each reads, the subsystem whose
signals it predicts, a one-line description. Each bench is its own unit in
rigs/, built on the interface of rigs/Rig.h. */
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace amt {

/** The benches (each its own unit in rigs/). */
enum class RigKind {
    ValveBench,             ///< rigs/ValveBench.h, one per circuit with a current
    GearActuator,           ///< rigs/GearActuatorRig.h
    GearActuatorMechanics,  ///< rigs/ActuatorMechanicsRig.h
    ClutchActuator,         ///< rigs/ClutchActuatorRig.h
    ClutchDyno,             ///< rigs/ClutchDyno.h
};

/** The subsystem of the vehicle whose signals a bench predicts. */
enum class RigSubsystem { Gearbox, Clutch };

/** "gearbox" | "clutch". */
const char* rigSubsystemName(RigSubsystem s);

/** One entry of the registry. */
struct RigInfo {
    RigKind kind;
    const char* name;                 ///< the value of `model:`
    std::vector<std::string> inputs;  ///< the scenario input tables it reads (MODEL.md §7 names)
    bool anyInput;                    ///< true: at least one of `inputs` (else every one) must be given
    const char* needs;                ///< why, in the message naming a missing input
    RigSubsystem subsystem;           ///< the subsystem that owns its signals
    const char* description;          ///< one line
};

/** Every rig, in RigKind order. */
const std::vector<RigInfo>& rigRegistry();
const RigInfo& rigInfo(RigKind kind);
/** The rig `model:` names `name`; nullptr for the driveline or an unknown name. */
const RigInfo* findRig(const std::string& name);

/** The values of `model:`: the driveline's (the default), then every rig's in RigKind order. */
const std::vector<std::string>& modelNames();
/** `model:` of the whole driveline (no rig) or of the rig. */
const char* modelName(const std::optional<RigKind>& rig);

}  // namespace amt
