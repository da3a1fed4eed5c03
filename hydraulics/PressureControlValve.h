/** @file
PressureControlValve: the gearbox actuator's single-stage pressure-control
servovalve (paper eqs. 6–8, MODEL.md §4.1) as a block of auxiliary Simbody Z
states [xv, vv, pc] with located spool stroke-limit events. */
#pragma once

#include "core/InputSource.h"
#include "core/NonCopyable.h"
#include "core/ParamSpec.h"
#include "core/Plant.h"
#include "core/ZenoGuard.h"
#include "hydraulics/Oil.h"

#include <functional>
#include <string>

namespace amt {

/// Pressure-control servovalve (MODEL.md §4.1, paper Table III); lines as in core/ParamSpec.h.
#define AMT_VALVE_PARAMS(X)                                                                             \
    X(double, mv, 0.021, "kg", Paper, Positive, "spool mass")                                           \
    X(double, kv, 2700, "N/m", Paper, Positive, "spool spring stiffness")                               \
    X(double, fv0, -3.33, "N", Paper, Finite, "spool spring preload")                                   \
    X(double, ps, 50e5, "Pa", Paper, Positive, "supply pressure")                                       \
    X(double, p0, 0, "Pa", Paper, Finite, "tank pressure")                                              \
    X(double, kf, 9, "N/A", Paper, Positive, "solenoid force gain")                                     \
    X(double, xvd, 8.5e-4, "m", Paper, Finite, "dumping edge spool position")                           \
    X(double, xvf, 9.0e-4, "m", Paper, Finite, "filling edge spool position")                           \
    X(double, cd, 0.6, "-", Paper, Positive, "port discharge coefficient")                              \
    X(double, cdb, 0.32, "-", Paper, NonNegative, "steady flow-force coefficient")                      \
    X(double, no, 2, "-", Paper, Positive, "number of ports")                                           \
    X(double, Ac, 2.63e-6, "m^2", Paper, Positive, "spool feedback area")                               \
    X(double, Ac0, 2.99e-6, "m^2", Paper, Positive, "sensing chamber area")                             \
    X(double, Vc0, 1.66e-4, "m^3", Paper, Positive, "sensing chamber volume (as printed)")              \
    X(double, Aoc, 7.85e-7, "m^2", Paper, Positive, "sensing orifice area")                             \
    X(double, noc, 4, "-", Paper, Positive, "number of sensing orifices")                               \
    X(double, cdoc, 0.6, "-", Paper, Positive, "sensing orifice discharge coefficient")                 \
    X(double, w, 3e-3, "m", Chosen, Positive, "port area gradient: Ad = w*(xvd - x), Af = w*(x - xvf)") \
    X(double, bv, 30, "N s/m", Chosen, NonNegative, "spool viscous damping")                            \
    X(double, xv_min, -1.5e-3, "m", Chosen, Finite, "spool stroke lower limit")                         \
    X(double, xv_max, 1.5e-3, "m", Chosen, Finite, "spool stroke upper limit")

/// Pressure-control servovalve (MODEL.md §4.1, paper Table III).
struct ValveParams {
    AMT_VALVE_PARAMS(AMT_PARAM_FIELD)
};

/** Numerical and modelling options of one valve (ValveParams holds the
physical values, MODEL.md §4.1). */
struct PressureControlValveOptions {
    /** Laminar transition Δp of the metering edges [Pa] (Orifice.h). With the
    valve's area gradient the edges pass Re ≈ 10 (hydraulic diameter twice the
    opening) at a few hundred Pa for 10–50 µm openings; 1 kPa is ≤ 0.03 % of
    the working drops (MPa) and leaves the characteristic untouched. */
    double dpLaminarPorts = 1e3;
    /** Critical Reynolds number of the sensing orifice: its laminar transition
    Δp follows from Aoc, cdoc, ρ, ν (≈ 300 Pa for Re = 10, a 1 mm hole). */
    double reCriticalSensing = 10;
    /** Simbody's relative localisation window of the stop events (see
    eventWindowFor in core/WitnessEvent.h); 0.1 is Simbody's default. */
    double localizationWindow = 0.1;
    /** More stop mode changes than this within zenoWindow seconds is
    reported as chattering (SimulationError). */
    int zenoLimit = 50;
    double zenoWindow = 1e-9;  ///< [s]
};

/** One servovalve k. States (paper eqs. 6, 7):

    ẋv = vv
    mv v̇v = Fe − kv xv + fv0 − bv vv + Fb − Ac pc            (6)
    Fe = kf |i|,   Fb = 2 no cdb [Ad(xv)(pu − p0) − Af(xv)(ps − pu)]
    ṗc = β_eff(pc)/(Vc0 − Ac0 xv) · (qoc + Ac0 vv)            (7)
    qoc = noc cdoc Aoc sign(pu − pc) √(2|pu − pc|/ρ)          (7, regularised)
    qu  = −no cd Ad √(2(pu − p0)/ρ) | 0 | +no cd Af √(2(ps − pu)/ρ)   (8)

with Ad = w·(xvd − xv)⁺, Af = w·(xv − xvf)⁺ (MODEL.md §4.1) and the
square-root laws regularised below a small Δp (Orifice.h). β_eff(pc) is the
oil's pressure-dependent bulk modulus (cavitation, Oil.h).

Spool stroke limits xv_min ≤ xv ≤ xv_max are unilateral stops (logged as
`contact:<name>.xv_min` / `contact:<name>.xv_max`, states open / closed):
- free, xv reaches a limit (located witness xv_max − xv or xv − xv_min): the
  spool stops dead (inelastic impact: vv = 0, its kinetic energy goes to the
  plant's impulse-loss account, xv is put on the limit); if the net force
  pushes into the stop the stop closes, else the spool leaves freely;
- closed: ẋv = v̇v = 0 (the stop's reaction cancels the net force) until the
  net force on the spool (with vv = 0) reverses — a located witness — and
  the stop opens.

Ports: the user-port pressure pu is read from a function set with
setUserPressure() before Plant::finalize() (the pipeline's inlet pressure).
The flow out of the user port into the line is qu − qoc (getDeliveredFlow):
the sensing chamber is fed from the user port, so oil is conserved.

Energy (registered with the plant; the user port's power pu·(qu − qoc) is
the line's inlet power and is booked by neither side):
- boundary inputs: supply and tank ports ps·q_s − p0·q_t ("supply_work"),
  solenoid force Fe·ẋv ("solenoid_work");
- stores: spool ½mv·vv² ("valve_spool_kinetic"), spring and preload
  ½kv·xv² − fv0·xv ("valve_spring"), sensing-chamber oil Vc·E(pc)
  ("valve_sensing_fluid");
- losses: spool damping bv·vv² ("valve_damping_loss"), metering edges
  q_s(ps − pu) + q_t(pu − p0) ("valve_throttling_loss"), sensing orifice
  qoc(pu − pc) ("valve_sensing_loss"), flow force −Fb·ẋv
  ("valve_flow_force_loss", below), stop impacts ("valve_stop_impact_loss");
- exchange: the paper's pressure area Ac differs from its volume area Ac0,
  (Ac0 − Ac)·pc·ẋv ("valve_area_mismatch_work"), and eq. 7 is a small-strain
  law: with the stored energy Vc·E(pc) a moving wall adds V̇c·E(pc) to the
  oil beyond the piston work −pc·V̇c ("compressibility_work", O(pc/2β) of it).
Flow force: Fb is the reaction of the jets' momentum (steady flow force),
and the square-root orifice law already counts the whole hydraulic power
q·Δp of a metering edge as dissipated. The work Fb·ẋv done on the spool is
therefore taken out of that jet power, so the edge's heat is q·Δp − Fb·ẋv:
−Fb·ẋv is booked as a (sign-indefinite) hydraulic loss. Fb acts to close the
open port, so the term is positive while the spool opens a port (it pushes
against the jet) and negative while the jet pushes it closed. */
class PressureControlValve : private NonCopyable {
public:
    using Current = InputSource;                                      ///< i(t) [A], or a held command
    using PortPressure = std::function<double(const SimTK::State&)>;  ///< [Pa]

    /** Registers the Z block "<name>" [xv, vv, pc] (scales 1e-3 m, 0.1 m/s,
    1e6 Pa), the stop mode and the stop events. Initial state: spool at rest
    at its no-current position fv0/kv (within the stroke), pc = p0.
    @throws std::invalid_argument for an inconsistent ValveParams */
    PressureControlValve(std::string name, Plant& plant, const ValveParams& p, const OilModel& oil, Current current,
                         const PressureControlValveOptions& opt = {});

    /** Sets the user-port pressure source (required before finalize). */
    void setUserPressure(PortPressure pu);

    const std::string& getName() const { return name_; }
    const ValveParams& getParams() const { return p_; }
    const ZBlock& getZBlock() const { return z_; }  ///< [xv, vv, pc]

    // ---- states and port quantities (Acceleration stage of the port's source is not needed) ----
    double getCurrent(const SimTK::State& s) const { return current_(s); }  ///< i [A]
    double getXv(const SimTK::State& s) const;                              ///< spool position [m]
    double getVv(const SimTK::State& s) const;                              ///< spool speed [m/s]
    double getPc(const SimTK::State& s) const;                              ///< sensing chamber pressure [Pa]
    double getUserPressure(const SimTK::State& s) const;                    ///< pu [Pa] (from the port)
    /** qu [m³/s], paper eq. 8: > 0 filling from supply, < 0 dumping to tank,
    0 in the overlap dead zone xvd < xv < xvf. */
    double getFlow(const SimTK::State& s) const;
    double getSensingFlow(const SimTK::State& s) const;           ///< qoc [m³/s], user port → sensing chamber
    double getDeliveredFlow(const SimTK::State& s) const;         ///< qu − qoc [m³/s] into the line
    double getSupplyFlow(const SimTK::State& s) const;            ///< flow drawn from the supply ps [m³/s]
    double getTankFlow(const SimTK::State& s) const;              ///< flow returned to the tank p0 [m³/s]
    double getBernoulliForce(const SimTK::State& s) const;        ///< Fb [N] (paper eq. 6)
    double getElectromagneticForce(const SimTK::State& s) const;  ///< Fe = kf|i| [N]
    /** Fe − kv xv + fv0 − bv vv + Fb − Ac pc [N]: the spool's net force
    without the stop reaction. */
    double getNetForce(const SimTK::State& s) const;
    /** Stop reaction force [N] (> 0 pushes +x): −net force while a stop is
    closed, else 0. */
    double getStopForce(const SimTK::State& s) const;
    /** −1 lower stop closed, +1 upper stop closed, 0 free. */
    int getStop(const SimTK::State& s) const;
    /** Throttling dissipation [W] in the metering edges and sensing orifice. */
    double getThrottlingPower(const SimTK::State& s) const;

    // ---- energy (see the class comment) ----
    /** Spool speed ẋv [m/s] the ODE uses: vv when free, 0 on a stop. */
    double getXvRate(const SimTK::State& s) const;
    double getSupplyPower(const SimTK::State& s) const;           ///< ps·q_s [W]
    double getTankPower(const SimTK::State& s) const;             ///< −p0·q_t [W]
    double getSolenoidPower(const SimTK::State& s) const;         ///< Fe·ẋv [W]
    double getDampingPower(const SimTK::State& s) const;          ///< bv·vv² [W]
    double getMeteringLoss(const SimTK::State& s) const;          ///< q_s(ps − pu) + q_t(pu − p0) [W]
    double getSensingLoss(const SimTK::State& s) const;           ///< qoc(pu − pc) [W]
    double getFlowForceLoss(const SimTK::State& s) const;         ///< −Fb·ẋv [W]
    double getAreaMismatchPower(const SimTK::State& s) const;     ///< (Ac0 − Ac)·pc·ẋv [W]
    double getCompressibilityPower(const SimTK::State& s) const;  ///< V̇c·E(pc) [W]
    double getSpoolKineticEnergy(const SimTK::State& s) const;    ///< ½mv·vv² [J]
    double getSpringEnergy(const SimTK::State& s) const;          ///< ½kv·xv² − fv0·xv [J]
    double getSensingFluidEnergy(const SimTK::State& s) const;    ///< Vc·E(pc) [J]

    /** Steady-state user pressure of paper Fig. 6 for current i [A] with the
    spool resting at the filling edge (rising = true) or the dumping edge:
    max(0, (kf|i| + fv0 − kv·x_edge)/Ac), capped at ps [Pa]. */
    double calcSteadyPressure(double i, bool rising) const;

    /** Writes [xv, vv, pc] and sets the stop mode from the position (a stop
    is closed if xv is on it and the net force pushes into it). */
    void setState(SimTK::State& s, double xv, double vv, double pc) const;
    /** Re-derives the stop mode of `s` as setState does. */
    void initializeMode(SimTK::State& s) const;

    int getNumStopEvents() const { return stopEvents_; }  ///< stop closings + openings + impacts
    int getNumImpacts() const { return impacts_; }

private:
    /** Free spool: witness xv_max − xv (side +1) or xv − xv_min (side −1)
    falling through zero: the spool hits a stop. */
    double arrivalWitness(const SimTK::State& s, int side) const;
    void onArrival(SimTK::State& s, int side) const;
    /** Stop closed: witness side·(net force) falling through zero: the force
    reverses and the spool leaves the stop. */
    double releaseWitness(const SimTK::State& s) const;
    void onRelease(SimTK::State& s) const;
    void derivative(const SimTK::State& s, SimTK::VectorView zdot) const;
    double netForce(const SimTK::State& s, double xv, double vv, double pc, double pu) const;
    double flow(double xv, double pu) const;
    double sensingFlow(double pu, double pc) const;
    /** Spool spring and sensing-oil energy at (xv, pc) [J]. */
    double potentialEnergy(double xv, double pc) const;
    void log(double t, int stop, const char* from, const char* to) const;

    std::string name_;
    Plant& plant_;
    ValveParams p_;
    OilModel oil_;
    Current current_;
    PortPressure pu_;
    PressureControlValveOptions opt_;
    double kPort_ = 0;   ///< no·cd·√(2/ρ) [m³/(s·m²·√Pa)]
    double kSense_ = 0;  ///< noc·cdoc·Aoc·√(2/ρ) [m³/(s·√Pa)]
    double dptSense_ = 0;
    ZBlock z_;                ///< [xv, vv, pc]
    Mode<int> mode_;          ///< the closed stop: −1 lower, +1 upper, 0 free
    ImpulseTerm impactTerm_;  ///< Plant impulse term of the stop impacts
    mutable int stopEvents_ = 0;
    mutable int impacts_ = 0;
    ZenoGuard zeno_;
};

}  // namespace amt
