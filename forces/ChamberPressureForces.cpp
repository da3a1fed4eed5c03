#include "forces/ChamberPressureForces.h"

#include "core/SimTKUsing.h"

namespace amt {

ChamberPressureForces::ChamberPressureForces(ChamberPressureInputs pressures, const MobilizedBody& piston,
                                             const MobilizedBody& tappet1, const MobilizedBody& tappet2,
                                             const ChamberPressureForcesParams& p)
    : in_(std::move(pressures)), piston_(piston), tappet1_(tappet1), tappet2_(tappet2), p_(p) {}

double ChamberPressureForces::getPistonForce(const State& s) const {
    // mp ẍp = Ap (p1i − p2i) − …   (paper eq. 9)
    return p_.Ap * (in_.p1i(s) - in_.p2i(s));
}

double ChamberPressureForces::getTappet1Force(const State& s) const {
    // m1 ẍ1 = At p1 − Ati p1i − …   (paper eq. 9)
    return p_.At * in_.p1(s) - p_.Ati * in_.p1i(s);
}

double ChamberPressureForces::getTappet2Force(const State& s) const {
    // m2 ẍ2 = Ati p2i − At p2 − …   (paper eq. 9)
    return p_.Ati * in_.p2i(s) - p_.At * in_.p2(s);
}

double ChamberPressureForces::getPower(const State& s) const {
    return getPistonForce(s) * piston_.getOneU(s, 0) + getTappet1Force(s) * tappet1_.getOneU(s, 0) +
           getTappet2Force(s) * tappet2_.getOneU(s, 0);
}

void ChamberPressureForces::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&,
                                      Vector& mobilityForces) const {
    piston_.applyOneMobilityForce(s, 0, getPistonForce(s), mobilityForces);
    tappet1_.applyOneMobilityForce(s, 0, getTappet1Force(s), mobilityForces);
    tappet2_.applyOneMobilityForce(s, 0, getTappet2Force(s), mobilityForces);
}

}  // namespace amt
