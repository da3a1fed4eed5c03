// Constraint-stop study of the gearbox actuator (MODEL.md §4.3): the piston
// driven left → neutral → right → neutral → left by two pressure sources
// (3 MPa through a laminar restrictor, standing in for valve + line) with
// rigid stops (restitution 0, 0.2, 0.5) and compliant stops (stiffness
// 1e6 … 1e9 N/m, damping actuator.stop_damping). Writes a CSV table: impact
// count, peak impact speed, peak contact force, settling time into neutral,
// worst penetration, and the cost (wall time, steps, realizations).
//
//   stop_study --out FILE [--params FILE] [--accuracy A]
#include "core/Simulation.h"
#include "io/OutputFiles.h"
#include "io/ParameterFile.h"
#include "model/GearActuator.h"

#include "core/SimTKUsing.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

using namespace amt;

namespace {

struct Case {
    std::string name;
    UnilateralContactSpec::Law law;
    double e, k;
};

struct Row {
    Case c;
    int impacts = 0, events = 0;
    double peakSpeed = 0, peakForce = 0, settling = 0, minGap = 0, wall = 0;
    long steps = 0, realizations = 0;
};

const double kP = 3e6, kG = 2e-10;                          // source pressure [Pa], restrictor [m³/(s·Pa)]
const std::vector<double> kSwitch{0.05, 0.20, 0.35, 0.50};  // command switch times [s]
const double kRamp = 5e-3, kEnd = 0.65;

std::array<double, 2> command(double t) {
    const std::array<std::array<double, 2>, 5> lv{{{0, kP}, {kP, kP}, {kP, 0}, {kP, kP}, {0, kP}}};
    std::array<double, 2> v = lv[0];
    for (std::size_t k = 0; k < kSwitch.size(); ++k) {
        const double u = std::clamp((t - kSwitch[k]) / kRamp, 0.0, 1.0);
        for (int j = 0; j < 2; ++j) v[j] += u * (lv[k + 1][j] - lv[k][j]);
    }
    return v;
}

Row run(const Parameters& P, const Case& c, double accuracy) {
    Parameters p = P;
    p.actuator.restitution = c.e;
    if (c.k > 0) p.actuator.stop_stiffness = c.k;
    Plant plant(1.0);
    GearActuator act(plant, p, GearActuatorSpec::from(p.actuator, c.law));
    const GearActuator* a = &act;
    for (int k = 1; k <= 2; ++k)
        act.setInflow(k, [a, k](const State& s) {
            return kG * (command(s.getTime())[k - 1] -
                         a->getPressure(s, k == 1 ? ActuatorChambers::P1 : ActuatorChambers::P2));
        });
    std::vector<double> bp;
    for (double t : kSwitch) bp.push_back(t), bp.push_back(t + kRamp);
    plant.addBreakpoints(bp);
    State s = plant.finalize();
    plant.updAux().applyZWeights(s);
    act.initialize(s, p.actuator.x1_min, p.actuator.x1_min, 0.0, {{0, kP, 0, kP}});

    SolverOptions o;
    o.integrator = "cpodes";
    o.accuracy = accuracy;
    o.outputDt = 1e-4;
    Simulation sim(plant.getSystem(), o);
    sim.setModeDescriber([a](const State& st) { return a->describeContacts(st); });
    Row r;
    r.c = c;
    r.minGap = 1e9;
    double lastOut = kSwitch[0];  // last time in the first neutral phase with |xp| > 0.1 mm
    const auto w0 = std::chrono::steady_clock::now();
    const RunStats st = sim.run(s, kEnd, [&](const State& x) {
        for (int k = 0; k < GearActuatorSpec::NumContacts; ++k) {
            r.peakForce = std::max(r.peakForce, act.getContactForce(x, k));
            r.minGap = std::min(r.minGap, act.getContact(k).getGap(x));
        }
        const double t = x.getTime();
        if (t > kSwitch[0] && t <= kSwitch[1] && std::abs(act.getPistonPosition(x)) > 1e-4) lastOut = t;
    });
    r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    for (int k = 0; k < GearActuatorSpec::NumContacts; ++k) {
        r.impacts += act.getContact(k).getNumImpacts();
        r.peakSpeed = std::max(r.peakSpeed, act.getContact(k).getPeakImpactSpeed());
    }
    r.events = int(plant.getEventLog().getEvents().size());
    r.settling = lastOut - kSwitch[0];
    r.steps = st.steps;
    r.realizations = st.realizations;
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Gearbox actuator constraint-stop study (rigid restitution vs compliant stiffness)"};
    std::string out, params;
    double accuracy = 1e-6;
    app.add_option("--out", out, "output CSV file")->required();
    app.add_option("--params", params, "parameter file (YAML/JSON)");
    app.add_option("--accuracy", accuracy, "integrator accuracy");
    CLI11_PARSE(app, argc, argv);
    try {
        Parameters P = Parameters::defaults();
        if (!params.empty()) loadParameterFile(P, params);
        using L = UnilateralContactSpec::Law;
        const std::vector<Case> cases{{"rigid_e0", L::Rigid, 0.0, 0},
                                      {"rigid_e0.2", L::Rigid, 0.2, 0},
                                      {"rigid_e0.5", L::Rigid, 0.5, 0},
                                      {"compliant_k1e6", L::Compliant, 0.2, 1e6},
                                      {"compliant_k1e7", L::Compliant, 0.2, 1e7},
                                      {"compliant_k1e8", L::Compliant, 0.2, 1e8},
                                      {"compliant_k1e9", L::Compliant, 0.2, 1e9}};
        std::ostringstream csv;
        csv.precision(6);
        csv << "case,law,restitution,stiffness_N_per_m,damping_Ns_per_m,impacts,events,peak_impact_speed_m_per_s,"
               "peak_contact_force_N,settling_time_s,min_gap_m,wall_s,steps,realizations\n";
        for (const Case& c : cases) {
            const Row r = run(P, c, accuracy);
            const bool rigid = c.law == L::Rigid;
            csv << c.name << ',' << (rigid ? "rigid" : "compliant") << ',' << (rigid ? c.e : NAN) << ','
                << (rigid ? NAN : c.k) << ',' << (rigid ? NAN : P.actuator.stop_damping) << ',' << r.impacts << ','
                << r.events << ',' << r.peakSpeed << ',' << r.peakForce << ',' << r.settling << ',' << r.minGap << ','
                << r.wall << ',' << r.steps << ',' << r.realizations << '\n';
            std::printf(
                "%-15s impacts %3d  peak speed %.4f m/s  peak force %9.1f N  settling %.4f s  min gap %.2e m"
                "  wall %.2f s  steps %ld\n",
                c.name.c_str(), r.impacts, r.peakSpeed, r.peakForce, r.settling, r.minGap, r.wall, r.steps);
        }
        writeFileAtomically(out, csv.str());
    } catch (const std::exception& e) {
        std::cerr << "stop_study: " << e.what() << '\n';
        return 1;
    }
    return 0;
}
