/** @file
Plant: the one Simbody system every subsystem of the model is built into —
matter (shafts, pistons, tappets, plates), custom forces, the auxiliary-state
subsystem (hydraulic Z states and modes), the event log, input breakpoints
and the energy account that closes over all of them. */
#pragma once

#include "model/AuxStateSubsystem.h"
#include "model/EventLog.h"
#include "model/SimbodyGuard.h"

#include <functional>
#include <string>
#include <vector>

namespace amt {

/** Energy account [J]; integrals run from the initial state. */
struct EnergyAccount {
    double kinetic = 0;        ///< ½ Σ m v² + ½ Σ J ω² (Simbody)
    double elastic = 0;        ///< potential energy of all force elements (springs)
    double fluid = 0;          ///< energy stored in oil compressibility (hydraulics)
    double inputWork = 0;      ///< ∫ Σ input power dt: torque sources, loads (negative), pumps
    double dampingLoss = 0;    ///< ∫ viscous dissipation dt (shafts, bearings, pistons)
    double clutchLoss = 0;     ///< ∫ Tc·ω_slip dt while slipping
    double frictionLoss = 0;   ///< ∫ Coulomb-type dissipation dt (seals, synchronisers)
    double hydraulicLoss = 0;  ///< ∫ throttling dissipation dt (orifices, lines)
    double impulseLoss = 0;    ///< kinetic energy removed by impulses (locks, impacts)
    double stored() const { return kinetic + elastic + fluid; }
    double dissipated() const {
        return dampingLoss + clutchLoss + frictionLoss + hydraulicLoss + impulseLoss;
    }
};

/** Where a registered power goes in the EnergyAccount. */
enum class EnergyChannel { Input, Damping, ClutchSlip, Friction, Hydraulic };

class Plant {
public:
    using StateFunction = std::function<double(const SimTK::State&)>;

    /** @param energyScale typical size of the energy integrals [J], for the
    integrator's error weights (1 kJ suits the car driveline). */
    explicit Plant(double energyScale = 1.0);
    Plant(const Plant&) = delete;
    Plant& operator=(const Plant&) = delete;

    SimTK::MultibodySystem& updSystem() { return system_; }
    const SimTK::MultibodySystem& getSystem() const { return system_; }
    SimTK::SimbodyMatterSubsystem& updMatter() { return matter_; }
    const SimTK::SimbodyMatterSubsystem& getMatter() const { return matter_; }
    SimTK::GeneralForceSubsystem& updForces() { return forces_; }
    AuxStateSubsystem& updAux() { return aux_; }
    const AuxStateSubsystem& getAux() const { return aux_; }
    EventLog& updEventLog() { return log_; }
    const EventLog& getEventLog() const { return log_; }

    /** Registers a power [W] (input power for Input, a dissipation rate ≥ 0
    for the others); evaluated at Acceleration stage and integrated. */
    void addPower(EnergyChannel channel, StateFunction power);
    /** Registers non-mechanical stored energy [J] (e.g. oil compression). */
    void addFluidEnergy(StateFunction energy);
    /** A unilateral (rigid) constraint whose mode another element's event can
    make inconsistent: `force` [N] is its contact force while closed (+inf
    when open), `release` opens it (and logs the change), `touch` (optional)
    performs its impact if it is open at a shut gap and closing (returns
    whether it acted). */
    struct Releasable {
        StateFunction force;
        std::function<void(SimTK::State&)> release;
        std::function<bool(SimTK::State&)> touch;
    };
    void addReleasable(Releasable r);
    /** After an event handler changed modes or velocities, restores
    complementarity: opens, one at a time and most tensile first, every
    closed constraint whose force is below −tol [N], until none is. An
    element's own release witness (F falling through 0) cannot see a force
    that is already negative when another element's handler returns — a
    tappet stopped by its stop while it still carried the piston would
    otherwise hold the piston there forever. Then lets every open one left
    at a shut gap with a closing speed make its impact (a piston turned back
    at a zero gap would otherwise pass through its tappet). Repeats until
    nothing changes; returns the number of changes; leaves the state
    realized to Acceleration. */
    int restoreConsistency(SimTK::State& s, double tol = 1e-9) const;
    /** Times of input kinks or jumps: the integrator stops there. */
    void addBreakpoints(const std::vector<double>& times);
    /** Z index (in the aux subsystem) that impulse handlers add losses to. */
    int getImpulseLossSlot() const { return energyFirst_ + int(EnergyChannel::Hydraulic) + 1; }

    /** Ends construction (realizes topology and model); returns the default
    state. Throws std::logic_error if called twice. */
    SimTK::State finalize();
    bool isFinalized() const { return finalized_; }
    void requireOpen(const char* what) const;

    /** Energy account of a state (realizes it to Dynamics stage). */
    EnergyAccount getEnergy(const SimTK::State& s) const;

private:
    class Breakpoints;
    void energyDerivative(const SimTK::State& s, SimTK::VectorView zdot) const;

    SimTK::MultibodySystem system_;
    SimTK::SimbodyMatterSubsystem matter_;
    SimTK::GeneralForceSubsystem forces_;
    AuxStateSubsystem aux_;
    EventLog log_;
    std::vector<std::pair<EnergyChannel, StateFunction>> powers_;
    std::vector<StateFunction> fluid_;
    std::vector<double> breakpoints_;
    std::vector<Releasable> releasables_;
    int energyFirst_ = -1;
    bool finalized_ = false;
};

} // namespace amt
