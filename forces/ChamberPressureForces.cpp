#include "forces/ChamberPressureForces.h"

#include "core/SimTKUsing.h"

namespace amt {

ChamberPressureForces::ChamberPressureForces(ChamberPressureInputs pressures, const MobilizedBody& piston,
                                             const MobilizedBody& tappet1, const MobilizedBody& tappet2,
                                             const ChamberPressureForcesParams& p)
    : in_(std::move(pressures)), piston_(piston), tappet1_(tappet1), tappet2_(tappet2), p_(p) {}

ChamberPressureForces::Forces ChamberPressureForces::law(double p1, double p2, double p1i, double p2i) const {
    return {p_.Ap * (p1i - p2i),         // mp ẍp = Ap (p1i − p2i) − …   (paper eq. 9)
            p_.At * p1 - p_.Ati * p1i,   // m1 ẍ1 = At p1 − Ati p1i − …   (paper eq. 9)
            p_.Ati * p2i - p_.At * p2};  // m2 ẍ2 = Ati p2i − At p2 − …   (paper eq. 9)
}

double ChamberPressureForces::getPistonForce(const State& s) const {
    return law(in_.p1(s), in_.p2(s), in_.p1i(s), in_.p2i(s)).piston;
}

double ChamberPressureForces::getTappet1Force(const State& s) const {
    return law(in_.p1(s), in_.p2(s), in_.p1i(s), in_.p2i(s)).tappet1;
}

double ChamberPressureForces::getTappet2Force(const State& s) const {
    return law(in_.p1(s), in_.p2(s), in_.p1i(s), in_.p2i(s)).tappet2;
}

double ChamberPressureForces::getPower(const State& s) const {
    return getPistonForce(s) * piston_.getOneU(s, 0) + getTappet1Force(s) * tappet1_.getOneU(s, 0) +
           getTappet2Force(s) * tappet2_.getOneU(s, 0);
}

double ChamberPressureForces::getChamberPower(const State& s, int c) const {
    double p[4] = {0, 0, 0, 0};
    const std::function<double(const State&)>* in[4] = {&in_.p1, &in_.p2, &in_.p1i, &in_.p2i};
    p[c] = (*in[c])(s);
    const Forces f = law(p[0], p[1], p[2], p[3]);
    return f.piston * piston_.getOneU(s, 0) + f.tappet1 * tappet1_.getOneU(s, 0) + f.tappet2 * tappet2_.getOneU(s, 0);
}

void ChamberPressureForces::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&,
                                      Vector& mobilityForces) const {
    piston_.applyOneMobilityForce(s, 0, getPistonForce(s), mobilityForces);
    tappet1_.applyOneMobilityForce(s, 0, getTappet1Force(s), mobilityForces);
    tappet2_.applyOneMobilityForce(s, 0, getTappet2Force(s), mobilityForces);
}

}  // namespace amt
