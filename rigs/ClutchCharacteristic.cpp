#include "rigs/ClutchCharacteristic.h"

#include "core/SimTKUsing.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace amt {

double ClutchCharacteristicResult::energyResidual() const {
    return e1.inputWork - (e1.stored() - e0.stored()) - e1.dissipated();
}

double ClutchCharacteristicResult::energyScale() const {
    return std::max({std::abs(e1.inputWork), std::abs(e1.stored() - e0.stored()), e1.dissipated(), 1e-300});
}

Table1D clutchSweepTable(const ClutchCharacteristicOptions& o) {
    const double t1 = o.hold, t2 = t1 + o.rampTime, t3 = t2 + o.hold, t4 = t3 + o.rampTime, t5 = t4 + o.hold;
    return Table1D({0, t1, t2, t3, t4, t5}, {0, 0, o.pMax, o.pMax, 0, 0});
}

ClutchCharacteristicResult runClutchCharacteristic(const Parameters& params, const ClutchCharacteristicOptions& o) {
    const Table1D table = clutchSweepTable(o);
    Parameters p = params;
    p.solver.accuracy = o.solver.accuracy;  // the event window is relative to the run's accuracy
    Plant plant;
    ClutchActuator act(plant, p, [table](double t) { return table(t); });
    plant.addBreakpoints(table.x());
    State s = plant.finalize();
    s.setTime(0);
    act.settle(s);
    plant.updAux().applyZWeights(s);
    plant.getSystem().realize(s, Stage::Acceleration);

    ClutchCharacteristicResult r;
    r.e0 = plant.getEnergy(s);
    Simulation sim(plant.getSystem(), o.solver);
    sim.setModeDescriber([&act](const State& st) {
        return fmt::format("plate={} home={} end={}", act.getPlateContact().isClosed(st) ? "closed" : "open",
                           act.getHomeStop().isClosed(st) ? "closed" : "open",
                           act.getEndStop().isClosed(st) ? "closed" : "open");
    });
    r.stats = sim.run(s, table.x().back(), [&](const State& st) {
        ClutchCharacteristicRow row;
        row.t = st.getTime();
        row.p_cp = act.getPressure(st);
        row.x_c1 = act.getPistonPosition(st);
        row.x_c2 = act.getPlateLift(st);
        row.n_c = act.getNormalForce(st);
        row.n_c_multiplier = act.getContactMultiplier(st);
        row.T_cM = act.getCapacity(st);
        row.plateClosed = act.getPlateContact().isClosed(st);
        r.rows.push_back(row);
    });
    r.e1 = plant.getEnergy(s);
    r.events = plant.getEventLog().getEvents();
    for (const LoggedEvent& e : r.events) {
        if (e.subsystem == "contact:plate") {
            ++r.plateEvents;
            if (e.from == "closed" && e.to == "open" && std::isnan(r.liftOffTime)) r.liftOffTime = e.time;
            if (e.to == "closed") r.landingTime = e.time;
        }
        r.homeEvents += e.subsystem == "contact:piston_home";
        r.endEvents += e.subsystem == "contact:piston_end";
    }
    if (!std::isnan(r.liftOffTime)) r.liftOffPressure = table(r.liftOffTime);
    if (!std::isnan(r.landingTime)) r.landingPressure = table(r.landingTime);
    // The piston position at lift-off, from the samples bracketing it.
    for (std::size_t i = 1; i < r.rows.size(); ++i)
        if (r.rows[i].t >= r.liftOffTime) {
            const auto &a = r.rows[i - 1], &b = r.rows[i];
            const double w = (r.liftOffTime - a.t) / (b.t - a.t);
            r.liftOffPiston = a.x_c1 + w * (b.x_c1 - a.x_c1);
            break;
        }
    return r;
}

std::string clutchCharacteristicCsv(const ClutchCharacteristicResult& r) {
    std::string out = "p_cp,x_c1,x_c2,n_c,T_cM\n";
    for (const auto& row : r.rows)
        out +=
            fmt::format("{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n", row.p_cp, row.x_c1, row.x_c2, row.n_c, row.T_cM);
    return out;
}

double clutchLiftOffPosition(const Parameters& p) {
    const ClutchParams& c = p.clutch;
    auto g = [&](double x) { return p.clutchLeverRatio(x) * p.clutchSpringForce(x) - c.fc0; };
    double lo = 0, hi = c.xc1_max;
    if (g(lo) >= 0) return 0;
    if (g(hi) < 0) return std::numeric_limits<double>::quiet_NaN();
    for (int i = 0; i < 200 && hi - lo > 1e-16; ++i) {
        const double mid = 0.5 * (lo + hi);
        (g(mid) < 0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

double clutchLiftOffPressure(const Parameters& p, double pdot) {
    const ClutchParams& c = p.clutch;
    const double x = clutchLiftOffPosition(p);
    const double h = 1e-7;
    const double slope = (p.clutchSpringForce(x + h) - p.clutchSpringForce(x - h)) / (2 * h);
    const double v = c.Acp * pdot / slope;                                           // quasi-static piston speed
    const double b = c.bc1_visc * v + c.bc1_coulomb * std::tanh(v / c.bc1_vsmooth);  // paper eq. 3: bc1
    return (p.clutchSpringForce(x) + b) / c.Acp;
}

}  // namespace amt
