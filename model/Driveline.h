/** @file
Driveline: the paper's six-inertia drivetrain (MODEL.md §1–2) assembled on a
ShaftNetwork from Parameters and a DrivelineConfig, with its named output
signals. */
#pragma once

#include "core/NonCopyable.h"
#include "core/Signal.h"
#include "model/ClutchActuator.h"
#include "model/DrivelineConfig.h"
#include "model/GearAutomaton.h"
#include "model/GearboxHydraulics.h"
#include "model/Parameters.h"
#include "model/ShaftNetwork.h"

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace amt {

/** Bodies (MobilizedBody::Pin each): e, c1, c2, g1, g2, w. Shafts ec, cg, gw
(paper eq. 2), the bearing loss bg on g1, engine torque Te on e and load −Tw on
w from the configuration's tables, the stick-slip clutch c1–c2 (eqs. 4–5) and
the gear pair g1–g2 with ratios r1..r6 (eq. 11).

The clutch capacity TcM (config.clutch, ClutchDrive): the capacity table, or
the normal-force table through the transmissibility curve
(Parameters::clutchCapacity), or the clutch actuator (MODEL.md §3, model/
ClutchActuator) built into the same Plant: TcM(nc) of its plate clamp load,
driven by the pressure table (signals p_cp, x_c1, x_c2, n_c are added; its
contacts log `contact:plate`, `contact:piston_home`, `contact:piston_end`),
or the full clamp TcM(fc0).

The gearbox (config.gearbox, GearboxDrive): with the automaton the gearbox
hydraulics (MODEL.md §4: two valves, two lines, the piston and tappets,
model/GearboxHydraulics) driven by the valve currents and the gear-engagement
automaton (MODEL.md §5, paper Fig. 5, model/GearAutomaton) are built into the
same Plant: the automaton switches the gear constraints, holds the piston and
drives the synchroniser; the rank table (1..3, default 1) selects the gear
pair of the next synchronisation. Signals i_1 … f_g of MODEL.md §9 are added
and gear_state is the automaton's state. With a schedule the gear constraint
switches at its times (an engagement with a speed mismatch is an inelastic
dog-clutch impulse); a fixed gear stays.

The input effects of the parameters (model/InputEffects.h: engine delay,
valve dead time and hysteresis) act on the configuration's Te and currents. */
class Driveline : private NonCopyable {
public:
    enum Body { E = 0, C1, C2, G1, G2, W };

    /** Called once the plant is assembled and before it is finalized: what a
    sampled controller uses to add its discrete state, its events, its command
    sources (setCommand) and its signals (addSignal). */
    using Attach = std::function<void(Driveline&)>;

    /** @throws std::invalid_argument if the configuration lacks a table its
    topology reads (the clutch input, the valve currents) */
    Driveline(const Parameters& params, const DrivelineConfig& config, const Attach& attach = {});

    /** Drives command `c` from `source` (a held controller output) instead of
    its table; only from the Attach callback. The input effects of the
    parameters are then the source's to apply. @throws std::logic_error after
    construction or if the topology has no such input */
    void setCommand(Command c, InputSource::OfState source);
    /** Drives the load torque T_w from `source` instead of its table (an FMU's
    input, fmu/); only from the Attach callback. @throws std::logic_error after
    construction */
    void setLoadTorque(InputSource::OfState source);
    /** Whether command `c` is driven by a setCommand source. */
    bool isCommanded(Command c) const { return bool(commands_[int(c)]); }
    /** Appends an output channel (only from the Attach callback). */
    void addSignal(Signal signal);

    /** The initial state: speeds from config.initial (ωe = ωc1; ωg2 = ωw =
    its omegaW, default ωe/r_k in gear k, ωe/r1 in neutral; ωc2 = ωg1 = ωe
    through a locked clutch or in neutral, else r_k·ωw), clutch mode (locked,
    or slipping in the direction of ωc1 − ωc2) and gear mode, the clutch
    actuator (if any) settled statically at pcp(0), and with `steady` the
    quasi-steady shaft twists of the inputs at t = 0.
    @throws InputError (config.origin, key initial.clutch) if a locked start
    needs more than the capacity, or an open start has TcM > 0 at t = 0 */
    SimTK::State makeInitialState();

    ShaftNetwork& updNetwork() { return net_; }
    Plant& updPlant() { return *plant_; }
    const Plant& getPlant() const { return *plant_; }
    /** The gearbox hydraulics and automaton with GearboxDrive::Automaton, else nullptr. */
    const GearboxHydraulics* getGearboxHydraulics() const { return hydraulics_.get(); }
    const GearAutomaton* getAutomaton() const { return automaton_.get(); }
    GearAutomaton* updAutomaton() { return automaton_.get(); }
    /** The clutch actuator with ClutchDrive::ActuatorPressure, else nullptr. */
    const ClutchActuator* getClutchActuator() const { return actuator_.get(); }
    const ShaftNetwork& getNetwork() const { return net_; }
    const FrictionClutch& getClutch() const { return *clutch_; }
    const GearPair& getGearbox() const { return *gears_; }
    const Parameters& getParameters() const { return p_; }
    const DrivelineConfig& getConfig() const { return config_; }

    /** Output channels in MODEL.md §9 naming and SI units. */
    const std::vector<Signal>& getSignals() const { return signals_; }
    /** "gear=Engaged1 clutch=locked" for failure messages. */
    std::string describeMode(const SimTK::State& s) const;
    /** Gear state name as in MODEL.md §9 (Engaged<k>, Disengagement<k>,
    Synchro<k> or Neutral). */
    std::string gearStateName(const SimTK::State& s) const;

private:
    class GearSchedule;
    double capacity(const SimTK::State& s) const;
    void buildSignals();

    Parameters p_;
    DrivelineConfig config_;
    DrivelineConfig acting_;        // config_ with the input effects (model/InputEffects)
    std::unique_ptr<Plant> plant_;  // one system for shafts and actuators
    ShaftNetwork net_;
    std::unique_ptr<ClutchActuator> actuator_;       // ClutchDrive::ActuatorPressure
    std::unique_ptr<GearboxHydraulics> hydraulics_;  // GearboxDrive::Automaton
    std::unique_ptr<GearAutomaton> automaton_;       // GearboxDrive::Automaton
    const ShaftSpringDamper* ec_ = nullptr;
    const ShaftSpringDamper* cg_ = nullptr;
    const ShaftSpringDamper* gw_ = nullptr;
    const ShaftSpringDamper* tyre_ = nullptr;  // `tyre` effect only
    int vehicle_ = -1;                         // its vehicle inertia, else −1
    const ViscousLoss* bg_ = nullptr;
    const ExternalTorque* Te_ = nullptr;
    const ExternalTorque* Tw_ = nullptr;
    const FrictionClutch* clutch_ = nullptr;
    const GearPair* gears_ = nullptr;
    std::vector<Signal> signals_;
    std::array<InputSource::OfState, kNumCommands> commands_;  // setCommand sources, else empty
    InputSource::OfState load_;                                // setLoadTorque source, else empty
    bool attaching_ = false;
    SimTK::State default_;
};

}  // namespace amt
