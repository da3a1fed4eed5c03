/** @file
ClutchCharacteristic: the clutch actuator alone under a slow pressure sweep
pcp: 0 → pMax → 0 (the release characteristic xc1, xc2, nc, TcM versus pcp),
plus the analytic lift-off point it is checked against. Used by
examples/clutch_characteristic and the tests. */
#pragma once

#include "core/EventLog.h"
#include "core/Simulation.h"
#include "model/ClutchActuator.h"

#include <string>
#include <vector>

namespace amt {

/** The sweep: hold 0 for `hold`, ramp to pMax in `rampTime`, hold, ramp back
in `rampTime`, hold. */
struct ClutchCharacteristicOptions {
    double pMax = 4e6;                                        ///< peak pressure [Pa]
    double rampTime = 40;                                     ///< duration of each ramp [s]
    double hold = 0.1;                                        ///< hold at 0, at pMax and at the end [s]
    SolverOptions solver{"cpodes", 1e-8, 1e-2, 1e-12, 1e-2};  ///< outputDt = sample interval [s]
};

/** One sample. */
struct ClutchCharacteristicRow {
    double t = 0, p_cp = 0, x_c1 = 0, x_c2 = 0;
    double n_c = 0;             ///< quasi-static clamp load (ClutchActuator::getNormalForce) [N]
    double n_c_multiplier = 0;  ///< the plate contact's multiplier [N]
    double T_cM = 0;            ///< TcM(nc) [N·m]
    bool plateClosed = false;
};

struct ClutchCharacteristicResult {
    std::vector<ClutchCharacteristicRow> rows;
    std::vector<LoggedEvent> events;
    EnergyAccount e0, e1;
    RunStats stats;
    double liftOffTime = NAN, liftOffPressure = NAN, liftOffPiston = NAN;  ///< first plate release
    double landingTime = NAN, landingPressure = NAN;                       ///< last plate closure
    int plateEvents = 0, homeEvents = 0, endEvents = 0;
    /** Energy residual W_in − ΔE_stored − E_dissipated [J] and its scale. */
    double energyResidual() const;
    double energyScale() const;
};

/** The pressure table of the sweep (breakpoints are its kinks). */
Table1D clutchSweepTable(const ClutchCharacteristicOptions& o);

/** Runs the sweep on a plant holding only the actuator. */
ClutchCharacteristicResult runClutchCharacteristic(const Parameters& p, const ClutchCharacteristicOptions& o);

/** CSV `p_cp,x_c1,x_c2,n_c,T_cM` (SI), one row per sample. */
std::string clutchCharacteristicCsv(const ClutchCharacteristicResult& r);

/** Piston position x* [m] where the plate lifts: cr(x*)·fcb(x*) = fc0 (bisection
on [0, xc1_max]; NaN if the plate never lifts within the stroke). */
double clutchLiftOffPosition(const Parameters& p);

/** The pressure [Pa] at which the plate lifts in a quasi-static sweep with
pressure rate `pdot` [Pa/s]: Acp·p = fcb(x*) + bc1(v*) with the quasi-static
piston speed v* = Acp·pdot / fcb'(x*). pdot = 0 gives fcb(x*)/Acp, the
friction-free value (2.73 MPa with MODEL.md's values). */
double clutchLiftOffPressure(const Parameters& p, double pdot = 0);

}  // namespace amt
