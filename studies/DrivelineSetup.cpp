#include "studies/DrivelineSetup.h"

#include "core/InputError.h"
#include "model/InputEffects.h"

#include <algorithm>
#include <string>

namespace amt {

namespace {

/** The scenario's table `name`, or an empty one (not given). */
Table1D tableOf(const Scenario& sc, const char* name) {
    const auto it = sc.inputs.find(name);
    return it == sc.inputs.end() ? Table1D() : it->second;
}

}  // namespace

DrivelineConfig drivelineConfig(const Scenario& sc) {
    DrivelineConfig c;
    c.origin = sc.origin;
    c.engineTorque = tableOf(sc, "T_e");
    c.loadTorque = tableOf(sc, "T_w");
    if (sc.hasInput("p_cp")) {
        for (const char* other : {"T_cM", "n_c"})
            if (sc.hasInput(other))
                throw InputError(sc.origin, 0, std::string("inputs.") + other,
                                 "give the clutch as one of T_cM (capacity), n_c (normal force) or p_cp "
                                 "(actuator pressure), not several");
    }
    if (sc.hasInput("T_cM")) {
        c.clutch = ClutchDrive::CapacityTable;
        c.clutchInput = tableOf(sc, "T_cM");
    } else if (sc.hasInput("n_c")) {
        c.clutch = ClutchDrive::NormalForceTable;
        c.clutchInput = tableOf(sc, "n_c");
    } else if (sc.hasInput("p_cp")) {
        c.clutch = ClutchDrive::ActuatorPressure;
        c.clutchInput = tableOf(sc, "p_cp");
    }
    const bool hasI1 = sc.hasInput("i_1"), hasI2 = sc.hasInput("i_2");
    if (hasI1 != hasI2)
        throw InputError(sc.origin, 0, hasI1 ? "inputs.i_2" : "inputs.i_1",
                         "the gearbox valves need both currents i_1 and i_2 (A)");
    if (!hasI1 && sc.hasInput("rank"))
        throw InputError(sc.origin, 0, "inputs.rank", "rank selects the automaton's gears: give i_1 and i_2 too");
    if (hasI1) {
        if (!sc.gearSchedule.empty())
            throw InputError(sc.origin, 0, "gear_schedule",
                             "with valve currents i_1, i_2 the gear automaton shifts; give either the "
                             "currents or a gear_schedule, not both");
        c.gearbox = GearboxDrive::Automaton;
        c.current1 = tableOf(sc, "i_1");
        c.current2 = tableOf(sc, "i_2");
        c.rank = tableOf(sc, "rank");
    } else if (!sc.gearSchedule.empty()) {
        c.gearbox = GearboxDrive::Schedule;
        c.gearSchedule = sc.gearSchedule;
    }
    c.initial.omegaE = sc.omegaE0;
    c.initial.gear = sc.gear0;
    // io/Scenario checks the word: locked | slipping | open.
    c.initial.clutch = sc.clutch0 == "locked" ? InitialClutch::Locked
                       : sc.clutch0 == "open" ? InitialClutch::Open
                                              : InitialClutch::Slipping;
    c.initial.steady = sc.steady;
    c.initial.omegaW = sc.omegaW0;
    return c;
}

Scenario withControllerCommands(const Scenario& sc, const Controller& c) {
    Scenario out = sc;
    std::vector<double> x(std::max(c.numStates(), 1)), u(std::max<std::size_t>(c.outputs().size(), 1));
    c.initialize(x.data(), u.data());
    bool gearbox = false;
    for (std::size_t j = 0; j < c.outputs().size(); ++j) {
        const Command cmd = c.outputs()[j];
        gearbox = gearbox || cmd == Command::Current1 || cmd == Command::Current2 || cmd == Command::Rank;
        out.inputs.emplace(commandName(cmd), Table1D::constant(u[j]));  // a given table is kept
    }
    if (gearbox)
        for (const char* i : {"i_1", "i_2"}) out.inputs.emplace(i, Table1D::constant(0.0));
    if (gearbox && !out.gearSchedule.empty())
        throw InputError(sc.origin, 0, "gear_schedule",
                         "the controller drives the gearbox valves: no gear_schedule with it");
    return out;
}

Scenario actingInputs(const Scenario& sc, const EffectsParams& e) {
    Scenario a = sc;
    if (auto it = a.inputs.find("T_e"); it != a.inputs.end()) it->second = actingEngineTorque(it->second, e);
    for (const char* name : {"i_1", "i_2"})
        if (auto it = a.inputs.find(name); it != a.inputs.end()) it->second = actingValveCurrent(it->second, e);
    return a;
}

}  // namespace amt
