/** @file
Rig: the benches a scenario may drive instead of the whole driveline (its
`model:` key, io/Scenario.h) — the enum of them, their registry (name, the
input tables each reads, the subsystem whose signals it predicts, a one-line
description) and the interface every bench's unit offers its runner
(studies/SubsystemReplay.h): its Plant, its initial state, its signals and
the description of its discrete mode for failure messages. */
#pragma once

#include "core/Plant.h"
#include "core/Signal.h"

#include <memory>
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

/** What a runner needs of a bench: build it (the constructor, Plant still
open for breakpoints), then makeInitialState() once, then integrate its
Plant sampling getSignals(). The signals refer to the bench: it is neither
copied nor moved. */
class Rig {
public:
    Rig(const Rig&) = delete;
    Rig& operator=(const Rig&) = delete;
    virtual ~Rig() = default;
    Plant& getPlant() { return *plant_; }
    const Plant& getPlant() const { return *plant_; }
    /** Finalizes the Plant and returns the bench's state at t = 0. */
    virtual SimTK::State makeInitialState() = 0;
    /** Output channels in MODEL.md §9 naming and SI units. */
    const std::vector<Signal>& getSignals() const { return signals_; }
    /** The discrete mode at s for a failure message; "?" if the bench names none. */
    virtual std::string describeMode(const SimTK::State& s) const { return "?"; }

protected:
    Rig() : plant_(std::make_unique<Plant>()) {}
    std::unique_ptr<Plant> plant_;  ///< the bench's one system, built first
    std::vector<Signal> signals_;   ///< filled by the bench's constructor
};

}  // namespace amt
