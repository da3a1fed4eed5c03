/** @file
DrivelineConfig: what the driveline (model/Driveline.h) is built from besides
its Parameters — the topology (what sets the clutch capacity, what shifts the
gearbox), the imposed input tables, the gear schedule and the initial state.
Plain data: studies/DrivelineSetup.h maps a scenario onto it; a test or a
study may fill it directly. */
#pragma once

#include "core/Table.h"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace amt {

/** What sets the clutch capacity TcM (MODEL.md §2–3). */
enum class ClutchDrive {
    FullClamp,         ///< TcM(fc0): the diaphragm spring's full clamp, no input
    CapacityTable,     ///< TcM(t) = clutchInput(t) [N·m]
    NormalForceTable,  ///< TcM(nc(t)) through the transmissibility curve, nc(t) = clutchInput(t) [N]
    /** The clutch actuator (model/ClutchActuator) in the same Plant, driven by
    pcp(t) = clutchInput(t) [Pa]: TcM(nc) of its plate clamp load. */
    ActuatorPressure,
};

/** What shifts the gearbox. */
enum class GearboxDrive {
    FixedGear,  ///< the initial gear throughout
    Schedule,   ///< gearSchedule switches the gear constraint at its times (inelastic dog-clutch impulse)
    /** The gearbox hydraulics (MODEL.md §4) driven by the valve currents
    current1, current2 and the gear automaton (MODEL.md §5) on the same piston
    and gear pair; rank selects the gears of the next synchronisation. */
    Automaton,
};

/** The actuator commands a sampled controller may write instead of their
tables (control/ControlLoop.h): engine torque request T_e [N·m], clutch
actuator pressure p_cp [Pa], valve currents i_1, i_2 [A], and the rank the
gear selector sets (1..3, the second actuator of MODEL.md §5). */
enum class Command { EngineTorque = 0, ClutchPressure, Current1, Current2, Rank };
constexpr int kNumCommands = 5;
/** The input name of a command: T_e, p_cp, i_1, i_2, rank (the gear selector, 1..3). */
inline const char* commandName(Command c) {
    static const char* names[kNumCommands] = {"T_e", "p_cp", "i_1", "i_2", "rank"};
    return names[int(c)];
}
/** The SI unit of a command: N*m, Pa, A or - (rank). */
inline const char* commandUnit(Command c) {
    static const char* units[kNumCommands] = {"N*m", "Pa", "A", "A", "-"};
    return units[int(c)];
}

/** The clutch at t = 0. */
enum class InitialClutch {
    Locked,    ///< c1 and c2 turn together (needs |T^c| <= TcM at t = 0)
    Slipping,  ///< in the direction of ωc1 − ωc2
    Open,      ///< slipping and transmitting nothing (needs TcM = 0 at t = 0)
};

/** The initial state of the driveline (Driveline::makeInitialState). */
struct DrivelineInitial {
    double omegaE = 0.0;                           ///< engine speed ωe = ωc1 [rad/s]
    int gear = 0;                                  ///< engaged gear [-], 0 = neutral, 1..6
    InitialClutch clutch = InitialClutch::Locked;  ///< clutch mode
    bool steady = true;                            ///< start from the quasi-steady shaft twists of the inputs at t = 0
    /// Secondary-shaft speed ωg2 = ωw [rad/s]; unset: ωe/r_gear (ωe/r1 in neutral).
    std::optional<double> omegaW;
};

/** The driveline's topology, inputs and initial state. A table left empty
is not given: the engine and load torques are then 0 and the rank 1. Every
given table's breakpoints are solver stops. The input effects of the
parameters (model/InputEffects.h) are applied by the Driveline, not here. */
struct DrivelineConfig {
    ClutchDrive clutch = ClutchDrive::FullClamp;
    GearboxDrive gearbox = GearboxDrive::FixedGear;
    Table1D engineTorque;  ///< Te(t) [N·m] on the engine
    Table1D loadTorque;    ///< Tw(t) [N·m] against the wheels (or the vehicle with the `tyre` effect)
    /// T_cM [N·m], n_c [N] or p_cp [Pa] versus t, as `clutch` says (none with FullClamp).
    Table1D clutchInput;
    Table1D current1, current2;  ///< valve currents i1(t), i2(t) [A] (Automaton only)
    Table1D rank;                ///< automaton rank(t) [-], 1..3, rounded (Automaton only; empty: 1)
    /// Gear changes (time [s], gear 0..6), times increasing (Schedule only).
    std::vector<std::pair<double, int>> gearSchedule;
    DrivelineInitial initial;
    /// Where the configuration came from (a scenario file), naming InputErrors of the initial state.
    std::string origin;
};

}  // namespace amt
