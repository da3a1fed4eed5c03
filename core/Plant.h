/** @file
Plant: the one Simbody system every subsystem of the model is built into —
matter (shafts, pistons, tappets, plates), custom forces, the auxiliary-state
subsystem (hydraulic Z states and modes), the event log, input breakpoints
and the energy account that closes over all of them.

Energy boundary. The account's inputs (EnergyChannel::Input) are the works
that cross the plant's boundary and only those: engine and load torques on
the shafts, the imposed clutch-actuator pressure on its piston (p_cp·Acp·ẋc1),
the valves' supply and tank ports (ps·q_s − p0·q_t) and solenoid forces
(kf|i|·v_v), an imposed fork force. Inside, each element books its own stores
(bodies, spools and oil columns: kinetic; springs: elastic; oil and hose
compression: fluid) and losses (viscous, clutch slip, Coulomb, throttling,
line friction, impulses); the power at a port joining two elements of the
plant (valve → line → chamber, oil → piston) is booked by neither, since it
cancels. What the model's equations exchange without a store or a loss
(EnergyChannel::Exchange) is booked with its own label. The balance
inputWork = Δstored + dissipated then holds to the integrator's accuracy;
EnergyAccount::relativeResidual divides the residual by the throughput (the
sum of the magnitudes of every work and loss term). */
#pragma once

#include "core/AuxStateSubsystem.h"
#include "core/CouplingAccount.h"
#include "core/EventLog.h"
#include "core/NonCopyable.h"
#include "core/SimbodyGuard.h"

#include <functional>
#include <string>
#include <vector>

namespace amt {

/** Where a registered power goes in the EnergyAccount. Input is work across
the plant's boundary (torque sources and loads, imposed pressures acting on
pistons, the valves' supply and tank ports, solenoid forces). Exchange is
work that the model's own equations create or destroy without a store or a
loss to put it in — a non-potential lever, force areas that differ from
volume areas, the small-strain compressibility term of a moving chamber
wall — booked so that the account closes; it counts as supplied work. The
others are dissipation rates (≥ 0 except where a term's doc says why not). */
enum class EnergyChannel { Input, Damping, ClutchSlip, Friction, Hydraulic, Exchange };

/** Which total a registered stored energy adds to. */
enum class EnergyStore { Kinetic, Elastic, Fluid };

/** One labelled item of an EnergyAccount [J]: a work or loss integral
(Kind::Power, in `channel`), an impulsive loss (Kind::Impulse) or the value
of a store (Kind::Store, in `store`). Registrations without a label are
grouped per channel under an empty label. */
struct EnergyTerm {
    enum class Kind { Power, Impulse, Store };
    std::string label;
    Kind kind = Kind::Power;
    EnergyChannel channel = EnergyChannel::Input;
    EnergyStore store = EnergyStore::Fluid;
    double value = 0;
};

/** Energy account [J]; integrals run from the initial state.

Balance: inputWork = Δ stored() + dissipated(), exactly along the model's
solution; inputWork includes exchangeWork (see EnergyChannel), so code that
checks inputWork − Δstored − dissipated closes over every channel. */
struct EnergyAccount {
    double kinetic = 0;    ///< ½ Σ m v² + ½ Σ J ω² (Simbody) + registered kinetic stores (spools, oil columns)
    double elastic = 0;    ///< potential energy of all force elements (springs) + registered elastic stores
    double fluid = 0;      ///< energy stored in oil compressibility (hydraulics)
    double inputWork = 0;  ///< ∫ (boundary + exchange) power dt: torque sources, loads (negative), pumps
    double boundaryWork = 0;        ///< the Input-channel part of inputWork [J]
    double exchangeWork = 0;        ///< the Exchange-channel part of inputWork [J]
    double dampingLoss = 0;         ///< ∫ viscous dissipation dt (shafts, bearings, pistons, spools)
    double clutchLoss = 0;          ///< ∫ Tc·ω_slip dt while slipping
    double frictionLoss = 0;        ///< ∫ Coulomb-type dissipation dt (seals, synchronisers)
    double hydraulicLoss = 0;       ///< ∫ throttling dissipation dt (orifices, lines, flow forces)
    double impulseLoss = 0;         ///< energy removed by impulses (locks, impacts, spool stops)
    std::vector<EnergyTerm> terms;  ///< the breakdown (same order for every state of one plant)
    double stored() const { return kinetic + elastic + fluid; }
    double dissipated() const { return dampingLoss + clutchLoss + frictionLoss + hydraulicLoss + impulseLoss; }
    /** inputWork − Δstored − dissipated from `initial` to this account [J]. */
    double residual(const EnergyAccount& initial) const;
    /** Total throughput from `initial` [J]: Σ |ΔW| over every work, loss and
    impulse term (not the stores) — each boundary input, each exchange term
    and each loss counted once with its magnitude, so that sources and sinks
    of opposite sign (engine and road load) do not cancel. The denominator of
    relativeResidual: the stored totals are left out because the car's
    kinetic energy (MJ) would make any residual look small. */
    double throughput(const EnergyAccount& initial) const;
    /** |residual| / throughput (0 when nothing flowed). */
    double relativeResidual(const EnergyAccount& initial) const;
};

class Plant;

/** Handle of a labelled impulsive-loss term of a Plant (Plant::addImpulseTerm),
for Plant::bookImpulseLoss. A default-constructed handle names no term. */
class ImpulseTerm {
public:
    ImpulseTerm() = default;
    bool isValid() const { return plant_ != nullptr; }

private:
    friend class Plant;
    ImpulseTerm(const Plant& plant, int term) : plant_(&plant), term_(term) {}
    const Plant* plant_ = nullptr;
    int term_ = -1;  // index into the plant's integrals
};

class Plant : private NonCopyable {
public:
    using StateFunction = std::function<double(const SimTK::State&)>;

    /** @param energyScale typical size of the energy integrals [J], for the
    integrator's error weights (1 kJ suits the car driveline). */
    explicit Plant(double energyScale = 1.0);

    SimTK::MultibodySystem& updSystem() { return system_; }
    const SimTK::MultibodySystem& getSystem() const { return system_; }
    SimTK::SimbodyMatterSubsystem& updMatter() { return matter_; }
    const SimTK::SimbodyMatterSubsystem& getMatter() const { return matter_; }
    SimTK::GeneralForceSubsystem& updForces() { return forces_; }
    AuxStateSubsystem& updAux() { return aux_; }
    const AuxStateSubsystem& getAux() const { return aux_; }
    EventLog& updEventLog() { return log_; }
    const EventLog& getEventLog() const { return log_; }

    /** Registers a power [W] (input power for Input and Exchange, a
    dissipation rate for the others); evaluated at Acceleration stage and
    integrated. Powers with the same channel and `label` share one integral
    (e.g. "supply_work" of both valves); an empty label groups the channel's
    unlabelled ones. */
    void addPower(EnergyChannel channel, StateFunction power, const std::string& label = {});
    /** Registers stored energy [J] not known to Simbody's force elements
    (oil compression, a spool's mass and spring, an oil column's inertia). */
    void addStoredEnergy(EnergyStore store, StateFunction energy, const std::string& label = {});
    void addFluidEnergy(StateFunction energy, const std::string& label = {}) {
        addStoredEnergy(EnergyStore::Fluid, std::move(energy), label);
    }
    /** Declares a labelled impulsive-loss integral (before finalize); returns
    the handle for bookImpulseLoss. */
    ImpulseTerm addImpulseTerm(const std::string& label);
    /** Adds `energy` [J] lost in a non-smooth event to the term `term` (from
    this plant's addImpulseTerm), after finalize; std::logic_error otherwise. */
    void bookImpulseLoss(SimTK::State& s, const ImpulseTerm& term, double energy) const;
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
    /** Declares a coupling of two elements whose sides' powers are checked
    against each other outside the integrator (core/CouplingAccount.h); it
    adds no state, so the run is unchanged. */
    void addCouplingPort(CouplingPort port) { couplings_.push_back(std::move(port)); }
    const std::vector<CouplingPort>& getCouplingPorts() const { return couplings_; }
    /** Times of input kinks or jumps: the integrator stops there. */
    void addBreakpoints(const std::vector<double>& times);
    /** The one-state Z block that impulse handlers add losses to (the
    unlabelled impulse term): `getImpulseLossSlot().upd(s)[0] += loss`. */
    const ZBlock& getImpulseLossSlot() const { return impulseSlot_; }

    /** Ends construction (realizes topology and model); returns the default
    state. Throws std::logic_error if called twice. */
    SimTK::State finalize();
    bool isFinalized() const { return finalized_; }
    void requireOpen(const char* what) const;

    /** Energy account of a state (realizes it to Dynamics stage). */
    EnergyAccount getEnergy(const SimTK::State& s) const;

private:
    class Breakpoints;
    struct Store {
        EnergyStore store;
        StateFunction energy;
        std::string label;
    };
    int termFor(EnergyTerm::Kind kind, EnergyChannel channel, const std::string& label);
    void energyDerivative(const SimTK::State& s, SimTK::VectorView zdot) const;

    SimTK::MultibodySystem system_;
    SimTK::SimbodyMatterSubsystem matter_;
    SimTK::GeneralForceSubsystem forces_;
    AuxStateSubsystem aux_;
    EventLog log_;
    std::vector<std::pair<int, StateFunction>> powers_;  // (term, power)
    std::vector<EnergyTerm> integrals_;                  // Power and Impulse terms, one Z each
    std::vector<Store> stores_;
    std::vector<double> breakpoints_;
    std::vector<Releasable> releasables_;
    std::vector<CouplingPort> couplings_;
    double energyScale_ = 1;
    ZBlock impulseSlot_;  // the unlabelled impulse term (Z, allocated at construction)
    ZBlock energy_;       // one Z per integrals_ entry (allocated by finalize)
    bool finalized_ = false;
};

}  // namespace amt
