#include "rigs/CoupledClutches.h"
#include "core/Interpolate.h"
#include "core/SimTKUsing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace amt {

namespace {

/** A normalised normal force that steps 0 → 1 at `time` (Modelica
Blocks.Sources.Step: y = time < startTime ? 0 : 1). The value is a discrete
variable switched by this scheduled event, so the capacity is constant over
every integrator step and the step that ends at `time` still sees 0 (the
left limit), like Modelica's event iteration. */
class StepInput : public ScheduledEventHandler {
public:
    StepInput(Mode<int> mode, double time) : mode_(mode), time_(time) {}
    Real getNextEventTime(const State& s, bool includeCurrentTime) const override {
        if (mode_.get(s) != 0) return Infinity;
        const double t = s.getTime();
        return (time_ > t || (includeCurrentTime && time_ == t)) ? time_ : Infinity;
    }
    void handleEvent(State& s, Real, bool&) const override { mode_.set(s, 1); }

private:
    Mode<int> mode_;
    double time_;
};

/** Zeros in (0, tEnd) of sin(2π f t + φ): the kinks of clutch1's clipped
capacity (Modelica's `free` switch). */
std::vector<double> sineZeros(double f, double phase, double tEnd) {
    std::vector<double> z;
    if (!(f > 0)) return z;
    for (int k = -2; k < 1000; ++k) {
        const double t = (k * M_PI - phase) / (2 * M_PI * f);
        if (t > tEnd) break;
        if (t > 0) z.push_back(t);
    }
    return z;
}

std::string trim(std::string s) {
    const auto b = s.find_first_not_of(" \t\r\n\"");
    const auto e = s.find_last_not_of(" \t\r\n\"");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> splitCsv(const std::string& line) {
    std::vector<std::string> out;
    std::string cell;
    std::istringstream is(line);
    while (std::getline(is, cell, ',')) out.push_back(trim(cell));
    if (!line.empty() && line.back() == ',') out.emplace_back();
    return out;
}

}  // namespace

double CoupledClutchesResult::speedAt(int k, double tq) const { return interpolateTrace(t, speeds(k), tq); }

const std::vector<double>& CoupledClutchesResult::speeds(int k) const {
    switch (k) {
        case 0: return w1;
        case 1: return w2;
        case 2: return w3;
        case 3: return w4;
        default: throw std::out_of_range("CoupledClutchesResult: speed index must be 0..3");
    }
}

CoupledClutchesResult runCoupledClutches(const SolverOptions& options, const CoupledClutchesParams& p) {
    ShaftNetwork net;
    std::array<int, 4> J{};
    for (int k = 0; k < 4; ++k) J[k] = net.addInertia("J" + std::to_string(k + 1), p.J[k]);

    // torque.tau = sin1.y on J1 (support fixed).
    const double A = p.torqueAmplitude, wT = 2 * M_PI * p.torqueFrequency;
    net.addTorque("torque", J[0], [A, wT](double t) { return A * std::sin(wT * t); });

    // Kinetic capacity cgeo·mu·fn, fn = fn_max·f_normalized; ClutchFriction
    // clips it at 0, which is Modelica's `free` (fn <= 0 → tau = 0).
    const double gain = p.cgeo * p.mu * p.fnMax;
    FrictionClutchSpec spec;
    spec.peak = p.peak;
    spec.lockMargin = p.lockMargin;
    const double w1 = 2 * M_PI * p.f1, ph1 = p.phase1;
    net.addClutch(
        "clutch1", J[0], J[1], [gain, w1, ph1](const State& s) { return gain * std::sin(w1 * s.getTime() + ph1); },
        spec);
    AuxStateSubsystem& aux = net.updAux();
    const Mode<int> step2 = aux.addMode("input:clutch2.f_normalized", 0);
    const Mode<int> step3 = aux.addMode("input:clutch3.f_normalized", 0);
    net.addClutch(
        "clutch2", J[1], J[2], [gain, step2](const State& s) { return gain * step2.get(s); }, spec);
    net.addClutch(
        "clutch3", J[2], J[3], [gain, step3](const State& s) { return gain * step3.get(s); }, spec);
    net.updSystem().addEventHandler(new StepInput(step2, p.T2));
    net.updSystem().addEventHandler(new StepInput(step3, p.T3));
    net.addBreakpoints(sineZeros(p.f1, p.phase1, p.tEnd));

    State s = net.finalize();
    s.setTime(0);
    step2.set(s, 0.0 >= p.T2 ? 1 : 0);
    step3.set(s, 0.0 >= p.T3 ? 1 : 0);
    for (int k = 0; k < 4; ++k) {
        net.getBody(J[k]).setOneQ(s, 0, 0.0);
        net.setSpeed(s, J[k], p.w0[k]);
    }
    net.initializeClutches(s);
    aux.applyZWeights(s);
    net.getSystem().realize(s, Stage::Acceleration);

    CoupledClutchesResult r;
    r.energy0 = net.getEnergy(s);
    const auto& clutches = net.getClutches();
    Simulation sim(net.getSystem(), options);
    sim.setModeDescriber([&clutches](const State& st) {
        std::string d;
        for (const auto& c : clutches) d += (d.empty() ? "" : ", ") + c->getName() + " " + c->getStateName(st);
        return d;
    });
    r.stats = sim.run(s, p.tEnd, [&](const State& st) {
        r.t.push_back(st.getTime());
        r.w1.push_back(net.getSpeed(st, J[0]));
        r.w2.push_back(net.getSpeed(st, J[1]));
        r.w3.push_back(net.getSpeed(st, J[2]));
        r.w4.push_back(net.getSpeed(st, J[3]));
        std::array<int, 3> m{};
        for (int c = 0; c < 3; ++c) m[c] = static_cast<int>(clutches[c]->getMode(st));
        r.modes.push_back(m);
    });
    r.energy1 = net.getEnergy(s);
    r.events = net.getEventLog().getEvents();
    for (std::size_t i = 1; i < r.modes.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const bool was = r.modes[i - 1][c] == static_cast<int>(ClutchMode::Locked);
            const bool is = r.modes[i][c] == static_cast<int>(ClutchMode::Locked);
            r.locks[c] += (!was && is);
            r.unlocks[c] += (was && !is);
        }
    return r;
}

std::vector<SpotRow> readSpotValues(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open spot values '" + path + "'");
    std::string line;
    if (!std::getline(in, line)) throw std::runtime_error("empty spot values file '" + path + "'");
    const std::vector<std::string> head = splitCsv(line);
    auto col = [&](const std::string& name) {
        const auto it = std::find(head.begin(), head.end(), name);
        if (it == head.end()) throw std::runtime_error("spot values '" + path + "': no column '" + name + "'");
        return int(it - head.begin());
    };
    const int cTool = col("tool"), cTime = col("time");
    const std::array<int, 4> cW{{col("J1_w"), col("J2_w"), col("J3_w"), col("J4_w")}};
    std::vector<SpotRow> rows;
    int lineNo = 1;
    while (std::getline(in, line)) {
        ++lineNo;
        if (trim(line).empty()) continue;
        const std::vector<std::string> cell = splitCsv(line);
        if (cell.size() != head.size())
            throw std::runtime_error("spot values '" + path + "' line " + std::to_string(lineNo) + ": expected " +
                                     std::to_string(head.size()) + " fields");
        auto num = [&](int c) {
            std::size_t used = 0;
            double v = 0;
            try {
                v = std::stod(cell[c], &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used == 0 || used != cell[c].size() || !std::isfinite(v))
                throw std::runtime_error("spot values '" + path + "' line " + std::to_string(lineNo) +
                                         ": bad number '" + cell[c] + "'");
            return v;
        };
        SpotRow r;
        r.tool = cell[cTool];
        r.time = num(cTime);
        for (int k = 0; k < 4; ++k) r.w[k] = num(cW[k]);
        rows.push_back(std::move(r));
    }
    return rows;
}

double SpotDeviation::overall() const { return *std::max_element(maxAbs.begin(), maxAbs.end()); }

std::vector<SpotDeviation> compareSpotValues(const CoupledClutchesResult& r, const std::vector<SpotRow>& rows) {
    std::vector<SpotDeviation> out;
    std::map<std::string, std::size_t> index;
    for (const SpotRow& row : rows) {
        auto it = index.find(row.tool);
        if (it == index.end()) {
            it = index.emplace(row.tool, out.size()).first;
            out.push_back({});
            out.back().tool = row.tool;
        }
        SpotDeviation& d = out[it->second];
        ++d.rows;
        for (int k = 0; k < 4; ++k) {
            const double e = std::abs(r.speedAt(k, row.time) - row.w[k]);
            if (e > d.maxAbs[k]) {
                d.maxAbs[k] = e;
                d.atTime[k] = row.time;
            }
        }
    }
    return out;
}

void writeCoupledClutchesCsv(const CoupledClutchesResult& r, const std::string& path) {
    const std::string tmp = path + ".tmp";
    {
        std::FILE* f = std::fopen(tmp.c_str(), "w");
        if (!f) throw std::runtime_error("cannot write '" + tmp + "'");
        bool ok = std::fprintf(f, "time,J1_w,J2_w,J3_w,J4_w\n") > 0;
        for (std::size_t i = 0; ok && i < r.t.size(); ++i)
            ok = std::fprintf(f, "%.6f,%.12g,%.12g,%.12g,%.12g\n", r.t[i], r.w1[i], r.w2[i], r.w3[i], r.w4[i]) > 0;
        ok = (std::fflush(f) == 0) && ok;
        ok = (std::fclose(f) == 0) && ok;
        if (!ok) {
            std::remove(tmp.c_str());
            throw std::runtime_error("write error on '" + tmp + "'");
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "'");
    }
}

}  // namespace amt
