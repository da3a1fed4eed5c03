/** @file
ShaftNetwork: a small builder for rotational drivelines on Simbody — inertias,
shaft spring-dampers, viscous losses, torque sources, stick-slip clutches and
switchable gear pairs. The paper's drivetrain (model/Driveline) and Modelica's
CoupledClutches benchmark (examples/coupled_clutches) are two instances. */
#pragma once

#include "core/Plant.h"
#include "core/SimbodyGuard.h"
#include "forces/ClutchFriction.h"
#include "forces/ExternalTorque.h"
#include "forces/ShaftSpringDamper.h"
#include "forces/ViscousLoss.h"
#include "model/FrictionClutch.h"
#include "model/GearPair.h"

#include <memory>
#include <string>
#include <vector>

namespace amt {

/** Builds rotating bodies and their elements into a Plant: its own (the
default constructor) or a shared one, so that shafts, actuators and
hydraulics live in one Simbody system. Every element registers its power with
the plant's energy account. */
class ShaftNetwork {
public:
    /** A network with a plant of its own. */
    ShaftNetwork();
    /** A network built into `plant` (which must outlive it). */
    explicit ShaftNetwork(Plant& plant);
    ShaftNetwork(const ShaftNetwork&) = delete;
    ShaftNetwork& operator=(const ShaftNetwork&) = delete;

    /** A rotating body of inertia J [kg·m²] about its own axis: a
    MobilizedBody::Pin on Ground. Returns its index in this network. */
    int addInertia(const std::string& name, double J);
    /** A flexible shaft between inertias a and b (paper eq. 2). */
    const ShaftSpringDamper& addShaft(const std::string& name, int a, int b, const ShaftSpringDamperParams& p);
    /** A viscous loss b·ω of inertia `body` to ground [N·m·s/rad]. */
    const ViscousLoss& addViscousLoss(const std::string& name, int body, double b);
    /** A prescribed torque on `body`; sign −1 makes it a load. */
    const ExternalTorque& addTorque(const std::string& name, int body, ExternalTorque::Source torque,
                                    double sign = 1.0);
    /** A stick-slip clutch between a and b with kinetic capacity TcM(state). */
    const FrictionClutch& addClutch(const std::string& name, int a, int b, ClutchFriction::Capacity capacity,
                                    const FrictionClutchSpec& spec = {});
    /** A gear pair ωa = r_k·ωb with one switchable constraint per ratio. */
    const GearPair& addGearPair(const std::string& name, int a, int b, std::vector<double> ratios);
    /** Times at which an input has a kink or a jump: the integrator stops
    there so that no step straddles a discontinuity. */
    void addBreakpoints(const std::vector<double>& times) { plant_.addBreakpoints(times); }

    /** Ends construction of the plant: realizes topology, returns the default state. */
    SimTK::State finalize() { return plant_.finalize(); }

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

    /** Energy account of the whole plant. */
    EnergyAccount getEnergy(const SimTK::State& s) const { return plant_.getEnergy(s); }

    Plant& updPlant() { return plant_; }
    const Plant& getPlant() const { return plant_; }
    SimTK::MultibodySystem& updSystem() { return plant_.updSystem(); }
    const SimTK::MultibodySystem& getSystem() const { return plant_.getSystem(); }
    const SimTK::SimbodyMatterSubsystem& getMatter() const { return plant_.getMatter(); }
    const AuxStateSubsystem& getAux() const { return plant_.getAux(); }
    AuxStateSubsystem& updAux() { return plant_.updAux(); }
    EventLog& updEventLog() { return plant_.updEventLog(); }
    const EventLog& getEventLog() const { return plant_.getEventLog(); }

    int getNumInertias() const { return int(bodies_.size()); }
    const std::string& getInertiaName(int i) const { return names_.at(i); }
    int findInertia(const std::string& name) const;  ///< -1 if absent
    const SimTK::MobilizedBody& getBody(int i) const { return bodies_.at(i); }
    const std::vector<const ShaftSpringDamper*>& getShafts() const { return shafts_; }
    const std::vector<std::unique_ptr<FrictionClutch>>& getClutches() const { return clutches_; }
    const std::vector<std::unique_ptr<GearPair>>& getGearPairs() const { return gears_; }

private:
    std::unique_ptr<Plant> ownPlant_;  // null when built into a shared plant
    Plant& plant_;
    std::vector<SimTK::MobilizedBody> bodies_;
    std::vector<std::string> names_;
    std::vector<const ShaftSpringDamper*> shafts_;
    std::vector<int> shaftA_, shaftB_;
    std::vector<std::unique_ptr<FrictionClutch>> clutches_;
    std::vector<std::unique_ptr<GearPair>> gears_;
};

}  // namespace amt
