#include "diagnosis/Diagnosis.h"

#include "model/Effects.h"
#include "model/InputError.h"
#include "model/LeastSquares.h"
#include "model/ParallelFor.h"
#include "model/Replay.h"
#include "model/ScenarioRun.h"
#include "model/SensorModel.h"
#include "model/ShiftPhases.h"
#include "model/SubsystemReplay.h"
#include "model/Synth.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <set>

namespace amt {

namespace {

using Json = nlohmann::json;

/** The subsystem a measured channel belongs to. */
std::string ownerOf(const std::string& c) {
    if (c == "x_c1" || c == "x_c2" || c == "n_c") return "clutch";
    if (c.rfind("omega", 0) == 0 || c.rfind("T_", 0) == 0) return "drivetrain";
    return "gearbox";  // x_p, x_1, x_2, p_*, x_v*, q_*
}

/** A replay of one file: the recorded outputs and the nominal phases. */
struct Replayed {
    MeasuredData record;
    TraceTable trace;
};

/** One file prepared for the fits: its outputs, σ_sensor, phases. */
struct Prepared {
    const DiagnosisFile* file = nullptr;
    Parameters params;                  // nominal + the base scenario's overrides
    ReplaySetup replay;
    std::vector<std::string> outputs;   // measured output channels
    std::vector<double> sigmaSensor;    // per output [SI]
    ShiftPhases phases;                 // of the nominal replay
    std::vector<int> phaseOf;           // per sample
    MeasuredData nominal{"", {}, {}};   // nominal record
    TraceTable nominalTrace;
    std::vector<std::vector<double>> sigmaTol;  // [output][phase]
    std::vector<double> meas(const std::string& c) const { return file->data.channel(c).values; }
};

Replayed replayRecord(const Parameters& q, const Prepared& f) {
    const double delay = q.effects.sensor_delay;
    const ScenarioRunResult run =
        runScenario(q, f.replay.scenario, {}, truthSampleTimes(f.replay.sampleTimes, delay));
    SensorOptions so;
    so.delay = delay;
    MeasuredData rec = recordChannels(f.outputs, f.replay.sampleTimes, f.replay.scenario, traceLookup(run.trace), so,
                                      f.file->path, "diagnose replay");
    return Replayed{std::move(rec), TraceTable::readString(run.trace.toCsv(), f.file->path + " (replay)")};
}

/** z for every output × sample of one file (σ_tot normalised), stacked. */
Eigen::VectorXd residuals(const Prepared& f, const MeasuredData& sim) {
    const std::size_t n = f.file->data.numSamples();
    Eigen::VectorXd z(Eigen::Index(f.outputs.size() * n));
    for (std::size_t k = 0; k < f.outputs.size(); ++k) {
        const std::vector<double>& m = f.file->data.channel(f.outputs[k]).values;
        const std::vector<double>& s = sim.channel(f.outputs[k]).values;
        for (std::size_t i = 0; i < n; ++i) {
            const int ph = f.phaseOf[i];
            const double tol = ph >= 0 ? f.sigmaTol[k][std::size_t(ph)] : 0.0;
            const double sig = std::sqrt(f.sigmaSensor[k] * f.sigmaSensor[k] + tol * tol);
            z[Eigen::Index(k * n + i)] = (m[i] - s[i]) / sig;
        }
    }
    return z;
}

/** RMS of z per output × phase (−1 for an empty cell). */
std::vector<std::vector<double>> cellGaps(const Prepared& f, const Eigen::VectorXd& z) {
    const std::size_t n = f.file->data.numSamples(), np = f.phases.phases().size();
    std::vector<std::vector<double>> g(f.outputs.size(), std::vector<double>(np, -1));
    for (std::size_t k = 0; k < f.outputs.size(); ++k)
        for (std::size_t ph = 0; ph < np; ++ph) {
            double s = 0;
            long c = 0;
            for (std::size_t i = 0; i < n; ++i)
                if (f.phaseOf[i] == int(ph)) {
                    s += z[Eigen::Index(k * n + i)] * z[Eigen::Index(k * n + i)];
                    ++c;
                }
            if (c) g[k][ph] = std::sqrt(s / double(c));
        }
    return g;
}

double rms(const Eigen::VectorXd& z) { return z.size() ? std::sqrt(z.squaredNorm() / double(z.size())) : 0.0; }

// ---- event detection (same rules on measured and simulated channels) -----

/** Event times [s] from x_p, omega_e, omega_g1 (absent channels: no event). */
std::map<std::string, double> detectEvents(const std::vector<double>& t,
                                           const std::function<const std::vector<double>*(const std::string&)>& ch,
                                           const ActuatorParams& a) {
    std::map<std::string, double> ev;
    if (const std::vector<double>* xp = ch("x_p"); xp && !xp->empty()) {
        const std::vector<double>& x = *xp;
        const bool left = x[0] < 0;
        const double xd = left ? a.xD1 : a.xD2;
        std::size_t i = 0;
        while (i < x.size() && (left ? x[i] <= xd : x[i] >= xd)) ++i;
        if (i < x.size() && i > 0) {
            ev["gear_out"] = t[i];
            // Synchro: the piston held within 0.3 mm of a synchro position.
            std::size_t j = i;
            auto atSync = [&](double v) { return std::abs(v - a.xS1) < 3e-4 || std::abs(v - a.xS2) < 3e-4; };
            while (j < x.size() && !atSync(x[j])) ++j;
            if (j < x.size()) {
                ev["synchro_start"] = t[j];
                std::size_t k = j;
                while (k < x.size() && atSync(x[k])) ++k;
                if (k < x.size()) ev["synchro_end"] = t[k];
            }
        }
    }
    const std::vector<double>* we = ch("omega_e");
    const std::vector<double>* wg = ch("omega_g1");
    if (we && wg && !we->empty()) {
        // Clutch lock: the last return of |ωe − ωg1| below 1.5 rad/s after a slip above 5 rad/s.
        bool slipped = false;
        double lock = std::numeric_limits<double>::quiet_NaN();
        for (std::size_t i = 0; i < we->size(); ++i) {
            const double d = std::abs((*we)[i] - (*wg)[i]);
            if (d > 5) {
                slipped = true;
                lock = std::numeric_limits<double>::quiet_NaN();
            } else if (slipped && d < 1.5 && std::isnan(lock)) {
                lock = t[i];
            }
        }
        if (!std::isnan(lock)) ev["clutch_lock"] = lock;
    }
    return ev;
}

std::map<std::string, double> eventsOfRecord(const MeasuredData& d, const ActuatorParams& a) {
    return detectEvents(d.time(), [&](const std::string& c) { return d.has(c) ? &d.channel(c).values : nullptr; }, a);
}

/** y(t) linear in the samples (clamped). */
double interp(const std::vector<double>& t, const std::vector<double>& y, double x) {
    if (x <= t.front()) return y.front();
    if (x >= t.back()) return y.back();
    const auto it = std::upper_bound(t.begin(), t.end(), x);
    const std::size_t i = std::size_t(it - t.begin());
    const double w = (x - t[i - 1]) / (t[i] - t[i - 1]);
    return y[i - 1] + w * (y[i] - y[i - 1]);
}

/** Residuals after mapping measured time onto simulated time through the matched events. */
Eigen::VectorXd alignedResiduals(const Prepared& f, const MeasuredData& sim,
                                 const std::map<std::string, double>& meas, const std::map<std::string, double>& simEv) {
    std::vector<std::pair<double, double>> knots{{f.file->data.time().front(), sim.time().front()}};
    for (const auto& [name, tm] : meas)
        if (auto it = simEv.find(name); it != simEv.end()) knots.emplace_back(tm, it->second);
    knots.emplace_back(f.file->data.time().back(), sim.time().back());
    std::sort(knots.begin(), knots.end());
    // Keep a monotone map.
    std::vector<double> km, ks;
    for (const auto& [a, b] : knots)
        if (km.empty() || (a > km.back() && b > ks.back())) {
            km.push_back(a);
            ks.push_back(b);
        }
    std::vector<MeasuredChannel> chans;
    for (const std::string& c : f.outputs) {
        MeasuredChannel mc = sim.channel(c);
        for (std::size_t i = 0; i < mc.values.size(); ++i)
            mc.values[i] = interp(sim.time(), sim.channel(c).values, interp(km, ks, f.file->data.time()[i]));
        chans.push_back(mc);
    }
    return residuals(f, MeasuredData(sim.origin(), sim.time(), chans));
}

// ---- candidates -----------------------------------------------------------

struct Candidate {
    const EffectInfo* effect = nullptr;
    std::vector<const EffectParam*> params;  // primary only
    double screenCost = 0;                    // predicted ½Σz² at the linearised optimum
    double alpha = 1;                         // linearised scale of (typical − off)
    std::string error;
    // fit
    bool fitted = false;
    FitResult fit;
    double trainCostNominal = 0, trainCost = 0;
    long trainN = 0;
    bool bicPass = false;
    double holdBefore = 0, holdAfter = 0, shrink = 0;
    std::vector<Eigen::VectorXd> holdZ;       // per held-out file, corrected
};

Parameters withValues(const Parameters& base, const Candidate& c, const std::vector<double>& x) {
    Parameters q = base;
    for (std::size_t k = 0; k < c.params.size(); ++k) q.set(fmt::format("{}={:.17g}", c.params[k]->key, x[k]));
    q.validate();
    return q;
}

/** Stacked residuals of the files for candidate values x (nominal: c == nullptr). */
Eigen::VectorXd stacked(const std::vector<Prepared>& files, const Candidate* c, const std::vector<double>& x,
                        int threads, std::vector<Eigen::VectorXd>* each = nullptr,
                        std::vector<MeasuredData>* records = nullptr) {
    // The files are independent replays: in parallel (a one-parameter fit
    // has a single Jacobian column, so this is where its parallelism is).
    std::vector<Eigen::VectorXd> zs(files.size());
    std::vector<MeasuredData> recs(files.size(), MeasuredData("", {}, {}));
    std::vector<std::string> errors(files.size());
    parallelFor(int(files.size()), threads, [&](int k) {
        const Prepared& f = files[std::size_t(k)];
        try {
            const Parameters q = c ? withValues(f.params, *c, x) : f.params;
            Replayed r = replayRecord(q, f);
            zs[std::size_t(k)] = residuals(f, r.record);
            recs[std::size_t(k)] = std::move(r.record);
        } catch (const std::exception& e) {
            errors[std::size_t(k)] = f.file->path + ": " + e.what();
        }
    });
    for (const std::string& e : errors)
        if (!e.empty()) throw std::runtime_error(e);
    if (records) *records = std::move(recs);
    Eigen::Index n = 0;
    for (const Eigen::VectorXd& v : zs) n += v.size();
    Eigen::VectorXd z(n);
    Eigen::Index o = 0;
    for (const Eigen::VectorXd& v : zs) {
        z.segment(o, v.size()) = v;
        o += v.size();
    }
    if (each) *each = zs;
    return z;
}

std::string fmtParams(const Candidate& c, const std::vector<double>& x) {
    std::string s;
    for (std::size_t k = 0; k < c.params.size(); ++k)
        s += fmt::format("{}{}={:.4g}", k ? "," : "", c.params[k]->name, x[k]);
    return s;
}

}  // namespace

DiagnosisResult diagnose(const Parameters& p, const std::vector<DiagnosisFile>& train,
                         const std::vector<DiagnosisFile>& holdout, const DiagnosisOptions& o) {
    if (train.empty()) throw InputError("--train", 0, "train", "at least one training file is needed");
    for (const std::string& e : o.exclude) findEffect(e, "--exclude");
    auto say = [&](const std::string& s) {
        if (o.progress) o.progress(s);
    };
    const int threads = o.threads;

    // 1. Prepare every file: replay set-up, outputs, σ, nominal replay, phases.
    std::vector<const DiagnosisFile*> all;
    for (const DiagnosisFile& f : train) all.push_back(&f);
    for (const DiagnosisFile& f : holdout) all.push_back(&f);
    std::vector<Prepared> prep(all.size());
    for (std::size_t k = 0; k < all.size(); ++k) {
        Prepared& f = prep[k];
        f.file = all[k];
        f.params = p;
        f.file->base.applyParameterOverrides(f.params);
        f.params.validate();
        f.replay = makeReplay(f.file->base, f.file->data);
        for (const MeasuredChannel& c : f.file->data.channels()) {
            if (c.discrete || MeasuredData::isInputChannel(c.name)) continue;
            const ChannelNoise n = channelNoise(c);
            if (!(n.sigma > 0)) continue;  // no scale to judge a gap by
            f.outputs.push_back(c.name);
            f.sigmaSensor.push_back(n.sigma);
        }
        if (f.outputs.empty())
            throw InputError(f.file->path, 1, "channels", "no measured output channel with a known sigma to compare");
    }
    say(fmt::format("replaying {} files through the nominal model", prep.size()));
    std::vector<std::string> errors(prep.size());
    parallelFor(int(prep.size()), threads, [&](int k) {
        Prepared& f = prep[std::size_t(k)];
        try {
            Replayed r = replayRecord(f.params, f);
            f.nominal = std::move(r.record);
            f.nominalTrace = std::move(r.trace);
            f.phases = ShiftPhases::fromTrace(f.nominalTrace);
            f.phaseOf = f.phases.indexOf(f.file->data.time());
        } catch (const std::exception& e) {
            errors[std::size_t(k)] = e.what();
        }
    });
    for (std::size_t k = 0; k < prep.size(); ++k)
        if (!errors[k].empty()) throw InputError(prep[k].file->path, 0, "replay", "nominal replay failed: " + errors[k]);

    // 2. Tolerance band σ_tol per file × output × phase.
    say(fmt::format("tolerance band: {} perturbed replays per file", o.toleranceSamples));
    for (Prepared& f : prep)
        f.sigmaTol.assign(f.outputs.size(), std::vector<double>(f.phases.phases().size(), 0.0));
    {
        const int jobs = int(prep.size()) * o.toleranceSamples;
        std::vector<std::vector<std::vector<double>>> acc(prep.size());
        std::vector<std::vector<std::vector<long>>> cnt(prep.size());
        for (std::size_t k = 0; k < prep.size(); ++k) {
            acc[k] = prep[k].sigmaTol;
            cnt[k].assign(prep[k].outputs.size(), std::vector<long>(prep[k].phases.phases().size(), 0));
        }
        std::mutex m;
        parallelFor(jobs, threads, [&](int job) {
            const std::size_t k = std::size_t(job / std::max(1, o.toleranceSamples));
            const int s = job % std::max(1, o.toleranceSamples);
            const Prepared& f = prep[k];
            Parameters q = f.params;
            perturbParameters(q, o.toleranceSeed + std::uint64_t(s));
            MeasuredData rec("", {}, {});
            try {
                rec = replayRecord(q, f).record;
            } catch (const std::exception&) {
                return;  // a draw the manoeuvre cannot run contributes nothing
            }
            std::lock_guard<std::mutex> lock(m);
            for (std::size_t c = 0; c < f.outputs.size(); ++c) {
                const auto& a = rec.channel(f.outputs[c]).values;
                const auto& b = f.nominal.channel(f.outputs[c]).values;
                for (std::size_t i = 0; i < a.size(); ++i)
                    if (f.phaseOf[i] >= 0) {
                        acc[k][c][std::size_t(f.phaseOf[i])] += (a[i] - b[i]) * (a[i] - b[i]);
                        ++cnt[k][c][std::size_t(f.phaseOf[i])];
                    }
            }
        });
        for (std::size_t k = 0; k < prep.size(); ++k)
            for (std::size_t c = 0; c < prep[k].outputs.size(); ++c)
                for (std::size_t ph = 0; ph < acc[k][c].size(); ++ph)
                    if (cnt[k][c][ph]) prep[k].sigmaTol[c][ph] = std::sqrt(acc[k][c][ph] / double(cnt[k][c][ph]));
    }

    const std::vector<Prepared> trainP(prep.begin(), prep.begin() + long(train.size()));
    const std::vector<Prepared> holdP(prep.begin() + long(train.size()), prep.end());

    // 3. Where: the gap table of the training files (pooled per cell), events, alignment.
    Json where;
    struct Cell {
        std::string channel, phase;
        double sum = 0, alignedSum = 0;
        long n = 0;
    };
    std::map<std::pair<std::string, std::string>, Cell> cells;
    Json eventsJson = Json::array();
    std::vector<Eigen::VectorXd> trainZ;
    for (const Prepared& f : trainP) {
        const Eigen::VectorXd z = residuals(f, f.nominal);
        trainZ.push_back(z);
        const auto evM = eventsOfRecord(f.file->data, f.params.actuator);
        const auto evS = eventsOfRecord(f.nominal, f.params.actuator);
        const Eigen::VectorXd za = alignedResiduals(f, f.nominal, evM, evS);
        Json ev = Json::object();
        for (const auto& [name, tm] : evM)
            if (auto it = evS.find(name); it != evS.end())
                ev[name] = {{"measured_s", tm}, {"nominal_s", it->second}, {"offset_s", tm - it->second}};
        eventsJson.push_back({{"file", f.file->path}, {"events", ev}});
        const std::size_t n = f.file->data.numSamples();
        for (std::size_t k = 0; k < f.outputs.size(); ++k)
            for (std::size_t i = 0; i < n; ++i) {
                if (f.phaseOf[i] < 0) continue;
                const std::string ph = f.phases.phases()[std::size_t(f.phaseOf[i])].name;
                Cell& c = cells[{f.outputs[k], ph}];
                c.channel = f.outputs[k];
                c.phase = ph;
                c.sum += z[Eigen::Index(k * n + i)] * z[Eigen::Index(k * n + i)];
                c.alignedSum += za[Eigen::Index(k * n + i)] * za[Eigen::Index(k * n + i)];
                ++c.n;
            }
    }
    std::vector<Cell> sorted;
    for (auto& [key, c] : cells) sorted.push_back(c);
    std::sort(sorted.begin(), sorted.end(), [](const Cell& a, const Cell& b) { return a.sum / a.n > b.sum / b.n; });
    Json table = Json::array();
    for (const Cell& c : sorted)
        table.push_back({{"signal", c.channel},
                         {"phase", c.phase},
                         {"gap", std::sqrt(c.sum / double(c.n))},
                         {"gap_after_event_alignment", std::sqrt(c.alignedSum / double(c.n))},
                         {"samples", c.n}});

    // Subsystem: the owner of the worst cell, tested by the subsystem alone.
    const Cell& top = sorted.front();
    std::string subsystem = ownerOf(top.channel);
    Json alone = Json::array();
    for (const Prepared& f : trainP) {
        for (SubsystemKind sk : {SubsystemKind::Clutch, SubsystemKind::Gearbox}) {
            const std::string own = subsystemName(sk);
            std::vector<std::string> chans;
            for (const std::string& c : f.outputs)
                if (ownerOf(c) == own) chans.push_back(c);
            if (chans.empty()) continue;
            try {
                const SubsystemSetup ss = makeSubsystemReplay(sk, f.file->base, f.file->data);
                const ScenarioRunResult run = runSubsystem(f.params, ss);
                const TruthLookup look = traceLookup(run.trace);
                for (const std::string& c : chans) {
                    if (run.trace.findSignal(c) < 0) continue;
                    const std::size_t k = std::size_t(std::find(f.outputs.begin(), f.outputs.end(), c) - f.outputs.begin());
                    const auto& m = f.file->data.channel(c).values;
                    double sA = 0, sW = 0;
                    long n = 0;
                    const std::size_t N = f.file->data.numSamples();
                    for (std::size_t i = 0; i < N; ++i) {
                        if (f.phaseOf[i] < 0 || f.phases.phases()[std::size_t(f.phaseOf[i])].name != top.phase) continue;
                        const double tol = f.sigmaTol[k][std::size_t(f.phaseOf[i])];
                        const double sig = std::sqrt(f.sigmaSensor[k] * f.sigmaSensor[k] + tol * tol);
                        const double za = (m[i] - look(c, f.file->data.time()[i])) / sig;
                        sA += za * za;
                        sW += trainZ[std::size_t(&f - &trainP[0])][Eigen::Index(k * N + i)] *
                              trainZ[std::size_t(&f - &trainP[0])][Eigen::Index(k * N + i)];
                        ++n;
                    }
                    if (!n) continue;
                    alone.push_back({{"file", f.file->path}, {"subsystem", own}, {"signal", c}, {"phase", top.phase},
                                     {"gap_whole_model", std::sqrt(sW / double(n))},
                                     {"gap_subsystem_alone", std::sqrt(sA / double(n))}});
                }
            } catch (const std::exception& e) {
                alone.push_back({{"file", f.file->path}, {"subsystem", own}, {"error", e.what()}});
            }
        }
    }
    // The owner driven by its measured boundary reproduces the channel: the
    // gap reaches it through that boundary (the drivetrain's speeds for the
    // gear actuator in the synchro, the engine for the clutch speeds).
    for (const Json& a : alone)
        if (a.contains("signal") && a["signal"] == top.channel && a["subsystem"] == subsystem &&
            a["gap_subsystem_alone"].get<double>() < 0.5 * a["gap_whole_model"].get<double>())
            subsystem = "drivetrain";
    where["top"] = {{"signal", top.channel}, {"phase", top.phase}, {"subsystem", subsystem},
                    {"gap", std::sqrt(top.sum / double(top.n))}};
    where["table"] = table;
    where["events"] = eventsJson;
    where["subsystem_alone"] = alone;
    where["gap_unit"] = "RMS of (measured - model) / sqrt(sigma_sensor^2 + sigma_tolerance^2)";

    // 4. Which: screen every allowed effect, refine the best, evaluate on held-out files.
    std::vector<Candidate> cands;
    for (const EffectInfo& e : effectCatalogue()) {
        if (std::count(o.exclude.begin(), o.exclude.end(), e.name)) continue;
        Candidate c;
        c.effect = &e;
        for (const EffectParam& ep : e.params)
            if (std::count(e.primary.begin(), e.primary.end(), ep.name)) c.params.push_back(&ep);
        cands.push_back(c);
    }
    Eigen::VectorXd z0(0);
    {
        Eigen::Index n = 0;
        for (const auto& v : trainZ) n += v.size();
        z0.resize(n);
        Eigen::Index off = 0;
        for (const auto& v : trainZ) {
            z0.segment(off, v.size()) = v;
            off += v.size();
        }
    }
    const double cost0 = 0.5 * z0.squaredNorm();
    say(fmt::format("screening {} candidate effects on {} training files", cands.size(), trainP.size()));
    parallelFor(int(cands.size()), threads, [&](int k) {
        Candidate& c = cands[std::size_t(k)];
        std::vector<double> x;
        for (const EffectParam* ep : c.params) x.push_back(ep->typical);
        try {
            // Non-typical parameters (e.g. tyre damping) stay at their typical value.
            const Eigen::VectorXd z1 = stacked(trainP, &c, x, 1);  // candidates already run in parallel
            const Eigen::VectorXd dz = z1 - z0;
            const double dd = dz.squaredNorm();
            c.alpha = dd > 0 ? -z0.dot(dz) / dd : 0.0;
            c.screenCost = std::min(0.5 * z1.squaredNorm(), cost0 - 0.5 * (dd > 0 ? z0.dot(dz) * z0.dot(dz) / dd : 0.0));
        } catch (const std::exception& e) {
            c.error = e.what();
            c.screenCost = std::numeric_limits<double>::infinity();
        }
    });
    std::vector<std::size_t> order(cands.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cands[a].screenCost < cands[b].screenCost; });

    // Held-out nominal gap.
    std::vector<Eigen::VectorXd> holdZ0;
    Eigen::Index nHold = 0;
    for (const Prepared& f : holdP) {
        holdZ0.push_back(residuals(f, f.nominal));
        nHold += holdZ0.back().size();
    }
    auto pooledRms = [](const std::vector<Eigen::VectorXd>& zs) {
        double s = 0;
        long n = 0;
        for (const auto& z : zs) {
            s += z.squaredNorm();
            n += long(z.size());
        }
        return n ? std::sqrt(s / double(n)) : 0.0;
    };
    const double holdGap0 = holdP.empty() ? rms(z0) : pooledRms(holdZ0);

    const int nRefine = std::min<int>(o.refine, int(cands.size()));
    for (int r = 0; r < nRefine; ++r) {
        Candidate& c = cands[order[std::size_t(r)]];
        if (!c.error.empty()) continue;
        say(fmt::format("fitting {} ({}/{})", c.effect->name, r + 1, nRefine));
        std::vector<FitParameter> fp;
        for (const EffectParam* ep : c.params) {
            const double span = ep->typical - ep->off;
            const double x0 = std::clamp(ep->off + std::clamp(c.alpha, -2.0, 3.0) * span, ep->min, ep->max);
            // Start strictly inside the bounds (the sine transform is flat at them).
            const double lo = ep->min, hi = ep->max, pad = 0.02 * (hi - lo);
            fp.push_back({ep->key, std::clamp(x0, lo + pad, hi - pad), lo, hi, std::abs(span)});
        }
        FitOptions fo;
        fo.loss = FitOptions::Loss::Huber;
        fo.lossScale = 3;
        fo.maxEvaluations = o.maxEvaluations;
        fo.threads = threads;
        fo.relativeStep = 1e-2;
        try {
            c.fit = fitLeastSquares(fp, [&](const std::vector<double>& x) { return stacked(trainP, &c, x, threads); }, fo);
            c.fitted = true;
            c.trainN = long(c.fit.residuals.size());
            c.trainCostNominal = 0.5 * z0.squaredNorm();
            c.trainCost = 0.5 * c.fit.residuals.squaredNorm();
            // BIC with the residuals' own scale (they hold model tolerance, not white noise only).
            const double s2 = std::max(1.0, z0.squaredNorm() / double(c.trainN));
            c.bicPass = 2 * (c.trainCostNominal - c.trainCost) / s2 > double(c.params.size()) * std::log(double(c.trainN));
            if (!holdP.empty()) {
                std::vector<Eigen::VectorXd> each;
                stacked(holdP, &c, c.fit.value, threads, &each);
                c.holdZ = each;
                c.holdBefore = holdGap0;
                c.holdAfter = pooledRms(each);
            } else {
                c.holdBefore = rms(z0);
                c.holdAfter = rms(c.fit.residuals);
            }
            c.shrink = c.holdBefore > 0 ? 1 - c.holdAfter / c.holdBefore : 0;
        } catch (const std::exception& e) {
            c.error = e.what();
        }
    }

    // Ranking: fitted candidates by held-out shrink, then the screened rest.
    std::vector<std::size_t> ranked(order.begin(), order.end());
    std::stable_sort(ranked.begin(), ranked.end(), [&](std::size_t a, std::size_t b) {
        if (cands[a].fitted != cands[b].fitted) return cands[a].fitted;
        return cands[a].fitted ? cands[a].shrink > cands[b].shrink : false;
    });
    Json ranking = Json::array();
    for (std::size_t idx : ranked) {
        const Candidate& c = cands[idx];
        Json j = {{"effect", c.effect->name}, {"subsystem", c.effect->subsystem},
                  {"screen_cost", std::isfinite(c.screenCost) ? Json(c.screenCost) : Json(nullptr)},
                  {"fitted", c.fitted}};
        if (!c.error.empty()) j["error"] = c.error;
        if (c.fitted) {
            Json params = Json::object();
            for (std::size_t k = 0; k < c.params.size(); ++k)
                params[c.params[k]->name] = {{"value", c.fit.value[k]}, {"std_error", c.fit.stdError[k]},
                                             {"unit", c.params[k]->unit}, {"key", c.params[k]->key}};
            j["params"] = params;
            j["holdout_gap_before"] = c.holdBefore;
            j["holdout_gap_after"] = c.holdAfter;
            j["shrink"] = c.shrink;
            j["bic_pass"] = c.bicPass;
            j["training_gain"] = c.trainCostNominal > 0 ? 1 - c.trainCost / c.trainCostNominal : 0.0;
            j["evaluations"] = c.fit.evaluations;
            j["warnings"] = c.fit.warnings;
        }
        ranking.push_back(j);
    }

    // 5. Verdict.
    const Candidate* best = nullptr;
    for (std::size_t idx : ranked)
        if (cands[idx].fitted) {
            best = &cands[idx];
            break;
        }
    Json verdict;
    std::string verdictName;
    // Beyond the band the nominal tolerance already covers (e.g. sync_mu vs kgS ±5 %).
    auto beyondTolerance = [](const Candidate& c) {
        for (std::size_t k = 0; k < c.params.size(); ++k)
            if (std::abs(c.fit.value[k] - c.params[k]->off) > c.params[k]->toleranceBand) return true;
        return false;
    };
    // An effect is named only for a held-out gap that noise and tolerance do
    // not explain, with training evidence (BIC) and a held-out shrink of at
    // least `minShrink`, its size beyond the tolerance band. (Naming an effect
    // on training evidence alone was tried: on a null case with ±5 % draws the
    // synchroniser scale then "explains" 48 % of the training cost — the
    // perturbed synchro time — and is a false alarm.)
    const bool holdSignificant = holdGap0 > o.noneGap;
    if (holdSignificant && best && best->bicPass && best->shrink >= o.minShrink && beyondTolerance(*best)) {
        verdictName = best->effect->name;
        Json params = Json::object();
        for (std::size_t k = 0; k < best->params.size(); ++k)
            params[best->params[k]->name] = {{"value", best->fit.value[k]}, {"std_error", best->fit.stdError[k]},
                                             {"unit", best->params[k]->unit}};
        // Confidence: the margin over the runner-up's shrink.
        double second = 0;
        for (std::size_t idx : ranked)
            if (&cands[idx] != best && cands[idx].fitted) {
                second = std::max(second, cands[idx].shrink);
                break;
            }
        const double gain = 1 - best->trainCost / best->trainCostNominal;
        verdict = {{"effect", verdictName},
                   {"params", params},
                   {"holdout_shrink", best->shrink},
                   {"training_gain", gain},
                   {"confidence", best->shrink - second >= 0.2 ? "high" : "low"},
                   {"runner_up_shrink", second}};
    } else {
        // "none" only if neither the training nor the held-out files show a
        // gap beyond noise and tolerance; else no allowed candidate removes it.
        const double trainGap = rms(z0);
        verdictName = std::max(holdGap0, trainGap) <= o.noneGap ? "none" : "unexplained";
        verdict = {{"effect", verdictName},
                   {"params", Json::object()},
                   {"holdout_shrink", best ? best->shrink : 0.0},
                   {"holdout_gap", holdGap0},
                   {"training_gap", trainGap},
                   {"best_candidate", best ? Json(best->effect->name) : Json(nullptr)},
                   {"reason", verdictName == "none"
                                  ? fmt::format("training gap {:.3g} and held-out gap {:.3g} are within {:.3g} (sensor noise "
                                                "and parameter tolerance) and no candidate passes",
                                                trainGap, holdGap0, o.noneGap)
                                  : fmt::format("no allowed effect removes the gap (best: {}, training gain {:.0f} %, "
                                                "held-out shrink {:.0f} %)",
                                                best ? best->effect->name : "-",
                                                best ? 100 * (1 - best->trainCost / best->trainCostNominal) : 0.0,
                                                100 * (best ? best->shrink : 0.0))}};
    }

    // 6. How far: per signal × phase on the held-out files, before and after.
    Json howFar = Json::array();
    DiagnosisResult out;
    if (best && verdictName == best->effect->name && !holdP.empty()) {
        for (std::size_t h = 0; h < holdP.size(); ++h) {
            const Prepared& f = holdP[h];
            const auto before = cellGaps(f, holdZ0[h]);
            const auto after = cellGaps(f, best->holdZ[h]);
            for (std::size_t k = 0; k < f.outputs.size(); ++k)
                for (std::size_t ph = 0; ph < f.phases.phases().size(); ++ph)
                    if (before[k][ph] >= 0)
                        howFar.push_back({{"file", f.file->path},
                                          {"signal", f.outputs[k]},
                                          {"phase", f.phases.phases()[ph].name},
                                          {"gap_before", before[k][ph]},
                                          {"gap_after", after[k][ph]}});
        }
    }
    // Traces of the worst training cells: measured, nominal, corrected.
    {
        const Candidate* corr = (best && verdictName == best->effect->name) ? best : nullptr;
        std::vector<MeasuredData> corrected;
        if (corr) stacked(trainP, corr, corr->fit.value, threads, nullptr, &corrected);
        std::set<std::string> done;
        for (const Cell& c : sorted) {
            if (done.size() >= 3) break;
            if (!done.insert(c.channel).second) continue;
            const Prepared& f = trainP.front();
            if (std::find(f.outputs.begin(), f.outputs.end(), c.channel) == f.outputs.end()) continue;
            DiagnosisResult::Trace t{f.file->path, c.channel, c.phase, f.file->data.time(), f.meas(c.channel),
                                     f.nominal.channel(c.channel).values, {}};
            if (corr) t.corrected = corrected.front().channel(c.channel).values;
            out.traces.push_back(std::move(t));
        }
    }

    Json files = Json::array();
    for (const Prepared& f : prep)
        files.push_back({{"file", f.file->path},
                         {"role", &f < &prep[0] + long(train.size()) ? "train" : "holdout"},
                         {"scenario", f.file->base.name},
                         {"samples", f.file->data.numSamples()},
                         {"outputs", f.outputs},
                         {"phases", f.phases.toJson()}});
    out.report = {{"files", files},
                  {"excluded", o.exclude},
                  {"where", where},
                  {"ranking", ranking},
                  {"verdict", verdict},
                  {"how_far", {{"holdout_gap_before", holdGap0},
                               {"holdout_gap_after", best && verdictName == best->effect->name ? best->holdAfter : holdGap0},
                               {"cells", howFar}}},
                  {"settings", {{"tolerance_samples", o.toleranceSamples},
                                {"refine", o.refine},
                                {"min_shrink", o.minShrink},
                                {"none_gap", o.noneGap},
                                {"max_evaluations", o.maxEvaluations}}}};

    // report.md
    std::string md = "# Sim-to-real gap diagnosis\n\n";
    md += fmt::format("Training files: {}; held-out files: {}. Gaps are RMS of (measured − model) in units of "
                      "sqrt(σ_sensor² + σ_tolerance²): about 1 for a model that is right within its parameter tolerance.\n\n",
                      train.size(), holdout.size());
    md += fmt::format("## Verdict: **{}**\n\n", verdictName);
    if (verdict.contains("reason")) md += verdict["reason"].get<std::string>() + ".\n\n";
    else {
        md += fmt::format("Held-out gap {:.3g} → {:.3g} (shrink {:.0f} %), confidence {}.\n\n", best->holdBefore,
                          best->holdAfter, 100 * best->shrink, verdict["confidence"].get<std::string>());
        for (std::size_t k = 0; k < best->params.size(); ++k)
            md += fmt::format("- {} = {:.4g} ± {:.2g} {}\n", best->params[k]->key, best->fit.value[k],
                              best->fit.stdError[k], best->params[k]->unit);
        md += "\n";
    }
    md += fmt::format("## Where\n\nLargest gap: **{}** in **{}** ({:.3g}), subsystem **{}**.\n\n", top.channel,
                      top.phase, std::sqrt(top.sum / double(top.n)), subsystem);
    md += "| signal | phase | gap | after event alignment |\n|---|---|---|---|\n";
    for (std::size_t k = 0; k < std::min<std::size_t>(12, sorted.size()); ++k)
        md += fmt::format("| {} | {} | {:.3g} | {:.3g} |\n", sorted[k].channel, sorted[k].phase,
                          std::sqrt(sorted[k].sum / double(sorted[k].n)),
                          std::sqrt(sorted[k].alignedSum / double(sorted[k].n)));
    md += "\nEvent timing (measured − nominal):\n\n";
    for (const Json& f : eventsJson)
        for (const auto& [name, e] : f["events"].items())
            md += fmt::format("- {} {}: {:+.1f} ms\n", f["file"].get<std::string>(), name,
                              1e3 * e["offset_s"].get<double>());
    md += "\n## Which: candidates\n\n| effect | fitted | params | held-out before | after | shrink | BIC |\n|---|---|---|---|---|---|---|\n";
    for (std::size_t idx : ranked) {
        const Candidate& c = cands[idx];
        if (c.fitted)
            md += fmt::format("| {} | yes | {} | {:.3g} | {:.3g} | {:.0f} % | {} |\n", c.effect->name,
                              fmtParams(c, c.fit.value), c.holdBefore, c.holdAfter, 100 * c.shrink,
                              c.bicPass ? "pass" : "fail");
        else
            md += fmt::format("| {} | screened | | | | | {} |\n", c.effect->name, c.error.empty() ? "" : "run failed");
    }
    out.report["markdown"] = nullptr;
    out.report.erase("markdown");
    out.markdown = md;
    return out;
}

}  // namespace amt
