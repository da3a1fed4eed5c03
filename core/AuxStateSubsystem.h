/** @file
AuxStateSubsystem: the Simbody subsystem that owns the model's auxiliary
continuous states (Z) and discrete mode variables.

Hydraulic pressures, spool states, pipeline modes and the energy-bookkeeping
integrals are Z states registered here as named blocks; clutch and gearbox modes
are integer discrete variables (Instance stage, so changing one invalidates the
constraint set as enabling/disabling a constraint does). Derivatives are
evaluated at this subsystem's Acceleration stage, i.e. after the matter
subsystem has computed accelerations and constraint multipliers. */
#pragma once

#include "core/SimbodyGuard.h"

#include <functional>
#include <string>
#include <vector>

namespace amt {

class AuxStateSubsystem : public SimTK::Subsystem {
public:
    /** Computes the time derivative of one Z block. `zdot` has the block's size
    and is the block's slice of the subsystem's ZDot. */
    using Derivative = std::function<void(const SimTK::State&, SimTK::VectorView zdot)>;

    /** Creates the subsystem and adopts it into `system`. */
    explicit AuxStateSubsystem(SimTK::MultibodySystem& system);

    /** Registers a block of Z states (before realizeTopology). `scale` is the
    typical magnitude of each state (e.g. 1e6 Pa for a pressure); its inverse
    becomes the integrator's error weight. Returns the block's first index in
    this subsystem's Z vector. */
    int addZBlock(const std::string& name, const SimTK::Vector& initial,
                  const SimTK::Vector& scale, Derivative derivative);

    /** Registers an integer discrete variable (a mode); returns its handle. */
    int addMode(const std::string& name, int initial);

    int  getMode(const SimTK::State& s, int mode) const;
    /** Sets a mode; invalidates Instance stage and later. */
    void setMode(SimTK::State& s, int mode, int value) const;

    /** The block's slice of the state's Z (read-only / writable). */
    SimTK::VectorView getZBlock(const SimTK::State& s, int first, int n) const;
    SimTK::VectorView updZBlock(SimTK::State& s, int first, int n) const;

    /** Writes each Z state's error weight 1/scale into `s` (call after
    realizeModel; the integrator copies them). */
    void applyZWeights(SimTK::State& s) const;

    int getNumZ() const;
    const std::string& getZName(int i) const;

    class Guts;
private:
    int checkMode(int mode) const;
    const Guts& getGuts() const;
    Guts& updGuts();
};

} // namespace amt
