#include "model/GearPair.h"
#include "core/SimTKUsing.h"

#include "core/ImpulsiveProjection.h"

#include <stdexcept>

namespace amt {

GearPair::GearPair(std::string name, MultibodySystem& system, AuxStateSubsystem& aux, const MobilizedBody& a,
                   const MobilizedBody& b, std::vector<double> ratios)
    : name_(std::move(name)),
      system_(system),
      a_(a),
      b_(b),
      ratios_(std::move(ratios)),
      mode_(aux.addMode("gear:" + name_, 0)) {
    for (double r : ratios_) {
        if (!(r > 0)) throw std::invalid_argument("GearPair " + name_ + ": ratios must be > 0");
        Vector c(3);
        c[0] = 1;
        c[1] = -r;
        c[2] = 0;  // ωa − r·ωb = 0 (paper: ωg1 = r·ωg2)
        Constraint::SpeedCoupler k(
            system.updMatterSubsystem(), new Function::Linear(c),
            std::vector<MobilizedBodyIndex>{a.getMobilizedBodyIndex(), b.getMobilizedBodyIndex()},
            std::vector<MobilizerUIndex>{MobilizerUIndex(0), MobilizerUIndex(0)});
        k.setDisabledByDefault(true);
        couplers_.push_back(k);
    }
}

double GearPair::getRatio(int gear) const {
    if (gear < 1 || gear > getNumGears())
        throw std::out_of_range("GearPair " + name_ + ": no gear " + std::to_string(gear));
    return ratios_[gear - 1];
}

int GearPair::getGear(const State& s) const { return mode_.get(s); }

double GearPair::getEngagedRatio(const State& s) const {
    const int g = getGear(s);
    return g == 0 ? 0.0 : ratios_[g - 1];
}

void GearPair::setGear(State& s, int gear) const {
    if (gear < 0 || gear > getNumGears())
        throw std::out_of_range("GearPair " + name_ + ": no gear " + std::to_string(gear));
    for (int k = 0; k < getNumGears(); ++k) {
        if (k + 1 == gear)
            couplers_[k].enable(s);
        else
            couplers_[k].disable(s);
    }
    mode_.set(s, gear);
}

double GearPair::engage(State& s, int gear) const {
    setGear(s, gear);
    if (gear == 0) return 0;
    const double loss = applyInelasticImpulse(system_, s, 1e-12);
    if (impulseSlot_.isValid()) impulseSlot_.upd(s)[0] += loss;
    return loss;
}

double GearPair::getTorque(const State& s) const {
    const int g = getGear(s);
    if (g == 0) return 0;
    return couplers_[g - 1].getMultipliersAsVector(s)[0];  // paper eq. 11 (Tg) as a multiplier
}

double GearPair::getMismatch(const State& s, int gear) const {
    return a_.getOneU(s, 0) - getRatio(gear) * b_.getOneU(s, 0);
}

}  // namespace amt
