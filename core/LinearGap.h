/** @file
LinearGap: g = Σ coef_i·q_i + offset over one-coordinate mobilizers (Slider
or Pin), the distance a stop or a contact watches. */
#pragma once

#include "core/SimbodyGuard.h"

#include <stdexcept>
#include <vector>

namespace amt {

class LinearGap {
public:
    LinearGap(std::vector<SimTK::MobilizedBody> bodies, std::vector<double> coef, double offset)
        : bodies_(std::move(bodies)), coef_(std::move(coef)), offset_(offset) {
        if (bodies_.size() != coef_.size() || bodies_.empty())
            throw std::invalid_argument("LinearGap: one coefficient per body");
    }
    /** g [m] (Position stage). */
    double value(const SimTK::State& s) const {
        double g = offset_;
        for (std::size_t i = 0; i < bodies_.size(); ++i) g += coef_[i] * bodies_[i].getOneQ(s, 0);
        return g;
    }
    /** ġ [m/s]. */
    double rate(const SimTK::State& s) const {
        double v = 0;
        for (std::size_t i = 0; i < bodies_.size(); ++i) v += coef_[i] * bodies_[i].getOneU(s, 0);
        return v;
    }
    /** ∂ġ/∂u over the system's generalized speeds. */
    SimTK::Vector row(const SimTK::State& s) const {
        SimTK::Vector r(s.getNU(), 0.0);
        for (std::size_t i = 0; i < bodies_.size(); ++i) r[int(bodies_[i].getFirstUIndex(s))] += coef_[i];
        return r;
    }
    /** Adds the generalized forces of a force F along +g. */
    void applyForce(const SimTK::State& s, double F, SimTK::Vector& mobilityForces) const {
        for (std::size_t i = 0; i < bodies_.size(); ++i)
            bodies_[i].applyOneMobilityForce(s, 0, coef_[i] * F, mobilityForces);
    }
    const std::vector<SimTK::MobilizedBody>& bodies() const { return bodies_; }
    const std::vector<double>& coef() const { return coef_; }
    double offset() const { return offset_; }

private:
    std::vector<SimTK::MobilizedBody> bodies_;
    std::vector<double> coef_;
    double offset_;
};

}  // namespace amt
