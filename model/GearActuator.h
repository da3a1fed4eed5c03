/** @file
GearActuator: the gearbox's hydraulic actuator (paper eqs. 9–10, MODEL.md
§4.3) — piston + fork and two tappets as Slider bodies, their viscous
friction, the four oil chambers, and the six unilateral contacts. */
#pragma once

#include "core/Plant.h"
#include "forces/ActuatorFriction.h"
#include "forces/ChamberPressureForces.h"
#include "forces/UnilateralContact.h"
#include "forces/ViscousLoss.h"
#include "hydraulics/ActuatorChambers.h"
#include "model/Parameters.h"

#include <array>
#include <functional>
#include <memory>
#include <string>

namespace amt {

/** Options of the actuator: one contact spec per stop (rigid with restitution
e and a capture speed, or compliant with stiffness and damping). */
struct GearActuatorSpec {
    enum Contact {
        PistonTappet1 = 0,  ///< 0 ≤ xp − x1 ⊥ λ1p ≥ 0
        PistonTappet2,      ///< 0 ≤ x2 − xp ⊥ λ2p ≥ 0
        Tappet1Internal,    ///< 0 ≤ −x1 ⊥ λ1i ≥ 0
        Tappet2Internal,    ///< 0 ≤ x2 ⊥ λ2i ≥ 0
        Tappet1External,    ///< 0 ≤ x1 − x̲1 ⊥ λ1e ≥ 0
        Tappet2External,    ///< 0 ≤ x̄2 − x2 ⊥ λ2e ≥ 0
        NumContacts
    };
    /** `piston_tappet1`, `piston_tappet2`, `tappet1_internal`,
    `tappet2_internal`, `tappet1_external`, `tappet2_external`. */
    static const char* contactName(int c);

    std::array<UnilateralContactSpec, NumContacts> contacts;
    /** Initial pressures {p1, p2, p1i, p2i} [Pa]. */
    std::array<double, 4> initialPressures{{0, 0, 0, 0}};
    /** Coulomb seal friction on the piston [N] (the `seal_friction` effect,
    MODEL.md §8), smoothed as tanh(ẋp/sealSmoothing); 0 = not built. */
    double sealFriction = 0;
    double sealSmoothing = 1e-3;  ///< [m/s], > 0

    /** Every contact from the parameter file (actuator.restitution,
    capture_speed, stop_stiffness, stop_damping) with the given law. */
    static GearActuatorSpec from(const ActuatorParams& a, UnilateralContactSpec::Law law);
    /** As above with the law of actuator.stop_law (rigid | compliant). */
    static GearActuatorSpec from(const ActuatorParams& a);
    /** Sets one contact's law (keeping its parameters). */
    GearActuatorSpec& setLaw(int contact, UnilateralContactSpec::Law law) {
        contacts.at(contact).law = law;
        return *this;
    }
};

/** Mechanics (paper eq. 9):

    mp ẍp = Ap (p1i − p2i) − bvp ẋp + λ1p − λ2p + fg
    m1 ẍ1 = At p1 − Ati p1i − bvk ẋ1 − λ1i + λ1e − λ1p
    m2 ẍ2 = Ati p2i − At p2 − bvk ẋ2 − λ2e + λ2i + λ2p

with the six contacts as UnilateralContacts (events `contact:<name>`). The
chambers (ActuatorChambers, paper eq. 10) take the line flows q1, q2 through
setInflow; the fork force fg (the gear automaton, MODEL.md §5) through
setForkForce. */
class GearActuator : private NonCopyable {
public:
    using StateFunction = std::function<double(const SimTK::State&)>;

    /** Builds the bodies, forces, chambers and contacts into `plant`
    (before finalize). Chamber geometry from `chambers`, masses, dampers,
    areas and stop positions from `a`. */
    GearActuator(Plant& plant, const ActuatorParams& a, const ActuatorChambersParams& chambers, const ChamberOil& oil,
                 const GearActuatorSpec& spec);
    /** From a whole parameter set (C/2 of the default pipeline lumped in, the
    project oil model OilModel(p.oil), hydraulics/Oil.h). */
    GearActuator(Plant& plant, const Parameters& p, const GearActuatorSpec& spec);

    /** External fork force fg [N] on the piston (+x). Default 0. */
    void setForkForce(StateFunction fg);
    /** Line flow q_k [m³/s] into outer chamber k (see ActuatorChambers). */
    void setInflow(int k, StateFunction q) { chambers_->setInflow(k, std::move(q)); }

    /** Places the bodies at rest at (xp, x1, x2) with the given pressures and
    chooses each contact's initial mode (closed where the gap is within `tol`
    and the closed force compressive), repeating until consistent. */
    void initialize(SimTK::State& s, double xp, double x1, double x2, std::array<double, 4> pressures,
                    double tol = 1e-9) const;
    /** Re-chooses the contact modes of a state (gaps within tol, force signs). */
    void settleContacts(SimTK::State& s, double tol = 1e-9) const;

    /** Sum of the applied x-forces [N] on the piston and on every tappet whose
    piston contact is closed (paper eq. 9 without the λ's): pressure forces
    Fp (+F1) (+F2), the viscous forces −bvp·ẋp (−bvk·ẋk) at the current speeds
    and the fork-force port. While the piston is held by a coordinate
    constraint (gear automaton, MODEL.md §5) the assembly does not accelerate,
    so the hold force is fg = −(this sum) — with tappet 1 on the piston
    fg1 = −(Ap − Ati)p1i − At p1 + Ap p2i (the paper prints the first term
    without its minus sign; MODEL.md §5), in general form. Valid when the
    contacting tappet touches no stop. Dynamics stage (no multipliers needed). */
    double calcPistonAssemblyForce(const SimTK::State& s) const;

    double getPistonPosition(const SimTK::State& s) const { return piston_.getOneQ(s, 0); }    ///< x_p [m]
    double getTappet1Position(const SimTK::State& s) const { return tappet1_.getOneQ(s, 0); }  ///< x_1 [m]
    double getTappet2Position(const SimTK::State& s) const { return tappet2_.getOneQ(s, 0); }  ///< x_2 [m]
    double getPistonSpeed(const SimTK::State& s) const { return piston_.getOneU(s, 0); }       ///< v_p [m/s]
    double getTappet1Speed(const SimTK::State& s) const { return tappet1_.getOneU(s, 0); }
    double getTappet2Speed(const SimTK::State& s) const { return tappet2_.getOneU(s, 0); }
    double getForkForce(const SimTK::State& s) const { return *fgHolder_ ? (*fgHolder_)(s) : 0.0; }  ///< f_g [N]
    /** Contact force λ [N] ≥ 0 (Acceleration stage). */
    double getContactForce(const SimTK::State& s, int contact) const { return getContact(contact).getForce(s); }
    double getPressure(const SimTK::State& s, ActuatorChambers::Chamber c) const {
        return chambers_->getPressure(s, c);
    }

    const UnilateralContact& getContact(int contact) const { return *contacts_.at(contact); }
    const ActuatorChambers& getChambers() const { return *chambers_; }
    ActuatorChambers& updChambers() { return *chambers_; }
    const ChamberPressureForces& getPressureForces() const { return *pressureForces_; }
    const SimTK::MobilizedBody& getPiston() const { return piston_; }
    const SimTK::MobilizedBody& getTappet1() const { return tappet1_; }
    const SimTK::MobilizedBody& getTappet2() const { return tappet2_; }
    const ActuatorParams& getParams() const { return a_; }
    /** One-line description of the contact modes, e.g. for failure messages. */
    std::string describeContacts(const SimTK::State& s) const;

private:
    Plant& plant_;
    ActuatorParams a_;
    SimTK::MobilizedBody::Slider piston_, tappet1_, tappet2_;
    std::unique_ptr<ActuatorChambers> chambers_;
    const ChamberPressureForces* pressureForces_ = nullptr;
    std::shared_ptr<StateFunction> fgHolder_;
    std::array<const ViscousLoss*, 3> dampers_{};  // piston, tappet 1, tappet 2
    const ActuatorFriction* seal_ = nullptr;       // `seal_friction` effect only
    std::array<std::unique_ptr<UnilateralContact>, GearActuatorSpec::NumContacts> contacts_;
};

}  // namespace amt
