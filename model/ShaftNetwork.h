/** @file
ShaftNetwork: a small builder for rotational drivelines on Simbody — inertias,
shaft spring-dampers, viscous losses, torque sources, stick-slip clutches and
switchable gear pairs. The paper's drivetrain (model/Driveline) and Modelica's
CoupledClutches benchmark (examples/coupled_clutches) are two instances. */
#pragma once

#include "forces/ClutchFriction.h"
#include "forces/ExternalTorque.h"
#include "forces/ShaftSpringDamper.h"
#include "forces/ViscousLoss.h"
#include "model/AuxStateSubsystem.h"
#include "model/EventLog.h"
#include "model/FrictionClutch.h"
#include "model/GearPair.h"
#include "model/SimbodyGuard.h"

#include <memory>
#include <string>
#include <vector>

namespace amt {

/** Energy account of a network [J]; all integrals run from the initial state. */
struct EnergyAccount {
    double kinetic = 0;          ///< ½ Σ J ω²
    double elastic = 0;          ///< ½ Σ k θ²
    double inputWork = 0;        ///< ∫ Σ T_source·ω dt (loads count negative)
    double dampingLoss = 0;      ///< ∫ (Σ c Δω² + Σ b ω²) dt
    double clutchLoss = 0;       ///< ∫ Σ Tc·ω_slip dt while slipping
    double impulseLoss = 0;      ///< kinetic energy removed by lock/engagement impulses
    double stored() const { return kinetic + elastic; }
    double dissipated() const { return dampingLoss + clutchLoss + impulseLoss; }
};

class ShaftNetwork {
public:
    ShaftNetwork();
    ShaftNetwork(const ShaftNetwork&) = delete;
    ShaftNetwork& operator=(const ShaftNetwork&) = delete;

    /** A rotating body of inertia J [kg·m²] about its own axis: a
    MobilizedBody::Pin on Ground. Returns its index in this network. */
    int addInertia(const std::string& name, double J);
    /** A flexible shaft between inertias a and b (paper eq. 2). */
    const ShaftSpringDamper& addShaft(const std::string& name, int a, int b,
                                      const ShaftSpringDamperParams& p);
    /** A viscous loss b·ω of inertia `body` to ground [N·m·s/rad]. */
    const ViscousLoss& addViscousLoss(const std::string& name, int body, double b);
    /** A prescribed torque on `body`; sign −1 makes it a load. */
    const ExternalTorque& addTorque(const std::string& name, int body,
                                    ExternalTorque::Source torque, double sign = 1.0);
    /** A stick-slip clutch between a and b with kinetic capacity TcM(state). */
    const FrictionClutch& addClutch(const std::string& name, int a, int b,
                                    ClutchFriction::Capacity capacity,
                                    const FrictionClutchSpec& spec = {});
    /** A gear pair ωa = r_k·ωb with one switchable constraint per ratio. */
    const GearPair& addGearPair(const std::string& name, int a, int b,
                                std::vector<double> ratios);
    /** Times at which an input has a kink or a jump: the integrator stops
    there so that no step straddles a discontinuity. */
    void addBreakpoints(const std::vector<double>& times);

    /** Ends construction: realizes topology and returns the default state. */
    SimTK::State finalize();

    /** Sets speed ω [rad/s] and angle of one inertia in `s`. */
    void setSpeed(SimTK::State& s, int body, double omega) const;
    double getSpeed(const SimTK::State& s, int body) const;
    double getAcceleration(const SimTK::State& s, int body) const;

    /** Quasi-steady twists: solves for the shaft twists (angles) that make
    every shaft's relative acceleration zero at the current speeds, inputs and
    modes, so a run starts without a spurious torsional transient. The twists
    enter the accelerations linearly; the Jacobian is built by differences. */
    void settleShafts(SimTK::State& s) const;

    /** Picks each clutch's initial mode from its slip and required torque. */
    void initializeClutches(SimTK::State& s) const;

    /** Energy account (needs Velocity stage). */
    EnergyAccount getEnergy(const SimTK::State& s) const;

    SimTK::MultibodySystem& updSystem() { return system_; }
    const SimTK::MultibodySystem& getSystem() const { return system_; }
    const SimTK::SimbodyMatterSubsystem& getMatter() const { return matter_; }
    const AuxStateSubsystem& getAux() const { return aux_; }
    AuxStateSubsystem& updAux() { return aux_; }
    EventLog& updEventLog() { return log_; }
    const EventLog& getEventLog() const { return log_; }

    int getNumInertias() const { return int(bodies_.size()); }
    const std::string& getInertiaName(int i) const { return names_.at(i); }
    int findInertia(const std::string& name) const;  ///< -1 if absent
    const SimTK::MobilizedBody& getBody(int i) const { return bodies_.at(i); }
    const std::vector<const ShaftSpringDamper*>& getShafts() const { return shafts_; }
    const std::vector<std::unique_ptr<FrictionClutch>>& getClutches() const { return clutches_; }
    const std::vector<std::unique_ptr<GearPair>>& getGearPairs() const { return gears_; }
    /** Z slot (in the aux subsystem) collecting impulse losses. */
    int getImpulseLossSlot() const { return energyFirst_ + 3; }

private:
    class Breakpoints;
    void requireOpen(const char* what) const;
    void energyDerivative(const SimTK::State& s, SimTK::VectorView zdot) const;

    SimTK::MultibodySystem system_;
    SimTK::SimbodyMatterSubsystem matter_;
    SimTK::GeneralForceSubsystem forces_;
    AuxStateSubsystem aux_;
    EventLog log_;
    std::vector<SimTK::MobilizedBody> bodies_;
    std::vector<std::string> names_;
    std::vector<const ShaftSpringDamper*> shafts_;
    std::vector<int> shaftA_, shaftB_;
    std::vector<const ViscousLoss*> losses_;
    std::vector<const ExternalTorque*> torques_;
    std::vector<std::unique_ptr<FrictionClutch>> clutches_;
    std::vector<std::unique_ptr<GearPair>> gears_;
    std::vector<double> breakpoints_;
    int energyFirst_ = -1;
    bool finalized_ = false;
};

} // namespace amt
