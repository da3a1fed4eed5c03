#include "diagnosis/Diagnosis.h"
#include "diagnosis/Diagnosis_internal.h"
#include "diagnosis/Stages_internal.h"
#include "model/Effects.h"
#include "core/InputError.h"
#include "core/Interpolate.h"
#include "studies/LeastSquares.h"
#include "core/ParallelFor.h"
#include "studies/Replay.h"
#include "studies/ScenarioRun.h"
#include "studies/SensorModel.h"
#include "studies/ShiftPhases.h"
#include "studies/SubsystemReplay.h"
#include "studies/Synth.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <iterator>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <thread>

namespace amt {

using namespace diagnosis_internal;

namespace {

/** The subsystem a measured channel belongs to. */
std::string ownerOf(const std::string& c) {
    if (c == "x_c1" || c == "x_c2" || c == "n_c") return "clutch";
    if (c.rfind("omega", 0) == 0 || c.rfind("T_", 0) == 0) return "drivetrain";
    return "gearbox";  // x_p, x_1, x_2, p_*, x_v*, q_*
}

/** The subsystem a bench model tests. */
std::string benchSubsystem(const std::string& model) {
    return model == "clutch_actuator" || model == "clutch_dyno" ? "clutch" : "gearbox";
}

/** A bench has no automaton: its phases follow the commanded inputs (ShiftPhases::fromCommands):
the scenario's own table of each, the manoeuvre as commanded, else the record's channel that
drives the replay. A measured pressure carries the sensor's noise (5 kPa), which over five
samples beats the 0.5 % slope threshold and would cut a hold into rising and falling runs. */
ShiftPhases benchPhases(const Prepared& f) {
    const std::vector<double>& t = f.replay.sampleTimes;
    std::vector<std::pair<std::string, std::vector<double>>> commands;
    for (const char* name : {"i_1", "i_2", "p_cp", "p_1", "p_2"}) {
        const Table1D* command = nullptr;
        for (const Scenario* sc : {&f.file->base, &f.replay.scenario})
            if (!command && sc->hasInput(name)) command = &sc->inputs.at(name);
        if (!command) continue;
        std::vector<double> u;
        for (double ti : t) u.push_back((*command)(ti));
        commands.emplace_back(name, std::move(u));
    }
    return ShiftPhases::fromCommands(t, commands);
}

std::string fmtParams(const Candidate& c, const std::vector<double>& x) {
    std::string s;
    for (std::size_t k = 0; k < c.params.size(); ++k)
        s += fmt::format("{}{}={:.4g}", k ? "," : "", c.params[k]->name, x[k]);
    return s;
}

}  // namespace

namespace diagnosis_internal {

bool isBench(const Prepared& f) { return f.replay.scenario.model != "driveline"; }

double fitStartValue(const EffectParam& ep, double alpha, double largest) {
    const double span = ep.typical - ep.off;
    const double x0 = std::clamp(ep.off + std::clamp(alpha, -2.0, largest + 1) * span, ep.min, ep.max);
    const double pad = 0.02 * (ep.max - ep.min);
    return std::clamp(x0, ep.min + pad, ep.max - pad);
}

std::pair<double, double> magnitudeRange(const EffectParam& ep) {
    if (ep.inverse) return {0.0, ep.typical / ep.min};
    const double a1 = magnitudeOf(ep, ep.min), a2 = magnitudeOf(ep, ep.max);
    return {std::min(a1, a2), std::max(a1, a2)};
}

std::vector<const EffectParam*> primaryParams(const EffectInfo& e) {
    std::vector<const EffectParam*> ps;
    for (const EffectParam& ep : e.params)
        if (std::count(e.primary.begin(), e.primary.end(), ep.name)) ps.push_back(&ep);
    return ps;
}

bool beyondToleranceBand(const std::vector<const EffectParam*>& ps, const std::vector<double>& values) {
    for (std::size_t k = 0; k < ps.size(); ++k)
        if (std::abs(values[k] - ps[k]->off) > ps[k]->toleranceBand) return true;
    return false;
}

bool bicPasses(double chi2Nominal, double chi2, std::size_t k, double n) {
    const double s2 = std::max(1.0, chi2Nominal / n);
    return (chi2Nominal - chi2) / s2 > double(k) * std::log(n);
}

}  // namespace diagnosis_internal

std::vector<double> localToleranceBand(const std::vector<std::vector<double>>& cellSigma,
                                       const std::vector<int>& phaseOf, const std::vector<Eigen::VectorXd>& drawDev,
                                       int window) {
    const std::size_t n = phaseOf.size(), outputs = cellSigma.size();
    std::vector<double> row(outputs * n, 0.0);
    for (std::size_t k = 0; k < outputs; ++k)
        for (std::size_t i = 0; i < n; ++i)
            if (phaseOf[i] >= 0) row[k * n + i] = cellSigma[k][std::size_t(phaseOf[i])];
    if (window <= 0) return row;
    for (std::size_t k = 0; k < outputs; ++k)
        for (std::size_t i = 0; i < n; ++i) {
            if (phaseOf[i] < 0) continue;
            const std::size_t lo = i >= std::size_t(window) ? i - std::size_t(window) : 0;
            const std::size_t hi = std::min(n - 1, i + std::size_t(window));
            double s2 = 0;
            long m = 0;
            for (const Eigen::VectorXd& d : drawDev) {
                if (d.size() != Eigen::Index(outputs * n)) continue;  // a failed draw
                for (std::size_t j = lo; j <= hi; ++j)
                    if (phaseOf[j] == phaseOf[i]) {
                        s2 += d[Eigen::Index(k * n + j)] * d[Eigen::Index(k * n + j)];
                        ++m;
                    }
            }
            if (m) row[k * n + i] = std::max(row[k * n + i], std::sqrt(s2 / double(m)));
        }
    return row;
}

double detectableMagnitude(const std::vector<std::pair<double, double>>& screened, double threshold, double mMax) {
    if (!(threshold > 0)) return 0;
    double m0 = 0, s0 = 0, slope = 0;
    for (const auto& [m, s] : screened) {
        if (!(m > m0) || !std::isfinite(s)) continue;
        if (s >= threshold) return m0 + (threshold - s0) / (s - s0) * (m - m0);
        slope = (s - s0) / (m - m0);
        m0 = m;
        s0 = s;
    }
    if (!(slope > 0)) return NAN;
    const double m = m0 + (threshold - s0) / slope;
    return m <= mMax ? m : NAN;
}

std::vector<std::string> paramsAtRangeEdge(const std::vector<const EffectParam*>& ps, const std::vector<double>& values) {
    std::vector<std::string> out;
    for (std::size_t k = 0; k < ps.size(); ++k) {
        const EffectParam& e = *ps[k];
        const int side = boundSide(values[k], e.min, e.max);
        if ((side < 0 && e.min != e.off) || (side > 0 && e.max != e.off)) out.push_back(e.name);
    }
    return out;
}

LinePrediction predictAlong(const Eigen::VectorXd& a, const Eigen::VectorXd& d, bool between) {
    const double dd = d.squaredNorm();
    LinePrediction out;
    out.t = dd > 0 ? -a.dot(d) / dd : 0.0;
    if (between) out.t = std::clamp(out.t, 0.0, 1.0);
    out.cost = std::min(0.5 * (a + d).squaredNorm(), 0.5 * (a + out.t * d).squaredNorm());
    return out;
}

// A gap g (RMS of z, floor 1 for a right model) holds √(g² − 1) beyond the
// floor, and a correction can remove only that part (a perfect one leaves
// g ≈ 1, a raw shrink of only 1 − 1/g).
double excessShrinkOf(double before, double after) {
    const double eb = std::sqrt(std::max(before * before - 1, 0.0));
    const double ea = std::sqrt(std::max(after * after - 1, 0.0));
    return eb > 0 ? 1 - ea / eb : 0.0;
}

ToleranceNullGain toleranceNullGain(const Eigen::VectorXd& trainChange, const Eigen::VectorXd& holdChange,
                                    const std::vector<Eigen::VectorXd>& trainDraws,
                                    const std::vector<Eigen::VectorXd>& holdDraws) {
    ToleranceNullGain out;
    const bool onTraining = holdChange.size() == 0 && holdDraws.empty();
    if (!onTraining && holdDraws.size() != trainDraws.size())
        throw std::invalid_argument("toleranceNullGain: as many held-out draws as training draws are needed");
    const double dd = trainChange.squaredNorm();
    if (!(dd > 0)) return out;  // no change: nothing won
    std::vector<double> g;
    for (std::size_t s = 0; s < trainDraws.size(); ++s) {
        const Eigen::VectorXd& dt = trainDraws[s];
        if (dt.size() != trainChange.size()) continue;
        const double beta = -trainChange.dot(dt) / dd;  // the change scaled to fit the draw's training rows
        if (onTraining) {
            g.push_back(beta * beta * dd);
            continue;
        }
        const Eigen::VectorXd& dh = holdDraws[s];
        if (dh.size() != holdChange.size()) continue;
        g.push_back(-2 * beta * dh.dot(holdChange) - beta * beta * holdChange.squaredNorm());
    }
    out.draws = int(g.size());
    if (g.empty()) return out;
    for (double v : g) out.mean += v / double(g.size());
    if (g.size() > 1) {
        double ss = 0;
        for (double v : g) ss += (v - out.mean) * (v - out.mean);
        out.sd = std::sqrt(ss / double(g.size() - 1));
    }
    return out;
}

LeftOutCell leaveOneCellOut(const Eigen::VectorXd& before, const Eigen::VectorXd& after, const std::vector<int>& cellOf) {
    if (before.size() != after.size() || std::size_t(before.size()) != cellOf.size())
        throw std::invalid_argument("leaveOneCellOut: before, after and cellOf differ in length");
    std::map<int, double> gain;
    double total = 0;
    for (Eigen::Index r = 0; r < before.size(); ++r) {
        const double g = before[r] * before[r] - after[r] * after[r];
        total += g;
        if (cellOf[std::size_t(r)] >= 0) gain[cellOf[std::size_t(r)]] += g;
    }
    LeftOutCell out;
    double most = 0;
    for (const auto& [cell, g] : gain)
        if (g > most) {
            most = g;
            out.cell = cell;
        }
    out.reduction = total > 0 ? most / total : 0.0;
    double b2 = 0, a2 = 0;
    long n = 0;
    for (Eigen::Index r = 0; r < before.size(); ++r)
        if (out.cell < 0 || cellOf[std::size_t(r)] != out.cell) {
            b2 += before[r] * before[r];
            a2 += after[r] * after[r];
            ++n;
        }
    out.gapBefore = n ? std::sqrt(b2 / double(n)) : 0.0;
    out.gapAfter = n ? std::sqrt(a2 / double(n)) : 0.0;
    return out;
}

bool passesVerdictTests(const NamingEvidence& e, const DiagnosisOptions& o) {
    const bool holdSignificant = e.judgedAgainstNull || e.holdoutGapBefore > o.noneGap;
    // NaN: the rest was not checked (a caller without cells).
    auto restPasses = [&](double before, double after) {
        return std::isnan(before) || excessShrinkOf(before, after) >= o.minShrink;
    };
    return holdSignificant && e.bicPass && e.holdoutPass && e.beyondTolerance &&
           excessShrinkOf(e.trainingGapBefore, e.trainingGapAfter) >= o.minShrink &&
           excessShrinkOf(e.holdoutGapBefore, e.holdoutGapAfter) >= o.minShrink &&
           restPasses(e.trainingRestBefore, e.trainingRestAfter) && restPasses(e.holdoutRestBefore, e.holdoutRestAfter);
}

std::vector<std::size_t> notToldApart(const std::vector<VerdictStanding>& c, std::size_t best, double margin) {
    std::vector<std::size_t> out;
    for (std::size_t k = 0; k < c.size(); ++k)
        if (k != best && c[k].passes && c[best].holdoutShrink - c[k].holdoutShrink < margin) out.push_back(k);
    return out;
}

void checkScreenSizes(const std::vector<double>& sizes, const std::string& field) {
    const std::string given = fmt::format("{}", fmt::join(sizes, ","));
    if (sizes.empty() || sizes.size() > kMaxScreenSizes)
        throw InputError(field, 0, given, fmt::format("give 1 to {} screening sizes", kMaxScreenSizes));
    if (sizes.front() != 1.0)
        throw InputError(field, 0, given, "the first screening size must be 1 (the typical effect)");
    for (std::size_t k = 1; k < sizes.size(); ++k)
        if (!std::isfinite(sizes[k]) || !(sizes[k] > sizes[k - 1]))
            throw InputError(field, 0, given, "screening sizes must be finite and strictly ascending");
}

const std::vector<std::string>& defaultNuisanceKeys() {
    static const std::vector<std::string> keys{"clutch.Acp", "clutch.cr0", "clutch.fc0", "valve.kf", "actuator.x1_min", "actuator.x2_max",
                                                  "valve.Ac", "actuator.Ap", "clutch.kc", "actuator.bvp", "clutch.mu_c", "gearbox.kgS"};
    return keys;
}

DiagnosisResult diagnose(const Parameters& p, const std::vector<DiagnosisFile>& train,
                         const std::vector<DiagnosisFile>& holdout, const DiagnosisOptions& o) {
    if (train.empty()) throw InputError("--train", 0, "train", "at least one training file is needed");
    checkPerturbSpread(o.toleranceSpread, "--tolerance-spread");  // before any replay
    checkScreenSizes(o.screenSizes, "--screen-sizes");
    for (const std::string& e : o.exclude) findEffect(e, "--exclude");
    for (const std::string& e : o.evaluate) {
        Parameters q = p;
        applyEffectSpec(q, e, "--evaluate");
    }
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
        f.role = k < train.size() ? "train" : "holdout";
        f.params = p;
        f.file->base.applyParameterOverrides(f.params);
        f.params.validate();
        f.replay = makeModelReplay(f.file->base, f.file->data);  // a bench record on its own plant
        for (const MeasuredChannel& c : f.file->data.channels()) {
            // A channel the replay is driven by is no output (a bench's supply pressures).
            const auto& imposed = f.replay.imposed;
            if (c.discrete || MeasuredData::isInputChannel(c.name) ||
                std::find(imposed.begin(), imposed.end(), c.name) != imposed.end())
                continue;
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
            Replayed r = replayCached(f.params, f, o.cache.get());
            f.nominal = std::move(r.record);
            f.nominalTrace = std::move(r.trace);
            f.phases = isBench(f) ? benchPhases(f) : ShiftPhases::fromTrace(f.nominalTrace);
            f.phaseOf = f.phases.indexOf(f.file->data.time());
            if (!isBench(f)) {  // a bench runs no shift: x_p passing a synchro position is no synchro event
                f.nominalEvents = eventsOfRecord(f.nominal, f.params.actuator);
                f.measuredEvents = eventsOfRecord(f.file->data, f.params.actuator);
            }
        } catch (const std::exception& e) {
            errors[std::size_t(k)] = e.what();
        }
    });
    for (std::size_t k = 0; k < prep.size(); ++k)
        if (!errors[k].empty()) throw InputError(prep[k].file->path, 0, "replay", "nominal replay failed: " + errors[k]);

    // 2. Tolerance band σ_tol per file × output × phase (the draws' deviations kept for the calibration).
    std::vector<std::vector<Eigen::VectorXd>> tolDev;  // [file][draw], empty if the draw failed
    say(fmt::format("tolerance band: {} perturbed replays per file (±{:g} %)", o.toleranceSamples, 100 * o.toleranceSpread));
    for (Prepared& f : prep)
        f.sigmaTol.assign(f.outputs.size(), std::vector<double>(f.phases.phases().size(), 0.0));
    {
        const int S = std::max(1, o.toleranceSamples), jobs = int(prep.size()) * o.toleranceSamples;
        std::vector<std::map<std::string, double>> evD(std::size_t(std::max(0, jobs)));
        tolDev.assign(prep.size(), std::vector<Eigen::VectorXd>(std::size_t(std::max(0, o.toleranceSamples))));
        parallelFor(jobs, threads, [&](int job) {
            const std::size_t k = std::size_t(job / S);
            const int s = job % S;
            const Prepared& f = prep[k];
            Parameters q = f.params;
            perturbParameters(q, o.toleranceSeed + std::uint64_t(s), o.toleranceSpread);
            MeasuredData rec("", {}, {});
            try {
                rec = replayCached(q, f, o.cache.get()).record;
            } catch (const std::exception&) {
                return;  // a draw the manoeuvre cannot run contributes nothing
            }
            const std::size_t n = f.file->data.numSamples();
            Eigen::VectorXd& dev = tolDev[k][std::size_t(s)];  // sim_draw − sim_nominal, stacked like the rows
            dev.resize(Eigen::Index(f.outputs.size() * n));
            for (std::size_t c = 0; c < f.outputs.size(); ++c) {
                const auto& a = rec.channel(f.outputs[c]).values;
                const auto& b = f.nominal.channel(f.outputs[c]).values;
                for (std::size_t i = 0; i < n; ++i) dev[Eigen::Index(c * n + i)] = a[i] - b[i];
            }
            evD[std::size_t(job)] = eventsOfRecord(rec, f.params.actuator);
        });
        for (std::size_t k = 0; k < prep.size(); ++k) {
            Prepared& f = prep[k];
            const std::size_t n = f.file->data.numSamples();
            // Each cell's RMS over the draws, summed in draw order (not in
            // completion order: the report must not depend on thread timing).
            std::vector<std::vector<double>> sum(f.sigmaTol.size(), std::vector<double>(f.phases.phases().size(), 0.0));
            std::vector<std::vector<long>> cnt(f.sigmaTol.size(), std::vector<long>(f.phases.phases().size(), 0));
            for (int s = 0; s < o.toleranceSamples; ++s) {
                const Eigen::VectorXd& dev = tolDev[k][std::size_t(s)];
                if (dev.size() == 0) continue;  // a failed draw
                for (std::size_t c = 0; c < sum.size(); ++c)
                    for (std::size_t i = 0; i < n; ++i)
                        if (f.phaseOf[i] >= 0) {
                            sum[c][std::size_t(f.phaseOf[i])] += dev[Eigen::Index(c * n + i)] * dev[Eigen::Index(c * n + i)];
                            ++cnt[c][std::size_t(f.phaseOf[i])];
                        }
                const std::size_t job = k * std::size_t(S) + std::size_t(s);
                for (const auto& [name, tn] : f.nominalEvents) {
                    const auto it = evD[job].find(name);
                    f.drawEventOffsets[name].push_back(it == evD[job].end() ? NAN : it->second - tn);
                }
            }
            for (std::size_t c = 0; c < sum.size(); ++c)
                for (std::size_t ph = 0; ph < sum[c].size(); ++ph)
                    if (cnt[c][ph]) f.sigmaTol[c][ph] = std::sqrt(sum[c][ph] / double(cnt[c][ph]));
            f.sigmaTolRow = localToleranceBand(f.sigmaTol, f.phaseOf, tolDev[k], o.toleranceWindow);
            const std::vector<double>& t = f.file->data.time();
            const double dt = t.size() > 1 ? (t.back() - t.front()) / double(t.size() - 1) : 0.0;
            f.eventChecks = checkEvents(f.measuredEvents, f.nominalEvents, f.drawEventOffsets, dt);
        }
    }

    const std::vector<Prepared> trainP(prep.begin(), prep.begin() + long(train.size()));
    const std::vector<Prepared> holdP(prep.begin() + long(train.size()), prep.end());
    // Each stacked row's cell (file × signal × phase) for the left-out-cell test.
    struct CellName {
        std::string file, signal, phase;
    };
    std::vector<CellName> cellNames;
    auto cellsOf = [&](const std::vector<Prepared>& files) {
        std::vector<int> of;
        for (const Prepared& f : files) {
            const std::size_t n = f.file->data.numSamples(), np = f.phases.phases().size();
            const int first = int(cellNames.size());
            for (std::size_t k = 0; k < f.outputs.size(); ++k)
                for (std::size_t ph = 0; ph < np; ++ph)
                    cellNames.push_back({f.file->path, f.outputs[k], f.phases.phases()[ph].name});
            for (std::size_t k = 0; k < f.outputs.size(); ++k)
                for (std::size_t i = 0; i < n; ++i)
                    of.push_back(f.phaseOf[i] < 0 ? -1 : first + int(k * np) + f.phaseOf[i]);
        }
        return of;
    };
    const std::vector<int> trainCellOf = cellsOf(trainP), holdCellOf = cellsOf(holdP);

    // 3. Where: the gap table of the training files (pooled per cell), events, alignment.
    Json where;
    struct Cell {
        std::string channel, phase;
        std::string bench;                            // the bench model of a bench record's cell, else empty
        double sum = 0, alignedSum = 0, tolSum = 0;  // Σz², Σz² aligned, Σσ_tol² [SI²]
        long n = 0;
    };
    std::map<std::pair<std::string, std::string>, Cell> cells;
    Json eventsJson = Json::array();
    std::vector<Eigen::VectorXd> trainZ;
    for (const Prepared& f : trainP) {
        const Eigen::VectorXd z = residuals(f, f.nominal);
        trainZ.push_back(z);
        const Eigen::VectorXd za = alignedResiduals(f, f.nominal, f.measuredEvents, f.nominalEvents);
        Json ev = Json::object();
        for (const EventCheck& e : f.eventChecks)
            if (!std::isnan(e.measured) && !std::isnan(e.nominal))
                ev[e.event] = {{"measured_s", e.measured},
                               {"nominal_s", e.nominal},
                               {"offset_s", e.measured - e.nominal},
                               {"tolerance_s", e.tolerance}};
        eventsJson.push_back({{"file", f.file->path}, {"events", ev}});
        const std::size_t n = f.file->data.numSamples();
        for (std::size_t k = 0; k < f.outputs.size(); ++k)
            for (std::size_t i = 0; i < n; ++i) {
                if (f.phaseOf[i] < 0) continue;
                const std::string ph = f.phases.phases()[std::size_t(f.phaseOf[i])].name;
                Cell& c = cells[{f.outputs[k], ph}];
                c.channel = f.outputs[k];
                c.phase = ph;
                if (isBench(f)) c.bench = f.replay.scenario.model;
                c.sum += z[Eigen::Index(k * n + i)] * z[Eigen::Index(k * n + i)];
                c.alignedSum += za[Eigen::Index(k * n + i)] * za[Eigen::Index(k * n + i)];
                c.tolSum += f.sigmaTolRow[k * n + i] * f.sigmaTolRow[k * n + i];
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
                         {"sigma_tolerance", std::sqrt(c.tolSum / double(c.n))},
                         {"samples", c.n}});

    // Subsystem: the owner of the worst cell, tested by the subsystem alone.
    const Cell& top = sorted.front();
    // A bench cell's subsystem is its bench's (the dyno's speeds are the clutch's).
    std::string subsystem = top.bench.empty() ? ownerOf(top.channel) : benchSubsystem(top.bench);
    Json alone = Json::array();
    for (const Prepared& f : trainP) {
        if (isBench(f)) continue;  // a bench is one subsystem already, driven by its measured boundary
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
                        const double tol = f.sigmaTolRow[k * N + i];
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
    // Shift events no parameter tolerance explains, on every file (a failed or
    // re-timed shift dominates that file's gap; no catalogue effect is fitted
    // to it any better than the tolerance is).
    Json eventFlags = Json::array();
    for (const Prepared& f : prep) {
        for (const EventCheck& e : f.eventChecks) {
            if (e.kind.empty()) continue;
            auto num = [](double x) { return std::isnan(x) ? Json(nullptr) : Json(x); };
            std::string msg;
            if (e.kind == "missing")
                msg = fmt::format("{}: {} (nominal {:.3f} s) not seen in the measured record: a failed or unfinished shift",
                                  f.file->path, e.event, e.nominal);
            else if (e.kind == "extra")
                msg = fmt::format("{}: {} at {:.3f} s in the measured record, none in the nominal replay of {} "
                                  "(is that the file's manoeuvre? FILE.csv@SCENARIO.yaml names it)",
                                  f.file->path, e.event, e.measured, f.file->base.name);
            else
                msg = fmt::format("{}: {} {:+.1f} ms from nominal, beyond the tolerance draws' ±{:.1f} ms: a re-timed shift",
                                  f.file->path, e.event, 1e3 * (e.measured - e.nominal), 1e3 * e.tolerance);
            eventFlags.push_back({{"file", f.file->path},
                                  {"role", f.role},
                                  {"event", e.event},
                                  {"kind", e.kind},
                                  {"measured_s", num(e.measured)},
                                  {"nominal_s", num(e.nominal)},
                                  {"tolerance_s", e.tolerance},
                                  {"draws_missing", e.drawsMissing},
                                  {"message", msg}});
        }
    }
    where["event_flags"] = eventFlags;
    where["subsystem_alone"] = alone;
    where["gap_unit"] = "RMS of (measured - model) / sqrt(sigma_sensor^2 + sigma_tolerance^2)";

    // 4. Which: screen every allowed effect, refine the best, evaluate on held-out files.
    auto candidateOf = [](const EffectInfo& e) {
        Candidate c;
        c.effect = &e;
        c.params = primaryParams(e);
        return c;
    };
    std::vector<Candidate> cands;
    for (const EffectInfo& e : effectCatalogue())
        if (!std::count(o.exclude.begin(), o.exclude.end(), e.name)) cands.push_back(candidateOf(e));
    const Eigen::VectorXd z0 = concat(trainZ);
    // Each candidate at a few sizes (o.screenSizes: its typical one and
    // larger ones, valueAtMagnitude), the best prediction (predictAlong) kept.
    // A linearisation at the typical size misjudges a nonlinear effect far
    // from it (a 5000 N·m/rad tyre seen from 2e4 ranked fifth; 4 % entrained
    // air from 1 %), and two sizes can straddle the one a play's non-monotonic
    // effect needs (backlash 0.08 between 0.04 and 0.16: docs/diagnosis.md).
    // The signature RMS at which an effect alone lifts a within-tolerance gap to noneGap.
    const double detectThr = std::sqrt(std::max(0.0, o.noneGap * o.noneGap - 1));
    const std::size_t numSizes = o.screenSizes.size();
    say(fmt::format("screening {} candidate effects at {} sizes on {} training files", cands.size(), numSizes,
                    trainP.size()));
    auto screenAll = [&](std::vector<Candidate>& list) {
        for (Candidate& c : list) c.screens.assign(numSizes, Candidate::Screen{});
        parallelFor(int(list.size() * numSizes), threads, [&](int job) {
            Candidate& c = list[std::size_t(job) / numSizes];
            const std::size_t size = std::size_t(job) % numSizes;
            auto valuesAt = [&](std::size_t k) {
                std::vector<double> x;
                for (const EffectParam* ep : c.params) x.push_back(valueAtMagnitude(*ep, o.screenSizes[k]));
                return x;
            };
            Candidate::Screen& sc = c.screens[size];
            sc.values = valuesAt(size);
            if (size > 0 && sc.values == valuesAt(size - 1)) {
                sc.error = "the range clamps this size to the previous one's value";  // nothing new to run
                return;
            }
            try {
                // Non-typical parameters (e.g. tyre damping) stay at their typical value.
                const Eigen::VectorXd z1 = stacked(trainP, &c, sc.values, 1, nullptr, nullptr, o.cache.get());  // candidates already run in parallel
                sc.dz = z1 - z0;
            } catch (const std::exception& e) {
                sc.error = e.what();
            }
        });
        for (Candidate& c : list) {
            const Candidate::Screen& typ = c.screens[0];
            c.error = typ.error;  // the typical size must run; a failing larger one is only not used
            c.screenCost = std::numeric_limits<double>::infinity();
            if (!c.error.empty()) continue;
            const EffectParam& ep = *c.params.front();
            const Candidate::Screen* prev = nullptr;  // the last size that ran (none: from nominal)
            for (const Candidate::Screen& sc : c.screens) {
                if (!sc.error.empty()) continue;
                // What the training files can see of this effect: its signature
                // at each screened size (detectable, below).
                if (sc.dz.size() > 0)
                    c.signature.emplace_back(magnitudeOf(ep, sc.values.front()), sc.dz.norm() / std::sqrt(double(sc.dz.size())));
                // From the previous run (or nominal) along d to this run: z(t) = a + t·d.
                const Eigen::VectorXd a = prev ? Eigen::VectorXd(z0 + prev->dz) : z0;
                const Eigen::VectorXd d = prev ? Eigen::VectorXd(sc.dz - prev->dz) : sc.dz;
                const LinePrediction lp = predictAlong(a, d, prev != nullptr);
                const double from = prev ? prev->values.front() : ep.off;
                prev = &sc;
                if (lp.cost >= c.screenCost) continue;
                c.screenCost = lp.cost;
                c.screenValues = sc.values;
                // The predicted optimum as a scale of (typical − off): the fit's start.
                c.alpha = (from + lp.t * (sc.values.front() - from) - ep.off) / (ep.typical - ep.off);
            }
            // The smallest size whose signature lifts the gap to noneGap.
            c.detectable = detectableMagnitude(c.signature, detectThr, magnitudeRange(ep).second);
        }
    };
    screenAll(cands);
    std::vector<std::size_t> order(cands.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cands[a].screenCost < cands[b].screenCost; });

    // Held-out nominal gap.
    std::vector<Eigen::VectorXd> holdZ0;
    for (const Prepared& f : holdP) holdZ0.push_back(residuals(f, f.nominal));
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

    // 4b. Nuisance calibration (o.calibrate): a linearised, Bayesian treatment
    // of the parameter tolerance. Every candidate is fitted jointly with the
    // relative changes u of a few nuisance keys (prior u ~ N(0, s²)) and judged
    // against the nuisance-only null on the training and the held-out files.
    const bool cal = o.calibrate;
    std::vector<std::string> nKeys;
    std::vector<Eigen::VectorXd> sigCal;  // per prep file: σ_cal rows
    std::map<std::string, double> rhoOf;  // residual tolerance fraction per channel
    Eigen::MatrixXd Gtr;                  // training d(sim)/du / σ_cal, stacked
    Eigen::VectorXd z0c;                  // training nominal residual [σ_cal]
    std::vector<Eigen::VectorXd> holdZ0c;
    double holdGap0c = 0;
    const double sPrior = o.nuisancePrior > 0 ? o.nuisancePrior : o.toleranceSpread / std::sqrt(3.0);
    struct CalOut {
        Eigen::VectorXd theta, z;  // [α,] u; training residual [σ_cal]
        Eigen::MatrixXd A;         // the Broyden-updated Jacobian
        double chi2 = 0, prior = 0;
        double cost = 0;  // the MAP cost Σρ_Huber(z) + θᵀPθ at theta
        Eigen::MatrixXd cov;
        int evals = 0;
        std::vector<Eigen::VectorXd> holdZ;
        std::string error;
    };
    CalOut nullFit;
    Json calJson;
    std::vector<std::string> calWarnings;
    // The effect's size a (times the typical one, valueAtMagnitude) → its
    // value: linear, or for an inverse parameter (a stiffness whose off is
    // rigid) typical/a, so a is the compliance and a = 0 switches it off.
    auto effectValue = [](const EffectParam* ep, double a) {
        return ep->inverse && a <= 0 ? ep->off : valueAtMagnitude(*ep, a);
    };
    auto effectStdError = [](const EffectParam* ep, double a, double aStd) {  // of the value, from a's
        if (ep->inverse) return a > 0 ? ep->typical / (a * a) * aStd : double(INFINITY);
        return std::abs(ep->typical - ep->off) * aStd;
    };
    auto paramsAt = [&](const Prepared& f, const Candidate* c, const Eigen::VectorXd& th) {
        Parameters q = f.params;
        const int off = c ? 1 : 0;
        for (std::size_t k = 0; k < nKeys.size(); ++k)
            q.set(fmt::format("{}={:.17g}", nKeys[k], f.params.get(nKeys[k]) * (1 + th[Eigen::Index(off + int(k))])));
        if (c)
            for (const EffectParam* ep : c->params) q.set(fmt::format("{}={:.17g}", ep->key, effectValue(ep, th[0])));
        q.validate();
        return q;
    };
    // Replays files [first, first + count) of prep at θ (files on `thr` threads); σ_cal residuals.
    auto replayCal = [&](std::size_t first, std::size_t count, const Candidate* c, const Eigen::VectorXd& th,
                         std::vector<MeasuredData>* recs = nullptr, int thr = 1) {
        std::vector<Eigen::VectorXd> zs(count);
        std::vector<MeasuredData> rs(count, MeasuredData("", {}, {}));
        parallelFor(int(count), thr, [&](int j) {
            const std::size_t k = first + std::size_t(j);
            const Prepared& f = prep[k];
            Replayed r = replayRecord(paramsAt(f, c, th), f);
            zs[std::size_t(j)] = physResiduals(f, r.record).cwiseQuotient(sigCal[k]);
            rs[std::size_t(j)] = std::move(r.record);
        });
        if (recs)
            for (MeasuredData& m : rs) recs->push_back(std::move(m));
        return zs;
    };
    if (cal) {
        nKeys = o.nuisance.empty() ? defaultNuisanceKeys() : o.nuisance;
        for (const std::string& k : nKeys) {
            try {
                if (!(std::abs(p.get(k)) > 0)) throw std::runtime_error("zero nominal value (no relative change)");
                if (k.rfind("effects.", 0) == 0 || k.rfind("solver.", 0) == 0)
                    throw std::runtime_error("not a physical parameter");
            } catch (const std::exception& e) {
                throw InputError("--nuisance", 0, k, e.what());
            }
        }
        const std::size_t K = nKeys.size(), nT = trainP.size();
        const double h = sPrior > 0 ? sPrior : 0.03;
        say(fmt::format("nuisance calibration: {} keys, {} sensitivity replays", K, K * nT));
        std::vector<std::vector<Eigen::VectorXd>> G(nT, std::vector<Eigen::VectorXd>(K));
        parallelFor(int(nT * K), threads, [&](int job) {
            const std::size_t f = std::size_t(job) / K, k = std::size_t(job) % K;
            const Prepared& F = trainP[f];
            try {
                Parameters q = F.params;
                q.set(fmt::format("{}={:.17g}", nKeys[k], F.params.get(nKeys[k]) * (1 + h)));
                q.validate();
                const MeasuredData rec = replayCached(q, F, o.cache.get()).record;
                G[f][k] = (physResiduals(F, F.nominal) - physResiduals(F, rec)) / h;
            } catch (const std::exception&) {
                G[f][k] = Eigen::VectorXd::Zero(Eigen::Index(F.outputs.size() * F.file->data.numSamples()));
            }
        });
        for (std::size_t f = 0; f < nT; ++f)
            for (std::size_t k = 0; k < K; ++k)
                if (G[f][k].squaredNorm() == 0)
                    calWarnings.push_back(fmt::format("{}: no sensitivity to {} (replay failed or no effect)",
                                                      trainP[f].file->path, nKeys[k]));
        // Residual tolerance after calibration: each tolerance draw (one
        // "vehicle" over all files) projected on the nuisance columns (MAP with
        // the prior, σ_tot weights); ρ_c = RMS of what is left / RMS of the draw.
        std::vector<Eigen::VectorXd> sT;
        for (const Prepared& f : trainP) sT.push_back(sigmaRows(f));
        const Eigen::VectorXd sTs = concat(sT);
        auto stackG = [&](const Eigen::VectorXd& sig) {
            Eigen::MatrixXd M(sig.size(), Eigen::Index(K));
            for (std::size_t k = 0; k < K; ++k) {
                std::vector<Eigen::VectorXd> col;
                for (std::size_t f = 0; f < nT; ++f) col.push_back(G[f][k]);
                M.col(Eigen::Index(k)) = concat(col).cwiseQuotient(sig);
            }
            return M;
        };
        const Eigen::MatrixXd GT = stackG(sTs);
        const Eigen::MatrixXd Pn = Eigen::MatrixXd::Identity(Eigen::Index(K), Eigen::Index(K)) / (sPrior * sPrior);
        std::map<std::string, std::pair<double, double>> acc;  // channel: (left², draw²)
        int drawsUsed = 0;
        for (int s = 0; s < o.toleranceSamples; ++s) {
            std::vector<Eigen::VectorXd> d;
            for (std::size_t f = 0; f < nT; ++f)
                if (tolDev[f][std::size_t(s)].size()) d.push_back(tolDev[f][std::size_t(s)]);
            if (d.size() != nT) continue;
            ++drawsUsed;
            const Eigen::VectorXd dz = concat(d).cwiseQuotient(sTs);
            const Eigen::VectorXd u = (GT.transpose() * GT + Pn).ldlt().solve(GT.transpose() * dz);
            const Eigen::VectorXd left = (dz - GT * u).cwiseProduct(sTs);
            Eigen::Index o0 = 0;
            for (std::size_t f = 0; f < nT; ++f) {
                const std::size_t n = trainP[f].file->data.numSamples();
                for (std::size_t c = 0; c < trainP[f].outputs.size(); ++c) {
                    auto& a = acc[trainP[f].outputs[c]];
                    a.first += left.segment(o0 + Eigen::Index(c * n), Eigen::Index(n)).squaredNorm();
                    a.second += d[f].segment(Eigen::Index(c * n), Eigen::Index(n)).squaredNorm();
                }
                o0 += d[f].size();
            }
        }
        Json rhoJson = Json::object();
        for (const auto& [c, a] : acc) {
            rhoOf[c] = a.second > 0 ? std::clamp(std::sqrt(a.first / a.second), 0.05, 1.0) : 1.0;
            rhoJson[c] = rhoOf[c];
        }
        for (const Prepared& f : prep) {
            std::vector<double> rho;
            for (const std::string& c : f.outputs) rho.push_back(rhoOf.count(c) ? rhoOf[c] : 1.0);
            sigCal.push_back(sigmaRows(f, rho));
        }
        std::vector<Eigen::VectorXd> sC(sigCal.begin(), sigCal.begin() + long(nT));
        const Eigen::VectorXd sCs = concat(sC);
        Gtr = stackG(sCs);
        {
            std::vector<Eigen::VectorXd> z;
            for (std::size_t f = 0; f < nT; ++f) z.push_back(physResiduals(trainP[f], trainP[f].nominal).cwiseQuotient(sC[f]));
            z0c = concat(z);
        }
        for (std::size_t h2 = 0; h2 < holdP.size(); ++h2)
            holdZ0c.push_back(physResiduals(holdP[h2], holdP[h2].nominal).cwiseQuotient(sigCal[nT + h2]));
        holdGap0c = holdP.empty() ? rms(z0c) : pooledRms(holdZ0c);

        // Effect columns in σ_cal units (screening: z at typical − z nominal = ∂z/∂α).
        const Eigen::VectorXd ratio = sTs.cwiseQuotient(sCs);
        auto columnsOf = [&](const Candidate* c) {
            const Eigen::Index np = Eigen::Index(K) + (c ? 1 : 0);
            Eigen::MatrixXd A(z0c.size(), np);
            if (c) A.col(0) = c->screens[0].dz.cwiseProduct(ratio);
            A.rightCols(Eigen::Index(K)) = -Gtr;
            return A;
        };
        auto priorOf = [&](const Candidate* c) {
            Eigen::VectorXd d = Eigen::VectorXd::Constant(Eigen::Index(K) + (c ? 1 : 0), 1 / (sPrior * sPrior));
            if (c) d[0] = 1e-9;
            return d;
        };
        // Linearised screening with the nuisance: the MAP cost of each candidate.
        auto linearCost = [&](const Candidate* c) {
            const Eigen::MatrixXd A = columnsOf(c);
            const Eigen::VectorXd P = priorOf(c);
            const Eigen::MatrixXd M = A.transpose() * A + Eigen::MatrixXd(P.asDiagonal());
            const Eigen::VectorXd th = M.ldlt().solve(-A.transpose() * z0c);
            return 0.5 * ((z0c + A * th).squaredNorm() + th.dot(P.cwiseProduct(th)));
        };
        double calLo = INFINITY, calHi = -INFINITY;
        int calScreened = 0;
        for (Candidate& c : cands)
            if (c.error.empty() && c.screens[0].dz.size() == z0c.size()) {
                c.screenCal = linearCost(&c);
                calLo = std::min(calLo, c.screenCal);
                calHi = std::max(calHi, c.screenCal);
                ++calScreened;
            }
        // A linearised joint screen whose costs all agree within 1 % cannot
        // order the candidates (a failed shift the linearisation cannot reach:
        // sync_mu 0.4, 142 σ_cal of nominal training gap, every cost within
        // 0.3 %, the truth fourth and never fitted); the plain screen's order,
        // from replays at each size, is kept then.
        if (calScreened >= 2 && calHi - calLo < 1e-2 * calLo) {
            calWarnings.push_back(fmt::format("calibrated screen flat (costs {:.6g} to {:.6g}): the plain screen's order kept",
                                              calLo, calHi));
            say(calWarnings.back());
        } else {
            std::sort(order.begin(), order.end(),
                      [&](std::size_t a, std::size_t b) { return cands[a].screenCal < cands[b].screenCal; });
        }

        // Joint fit (Levenberg–Marquardt below) on the MAP cost, each trial
        // replayed on the training files, the Jacobian (nuisance columns and
        // the screening's effect column) Broyden-updated after each trial. With
        // a start (the null's point and Jacobian) its effect column is re-measured there.
        // The held-out files replayed at a fit's θ (the vehicle's u is the same in every file).
        auto replayHoldout = [&](CalOut& r, const Candidate* c, int thr) {
            if (holdP.empty()) return;
            try {
                r.holdZ = replayCal(trainP.size(), holdP.size(), c, r.theta, nullptr, thr);
                r.evals += int(holdP.size());
            } catch (const std::exception& e) {
                r.error = e.what();
            }
        };
        // start: the null's fit (its u and Jacobian); aStart (no start): the
        // effect at that size with u = 0, its column the local derivative there.
        auto fitCal = [&](const Candidate* c, const CalOut* start, int iters, int thr, bool holdout = true,
                          double aStart = NAN) {
            CalOut r;
            Eigen::MatrixXd A = columnsOf(c);
            const Eigen::VectorXd P = priorOf(c);
            const Eigen::Index np = A.cols();
            Eigen::VectorXd th = Eigen::VectorXd::Zero(np), z = z0c;
            double alo = -1e9, ahi = 1e9;
            if (c)
                for (const EffectParam* ep : c->params) {
                    const auto [a1, a2] = magnitudeRange(*ep);
                    alo = std::max(alo, a1);
                    ahi = std::min(ahi, a2);
                }
            // Huber (c = 3, as the uncalibrated fit) by reweighting: the event
            // samples (clutch lock, synchro), the least linear, weigh less.
            auto huber2 = [](const Eigen::VectorXd& v) {
                double s = 0;
                for (Eigen::Index i = 0; i < v.size(); ++i) {
                    const double a = std::abs(v[i]);
                    s += a <= 3 ? a * a : 6 * a - 9;
                }
                return s;
            };
            if (start && start->theta.size() == Eigen::Index(nKeys.size())) {
                th.tail(Eigen::Index(nKeys.size())) = start->theta;
                z = start->z;
                A.rightCols(Eigen::Index(nKeys.size())) = start->A;
                if (c) {
                    // The effect's column re-measured at the null's point (the chord
                    // to the typical size; a chord to the screening's size was tried:
                    // it lost hysteresis 0.2 A and did not find the tyre 1e4).
                    Eigen::VectorXd t1 = th;
                    t1[0] = 1;
                    try {
                        A.col(0) = concat(replayCal(0, trainP.size(), c, t1, nullptr, thr)) - z;
                        r.evals += int(trainP.size());
                    } catch (const std::exception&) {
                        // keep the screening's column
                    }
                }
            }
            if (!start && c && std::isfinite(aStart) && std::clamp(aStart, alo, ahi) == 0)
                r.error = "effect-first start at off (the nominal start)";  // not run, never kept
            else if (!start && c && std::isfinite(aStart)) {
                th[0] = std::clamp(aStart, alo, ahi);
                try {
                    z = concat(replayCal(0, trainP.size(), c, th, nullptr, thr));
                    // The effect's local derivative there (one-sided, inwards).
                    Eigen::VectorXd t2 = th;
                    const double d = 0.05 * std::abs(th[0]);
                    t2[0] += th[0] + d <= ahi ? d : -d;
                    A.col(0) = (concat(replayCal(0, trainP.size(), c, t2, nullptr, thr)) - z) / (t2[0] - th[0]);
                    r.evals += 2 * int(trainP.size());
                } catch (const std::exception& e) {
                    r.error = e.what();
                    th[0] = 0;
                    z = z0c;
                }
            }
            // Levenberg–Marquardt (Nielsen's damping, Marquardt's diagonal
            // scaling): a rejected trial raises the damping and is retried from
            // the same point, so a step the linearisation oversells (the clutch
            // lock moving) shortens instead of ending the fit. Every trial is a
            // replay of the training files and updates the Jacobian (Broyden).
            const double umax = std::sqrt(3.0) * sPrior;  // the prior's support (uniform ±√3·s = ±5 %)
            Eigen::VectorXd lo = Eigen::VectorXd::Constant(np, -umax), hi = Eigen::VectorXd::Constant(np, umax);
            if (c) {
                lo[0] = alo;
                hi[0] = ahi;
            }
            double cost = huber2(z) + th.dot(P.cwiseProduct(th));
            // One phase: at most n trials within [bl, bh], numbered from first;
            // it returns when converged, at a bound or when a replay fails (r.error).
            auto trials = [&](int first, int n, const Eigen::VectorXd& bl, const Eigen::VectorXd& bh) {
                double lambda = 1e-3, nu = 2;  // relative to diag(H) (Marquardt): dimensionless
                for (int it = first; it < first + n; ++it) {
                    const Eigen::VectorXd w = z.cwiseAbs().unaryExpr([](double a) { return a <= 3 ? 1.0 : 3 / a; });
                    const Eigen::MatrixXd WA = w.asDiagonal() * A;
                    const Eigen::MatrixXd H = A.transpose() * WA + Eigen::MatrixXd(P.asDiagonal());
                    const Eigen::VectorXd g = WA.transpose() * z + P.cwiseProduct(th);
                    const Eigen::VectorXd tn = dampedBoundedStep(H, g, lambda, th, bl, bh);
                    const Eigen::VectorXd dt = tn - th;
                    if (dt.norm() < 1e-6 * std::max(1.0, th.norm())) return;  // at a bound or converged
                    // Reduction the (reweighted) quadratic model predicts for the clamped step.
                    const double predicted = -2 * g.dot(dt) - dt.dot(H * dt);
                    Eigen::VectorXd zn;
                    try {
                        zn = concat(replayCal(0, trainP.size(), c, tn, nullptr, thr));
                    } catch (const std::exception& e) {
                        r.error = e.what();
                        return;
                    }
                    r.evals += int(trainP.size());
                    A += ((zn - z) - A * dt) * dt.transpose() / dt.squaredNorm();
                    const double cn = huber2(zn) + tn.dot(P.cwiseProduct(tn));
                    const double gain = predicted > 0 ? (cost - cn) / predicted : NAN;  // NaN: the model predicted no gain
                    {
                        std::string t;
                        for (Eigen::Index k = 0; k < tn.size(); ++k) t += fmt::format(" {:.4g}", tn[k]);
                        say(fmt::format("  {} trial {}: cost {:.6g} -> {:.6g} (gain {:.2f}, damping {:.3g}) at [{}]",
                                        c ? c->effect->name : "null", it + 1, cost, cn, gain, lambda, t));
                    }
                    if (cn < cost) {
                        const double rel = (cost - cn) / cost;
                        cost = cn;
                        th = tn;
                        z = zn;
                        if (std::isfinite(gain))
                            lambda *= std::max(1.0 / 3.0, 1 - std::pow(2 * std::min(gain, 1.0) - 1, 3));
                        nu = 2;
                        if (rel < 1e-4) return;
                    } else {
                        lambda *= nu;
                        nu *= 2;
                    }
                }
            };
            // From aStart the effect is first fitted alone (u held at 0, as the
            // uncalibrated fit), then jointly: a resonance-matching effect far
            // from its size is found along its own axis, not with 12 keys moving.
            const bool alone = !start && c && th[0] != 0;
            if (r.error.empty() && alone) {
                Eigen::VectorXd loAlone = lo, hiAlone = hi;
                loAlone.tail(np - 1).setZero();
                hiAlone.tail(np - 1).setZero();
                trials(0, iters, loAlone, hiAlone);
            }
            if (r.error.empty()) trials(alone ? iters : 0, iters, lo, hi);
            r.theta = th;
            r.z = z;
            r.cost = cost;
            r.A = A.rightCols(Eigen::Index(nKeys.size()));
            r.chi2 = z.squaredNorm();
            r.prior = th.dot(P.cwiseProduct(th));
            const double s2 = std::max(1.0, r.chi2 / double(std::max<Eigen::Index>(1, z.size() - np)));
            r.cov = s2 * (A.transpose() * A + Eigen::MatrixXd(P.asDiagonal())).inverse();
            if (holdout) replayHoldout(r, c, thr);
            return r;
        };
        const int nRef = std::min<int>(o.refine, int(cands.size()));
        std::vector<const Candidate*> jobs{nullptr};
        for (int r = 0; r < nRef; ++r)
            if (cands[order[std::size_t(r)]].error.empty() && std::isfinite(cands[order[std::size_t(r)]].screenCal))
                jobs.push_back(&cands[order[std::size_t(r)]]);
        say("calibrated fit: nuisance-only null");
        std::vector<CalOut> outs(jobs.size());
        outs[0] = fitCal(nullptr, nullptr, o.calibrationIterations, threads, !o.calibrationRefresh);
        if (o.calibrationRefresh && outs[0].error.empty() && outs[0].theta.size() == Eigen::Index(nKeys.size())) {
            // The nuisance sensitivities re-measured at the null's point (the
            // nominal point's are a chord away once the keys moved by their
            // tolerance), then the null fitted on from there.
            say(fmt::format("calibrated fit: sensitivities refreshed at the null's point ({} replays)", nKeys.size() * trainP.size()));
            std::vector<std::vector<Eigen::VectorXd>> zk(K, std::vector<Eigen::VectorXd>(nT));
            std::vector<Eigen::VectorXd> z0f(nT);  // the null's training residual per file
            for (std::size_t f = 0, o0 = 0; f < nT; ++f) {
                const std::size_t nf = trainP[f].outputs.size() * trainP[f].file->data.numSamples();
                z0f[f] = outs[0].z.segment(Eigen::Index(o0), Eigen::Index(nf));
                o0 += nf;
            }
            auto stepOf = [&](std::size_t k) { return outs[0].theta[Eigen::Index(k)] > 0 ? -h : h; };  // within the support
            parallelFor(int(nT * K), threads, [&](int job) {
                const std::size_t f = std::size_t(job) / K, k = std::size_t(job) % K;
                Eigen::VectorXd th = outs[0].theta;
                th[Eigen::Index(k)] += stepOf(k);
                try {
                    zk[k][f] = replayCal(f, 1, nullptr, th)[0];
                } catch (const std::exception&) {
                }
            });
            CalOut start = outs[0];
            for (std::size_t k = 0; k < K; ++k) {
                std::vector<Eigen::VectorXd> col;
                bool ok = true;
                for (std::size_t f = 0; f < nT; ++f) {
                    if (zk[k][f].size() != z0f[f].size()) ok = false;
                    else col.push_back((zk[k][f] - z0f[f]) / stepOf(k));
                }
                if (ok) start.A.col(Eigen::Index(k)) = concat(col);
            }
            start.evals += int(nT * K);
            CalOut more = fitCal(nullptr, &start, o.calibrationIterations, threads);
            more.evals += start.evals;
            outs[0] = std::move(more);
        }
        if (outs[0].holdZ.size() != holdP.size() && outs[0].error.empty()) replayHoldout(outs[0], nullptr, threads);
        // Three starts per candidate, the lowest MAP cost kept: the null's
        // point (nested: never worse than the null); the nominal one, whose
        // first step is the linearised joint fit (from the null's point the
        // keys that took up the effect's signature, at their bounds, may not
        // come back); and the uncalibrated fit's start with u = 0, for an
        // effect the chord from off predicts badly (a tyre's resonance moves:
        // rigid → 2e4 points to a negative compliance, and from the other two
        // starts the 1e4 N·m/rad tyre fitted rigid).
        constexpr int kStarts = 3;
        say(fmt::format("calibrated fits: {} candidates, each from the null's point, the nominal one and the "
                        "uncalibrated fit's start", jobs.size() - 1));
        std::vector<CalOut> tries(kStarts * (jobs.size() - 1));
        parallelFor(int(tries.size()), threads, [&](int j) {
            const Candidate* c = jobs[std::size_t(j) / kStarts + 1];
            const int s = j % kStarts;
            tries[std::size_t(j)] = fitCal(c, s == 0 ? &outs[0] : nullptr, std::max(1, o.calibrationIterations - 1), 1,
                                           false, s == 2 ? magnitudeOf(*c->params.front(), fitStartValue(*c->params.front(), c->alpha, o.screenSizes.back())) : NAN);
        });
        parallelFor(int(jobs.size()) - 1, threads, [&](int j) {
            CalOut* best = nullptr;
            int evals = 0;
            for (int s = 0; s < kStarts; ++s) {
                CalOut& t = tries[kStarts * std::size_t(j) + std::size_t(s)];
                evals += t.evals;
                if (t.error.empty() && (!best || t.cost < best->cost)) best = &t;
            }
            CalOut& r = best ? *best : tries[kStarts * std::size_t(j)];
            r.evals = evals;
            if (r.error.empty()) replayHoldout(r, jobs[std::size_t(j) + 1], 1);
            outs[std::size_t(j) + 1] = std::move(r);
        });
        nullFit = outs[0];
        const double n = double(z0c.size());
        const double s2 = std::max(1.0, nullFit.chi2 / n);
        double holdNull2 = 0, nHoldRows = 0;
        for (const auto& v : nullFit.holdZ) {
            holdNull2 += v.squaredNorm();
            nHoldRows += double(v.size());
        }
        const double holdGapNull = holdP.empty() ? rms(nullFit.z) : (nHoldRows ? std::sqrt(holdNull2 / nHoldRows) : 0.0);
        const double s2h = nHoldRows ? std::max(1.0, holdNull2 / nHoldRows) : 1.0;
        for (std::size_t j = 1; j < jobs.size(); ++j) {
            Candidate& c = *const_cast<Candidate*>(jobs[j]);
            const CalOut& r = outs[j];
            if (!r.error.empty() && r.holdZ.size() != holdP.size()) {
                c.error = r.error;
                continue;
            }
            c.fitted = c.calFitted = true;
            c.alphaCal = r.theta[0];
            c.alphaStd = std::sqrt(std::max(0.0, r.cov(0, 0)));
            c.uCal = r.theta.tail(Eigen::Index(nKeys.size()));
            c.chi2Cal = r.chi2;
            c.priorCal = r.prior;
            c.fit.value.clear();
            c.fit.stdError.clear();
            for (const EffectParam* ep : c.params) {
                c.fit.value.push_back(effectValue(ep, c.alphaCal));
                c.fit.stdError.push_back(effectStdError(ep, c.alphaCal, c.alphaStd));
            }
            c.fit.evaluations = r.evals;
            c.fit.warnings = calWarnings;
            if (!r.error.empty()) c.fit.warnings.push_back(r.error);
            c.trainN = long(n);
            c.trainCostNominal = 0.5 * (nullFit.chi2 + nullFit.prior);  // the nuisance-only null
            c.trainCost = 0.5 * (r.chi2 + r.prior);
            c.bicPass = 2 * (c.trainCostNominal - c.trainCost) / s2 > double(1) * std::log(n);
            c.trainGapBefore = rms(nullFit.z);
            c.trainGapAfter = rms(r.z);
            c.trainZ = r.z;
            c.holdNominalCal = holdGap0c;
            c.holdBefore = holdGapNull;
            if (!holdP.empty()) {
                c.holdZ = r.holdZ;
                c.holdAfter = pooledRms(r.holdZ);
                double after2 = 0;
                for (const auto& v : r.holdZ) after2 += v.squaredNorm();
                c.holdPass = (holdNull2 - after2) / s2h > std::log(std::max(2.0, nHoldRows));
            } else {
                c.holdAfter = rms(r.z);
                c.holdPass = c.bicPass;
            }
            c.shrink = c.holdBefore > 0 ? 1 - c.holdAfter / c.holdBefore : 0;
            c.excessShrink = excessShrinkOf(c.holdBefore, c.holdAfter);
            c.shrinkVsNominal = holdGap0c > 0 ? 1 - c.holdAfter / holdGap0c : 0;
        }
        Json nullU = Json::object();
        for (std::size_t k = 0; k < nKeys.size(); ++k)
            nullU[nKeys[k]] = {{"relative_change", nullFit.theta[Eigen::Index(k)]},
                               {"std_error", std::sqrt(std::max(0.0, nullFit.cov(Eigen::Index(k), Eigen::Index(k))))}};
        calJson = {{"nuisance_keys", nKeys},
                   {"prior_sd", sPrior},
                   {"residual_tolerance_fraction", rhoJson},
                   {"tolerance_draws_used", drawsUsed},
                   {"iterations", o.calibrationIterations},
                   {"training_gap_nominal", rms(z0c)},
                   {"training_gap_nuisance_only", rms(nullFit.z)},
                   {"holdout_gap_nominal", holdGap0c},
                   {"holdout_gap_nuisance_only", holdGapNull},
                   {"null_fit", nullU},
                   {"null_evaluations", nullFit.evals},
                   {"warnings", calWarnings},
                   {"gap_unit", "RMS of (measured - model) / sqrt(sigma_sensor^2 + (rho * sigma_tolerance)^2)"}};
        if (!nullFit.error.empty()) calJson["null_error"] = nullFit.error;
    }

    const int nRefine = cal ? 0 : std::min<int>(o.refine, int(cands.size()));
    // The fits are independent: run them side by side, each replaying its
    // files on the threads left (three fits of three files on two cores keep
    // both busy, where one fit at a time leaves a core idle for its third file).
    const int cores = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
    const int fitThreads = cores > 1 ? nRefine : 1;
    const int replayThreads = std::max(1, cores / std::max(1, nRefine));
    if (nRefine > 0) say(fmt::format("fitting the best {} candidates", nRefine));
    parallelFor(nRefine, fitThreads, [&](int r) {
        Candidate& c = cands[order[std::size_t(r)]];
        if (!c.error.empty()) return;
        say(fmt::format("fitting {} ({}/{})", c.effect->name, r + 1, nRefine));
        std::vector<FitParameter> fp;
        for (const EffectParam* ep : c.params)
            fp.push_back({ep->key, fitStartValue(*ep, c.alpha, o.screenSizes.back()), ep->min, ep->max, std::abs(ep->typical - ep->off)});
        FitOptions fo;
        fo.loss = FitOptions::Loss::Huber;
        fo.lossScale = 3;
        fo.maxEvaluations = o.maxEvaluations;
        fo.threads = replayThreads;
        fo.relativeStep = 1e-2;
        fo.tolerance = o.fitTolerance;
        try {
            c.fit = fitLeastSquares(fp, [&](const std::vector<double>& x) { return stacked(trainP, &c, x, replayThreads); }, fo);
            c.fitted = true;
            c.trainN = long(c.fit.residuals.size());
            c.trainCostNominal = 0.5 * z0.squaredNorm();
            c.trainCost = 0.5 * c.fit.residuals.squaredNorm();
            c.bicPass = bicPasses(z0.squaredNorm(), c.fit.residuals.squaredNorm(), c.params.size(), double(c.trainN));
            c.trainGapBefore = rms(z0);
            c.trainGapAfter = rms(c.fit.residuals);
            c.trainZ = c.fit.residuals;
            if (!holdP.empty()) {
                std::vector<Eigen::VectorXd> each;
                stacked(holdP, &c, c.fit.value, replayThreads, &each);
                c.holdZ = each;
                c.holdBefore = holdGap0;
                c.holdAfter = pooledRms(each);
            } else {
                c.holdBefore = rms(z0);
                c.holdAfter = rms(c.fit.residuals);
            }
            c.shrink = c.holdBefore > 0 ? 1 - c.holdAfter / c.holdBefore : 0;
            c.excessShrink = excessShrinkOf(c.holdBefore, c.holdAfter);
        } catch (const std::exception& e) {
            c.error = e.what();
        }
    });

    // The left-out-cell test of a hypothesis (leaveOneCellOut): its training
    // rows and its held-out rows (none held out: the training's) against
    // `before` (nominal; calibrated fits: the nuisance-only null). Rows that do
    // not match (a failed replay) leave the test unchecked (NaN).
    auto leftOutOf = [&](const Eigen::VectorXd& trainBefore, const Eigen::VectorXd& trainAfter,
                         const std::vector<Eigen::VectorXd>& holdBefore, const std::vector<Eigen::VectorXd>& holdAfter) {
        LeftOut l;
        const Eigen::VectorXd hb = concat(holdBefore), ha = concat(holdAfter);
        if (trainBefore.size() != trainAfter.size() || std::size_t(trainAfter.size()) != trainCellOf.size() ||
            hb.size() != ha.size() || std::size_t(ha.size()) != holdCellOf.size())
            return l;
        l.train = leaveOneCellOut(trainBefore, trainAfter, trainCellOf);
        l.hold = holdP.empty() ? l.train : leaveOneCellOut(hb, ha, holdCellOf);
        l.checked = true;
        return l;
    };
    auto addLeftOut = [](NamingEvidence& e, const LeftOut& l) {
        if (!l.checked) return;
        e.trainingRestBefore = l.train.gapBefore;
        e.trainingRestAfter = l.train.gapAfter;
        e.holdoutRestBefore = l.hold.gapBefore;
        e.holdoutRestAfter = l.hold.gapAfter;
    };
    auto leftOutJson = [&](const LeftOut& l) {
        if (!l.checked) return Json(nullptr);
        auto one = [&](const LeftOutCell& c) {
            Json j = {{"share", c.reduction},
                      {"gap_before", c.gapBefore},
                      {"gap_after", c.gapAfter},
                      {"excess_shrink", excessShrinkOf(c.gapBefore, c.gapAfter)}};
            if (c.cell >= 0) {
                const CellName& n = cellNames[std::size_t(c.cell)];
                j["file"] = n.file;
                j["signal"] = n.signal;
                j["phase"] = n.phase;
            }
            return j;
        };
        return Json{{"training", one(l.train)}, {"holdout", one(l.hold)}};
    };
    for (Candidate& c : cands)
        if (c.fitted)
            c.leftOut = cal ? leftOutOf(nullFit.z, c.trainZ, nullFit.holdZ, c.holdZ) : leftOutOf(z0, c.trainZ, holdZ0, c.holdZ);

    // The tolerance null of each fit's held-out gain (toleranceNullGain): the
    // draws' deviations in σ_tot units, stacked like the rows (a draw that
    // failed on any file is left out). Calibrated fits are judged against the
    // nuisance-only null already.
    if (!cal) {
        std::vector<Eigen::VectorXd> sigma;  // σ_tot per row of each file, once
        for (const Prepared& f : prep) sigma.push_back(sigmaRows(f));
        auto drawsOf = [&](std::size_t first, std::size_t count) {
            std::vector<Eigen::VectorXd> d(std::size_t(std::max(0, o.toleranceSamples)));
            for (std::size_t s = 0; s < d.size(); ++s) {
                std::vector<Eigen::VectorXd> parts;
                for (std::size_t f = first; f < first + count; ++f)
                    if (tolDev[f][s].size()) parts.push_back(tolDev[f][s].cwiseQuotient(sigma[f]));
                if (parts.size() == count) d[s] = concat(parts);
            }
            return d;
        };
        const std::vector<Eigen::VectorXd> trainDraws = drawsOf(0, trainP.size());
        const std::vector<Eigen::VectorXd> holdDraws = holdP.empty() ? std::vector<Eigen::VectorXd>{}
                                                                       : drawsOf(trainP.size(), holdP.size());
        const Eigen::VectorXd hz0 = concat(holdZ0);
        for (Candidate& c : cands) {
            c.tolShrink = c.shrink;  // no draws to judge it by (a failed replay): the plain shrink
            if (!c.fitted || c.trainZ.size() != z0.size()) continue;
            const Eigen::VectorXd hz = concat(c.holdZ);
            if (hz.size() != hz0.size()) continue;
            c.tolNull = toleranceNullGain(c.trainZ - z0, holdP.empty() ? Eigen::VectorXd() : Eigen::VectorXd(hz - hz0),
                                          trainDraws, holdDraws);
            const double rows = double(holdP.empty() ? z0.size() : hz0.size());
            c.tolShrink = c.holdBefore > 0 && rows > 0
                              ? 1 - std::sqrt(c.holdAfter * c.holdAfter +
                                              std::max(0.0, c.tolNull.mean + o.toleranceNullSds * c.tolNull.sd) / rows) /
                                        c.holdBefore
                              : 0.0;
        }
    }
    // The shrink that orders the fitted candidates (DiagnosisOptions::rankBy).
    const bool byTolerance = !cal && o.rankBy == DiagnosisOptions::RankBy::ToleranceCorrected;
    auto rankShrink = [&](const Candidate& c) { return byTolerance ? c.tolShrink : c.shrink; };

    // Hypotheses evaluated as given (o.evaluate): every file replayed with the spec.
    Json evaluated = Json::array();
    if (!o.evaluate.empty()) {
        say(fmt::format("evaluating {} given hypotheses", o.evaluate.size()));
        const std::size_t nF = prep.size();
        std::vector<Eigen::VectorXd> ez(o.evaluate.size() * nF);
        std::vector<std::string> eerr(o.evaluate.size());
        parallelFor(int(ez.size()), threads, [&](int job) {
            const std::size_t h = std::size_t(job) / nF, k = std::size_t(job) % nF;
            try {
                Parameters q = prep[k].params;
                applyEffectSpec(q, o.evaluate[h], "--evaluate");
                q.validate();
                ez[std::size_t(job)] = residuals(prep[k], replayRecord(q, prep[k]).record);
            } catch (const std::exception& e) {
                eerr[h] = prep[k].file->path + ": " + e.what();
            }
        });
        for (std::size_t h = 0; h < o.evaluate.size(); ++h) {
            Json j = {{"spec", o.evaluate[h]}};
            if (!eerr[h].empty()) {
                j["error"] = eerr[h];
            } else {
                const std::vector<Eigen::VectorXd> tz(ez.begin() + long(h * nF), ez.begin() + long(h * nF + trainP.size()));
                const std::vector<Eigen::VectorXd> hz(ez.begin() + long(h * nF + trainP.size()), ez.begin() + long((h + 1) * nF));
                const double after = holdP.empty() ? pooledRms(tz) : pooledRms(hz);
                j["training_gap_before"] = rms(z0);
                j["training_gap"] = pooledRms(tz);
                j["holdout_gap_before"] = holdGap0;
                j["holdout_gap_after"] = after;
                j["shrink"] = holdGap0 > 0 ? 1 - after / holdGap0 : 0.0;
                j["excess_shrink"] = excessShrinkOf(holdGap0, after);
                // The verdict's own tests, as if this hypothesis had been fitted:
                // the harness calls a case observable when its truth passes them.
                Parameters q = p;
                const EffectInfo& info = applyEffectSpec(q, o.evaluate[h], "--evaluate");
                NamingEvidence e;
                e.trainingGapBefore = rms(z0);
                e.trainingGapAfter = pooledRms(tz);
                e.holdoutGapBefore = holdGap0;
                e.holdoutGapAfter = after;
                double chi2 = 0;
                for (const auto& v : tz) chi2 += v.squaredNorm();
                const std::vector<const EffectParam*> ps = primaryParams(info);
                e.bicPass = bicPasses(z0.squaredNorm(), chi2, ps.size(), double(z0.size()));
                std::vector<double> values;
                for (const EffectParam* ep : ps) values.push_back(q.get(ep->key));
                e.beyondTolerance = beyondToleranceBand(ps, values);
                const LeftOut lo = leftOutOf(z0, concat(tz), holdZ0, hz);
                addLeftOut(e, lo);
                j["training_excess_shrink"] = excessShrinkOf(e.trainingGapBefore, e.trainingGapAfter);
                j["left_out_cell"] = leftOutJson(lo);
                j["bic_pass"] = e.bicPass;
                j["passes_verdict_tests"] = passesVerdictTests(e, o);
            }
            evaluated.push_back(j);
        }
    }

    // Ranking: fitted candidates by held-out shrink (rankShrink), then the screened rest.
    std::vector<std::size_t> ranked(order.begin(), order.end());
    std::stable_sort(ranked.begin(), ranked.end(), [&](std::size_t a, std::size_t b) {
        if (cands[a].fitted != cands[b].fitted) return cands[a].fitted;
        return cands[a].fitted ? rankShrink(cands[a]) > rankShrink(cands[b]) : false;
    });
    // A fitted candidate's parameters: {name: {value, std_error, unit, key}}.
    auto fittedParams = [](const Candidate& c) {
        Json p = Json::object();
        for (std::size_t k = 0; k < c.params.size(); ++k)
            p[c.params[k]->name] = {{"value", c.fit.value[k]}, {"std_error", c.fit.stdError[k]},
                                    {"unit", c.params[k]->unit}, {"key", c.params[k]->key}};
        return p;
    };
    Json ranking = Json::array();
    for (std::size_t idx : ranked) {
        const Candidate& c = cands[idx];
        Json j = {{"effect", c.effect->name}, {"subsystem", c.effect->subsystem},
                  {"screen_cost", std::isfinite(c.screenCost) ? Json(c.screenCost) : Json(nullptr)},
                  {"fitted", c.fitted}};
        if (!c.screenValues.empty()) j["screen_value"] = c.screenValues.front();  // the screened size kept
        if (!c.signature.empty()) {
            Json sig = Json::array();
            for (const auto& [m, s] : c.signature) sig.push_back({{"magnitude", m}, {"rms", s}});
            Json det = {{"signature", sig}, {"threshold", detectThr},
                        {"magnitude", std::isfinite(c.detectable) ? Json(c.detectable) : Json(nullptr)}};
            if (std::isfinite(c.detectable)) {
                Json v = Json::object();
                for (const EffectParam* ep : c.params) v[ep->name] = valueAtMagnitude(*ep, c.detectable);
                det["values"] = v;
            }
            j["detectability"] = det;
        }
        if (!c.error.empty()) j["error"] = c.error;
        if (c.fitted) {
            j["params"] = fittedParams(c);
            j["holdout_gap_before"] = c.holdBefore;
            j["holdout_gap_after"] = c.holdAfter;
            j["shrink"] = c.shrink;
            j["excess_shrink"] = c.excessShrink;
            j["bic_pass"] = c.bicPass;
            j["training_gain"] = c.trainCostNominal > 0 ? 1 - c.trainCost / c.trainCostNominal : 0.0;
            j["training_gap_before"] = c.trainGapBefore;
            j["training_gap_after"] = c.trainGapAfter;
            j["training_excess_shrink"] = excessShrinkOf(c.trainGapBefore, c.trainGapAfter);
            j["left_out_cell"] = leftOutJson(c.leftOut);
            if (c.tolNull.draws > 0)
                j["tolerance_null"] = {{"gain_mean", c.tolNull.mean},
                                       {"gain_sd", c.tolNull.sd},
                                       {"draws", c.tolNull.draws},
                                       {"shrink", c.tolShrink}};
            j["evaluations"] = c.fit.evaluations;
            j["warnings"] = c.fit.warnings;
        }
        if (std::isfinite(c.screenCal)) j["screen_cost_calibrated"] = c.screenCal;
        if (c.calFitted) {
            Json u = Json::object();
            for (std::size_t k = 0; k < nKeys.size(); ++k) u[nKeys[k]] = c.uCal[Eigen::Index(k)];
            j["calibrated"] = {{"scale", c.alphaCal},
                               {"scale_std_error", c.alphaStd},
                               {"nuisance", u},
                               {"training_chi2", c.chi2Cal},
                               {"training_prior", c.priorCal},
                               {"holdout_gap_nominal", c.holdNominalCal},
                               {"holdout_gap_nuisance_only", c.holdBefore},
                               {"shrink_vs_nominal", c.shrinkVsNominal},
                               {"holdout_pass", c.holdPass}};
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
    // An effect is named only when it passes passesVerdictTests (Diagnosis.h):
    // a held-out gap that noise and tolerance do not explain, training evidence
    // (BIC, and half the training gap beyond the floor removed), a held-out
    // excess shrink of at least `minShrink` and a size beyond the tolerance
    // band. (Naming an effect on training evidence alone was tried: on a null
    // case with ±5 % draws the synchroniser scale then "explains" 48 % of the
    // training cost — the perturbed synchro time — and is a false alarm.)
    // Calibrated: the gaps are the nuisance-only null's, and the candidate
    // must also improve the held-out gap over that null beyond noise (holdPass).
    auto evidenceOf = [&](const Candidate& c) {
        NamingEvidence e;
        e.trainingGapBefore = c.trainGapBefore;
        e.trainingGapAfter = c.trainGapAfter;
        e.holdoutGapBefore = c.holdBefore;
        e.holdoutGapAfter = c.holdAfter;
        e.bicPass = c.bicPass;
        e.holdoutPass = !cal || c.holdPass;
        e.beyondTolerance = beyondToleranceBand(c.params, c.fit.value);
        e.judgedAgainstNull = cal;
        addLeftOut(e, c.leftOut);
        return e;
    };
    const NamingEvidence bestEvidence = best ? evidenceOf(*best) : NamingEvidence{};
    const bool bestPasses = best && passesVerdictTests(bestEvidence, o);
    const LeftOut bestLeftOut = best ? best->leftOut : LeftOut{};
    // Whether the best candidate fails on its left-out cell alone: it passes
    // every test until one set's strongest cell is left out.
    bool failsOnOneCell = false;
    if (best && !bestPasses) {
        NamingEvidence whole = bestEvidence;
        whole.trainingRestBefore = whole.trainingRestAfter = whole.holdoutRestBefore = whole.holdoutRestAfter = NAN;
        failsOnOneCell = passesVerdictTests(whole, o);
    }
    auto cellText = [&](const LeftOutCell& c) {
        if (c.cell < 0) return std::string("-");
        const CellName& n = cellNames[std::size_t(c.cell)];
        return fmt::format("{} {} in {}", n.file, n.signal, n.phase);
    };
    if (bestPasses) {
        verdictName = best->effect->name;
        const Json params = fittedParams(*best);
        // The fitted candidates in ranking order: `best` is the first.
        std::vector<const Candidate*> fittedC;
        std::vector<VerdictStanding> standing;
        for (std::size_t idx : ranked)
            if (cands[idx].fitted) {
                fittedC.push_back(&cands[idx]);
                standing.push_back({rankShrink(cands[idx]), passesVerdictTests(evidenceOf(cands[idx]), o)});
            }
        // Confidence: the margin over the runner-up's shrink.
        const double second = fittedC.size() > 1 ? std::max(0.0, rankShrink(*fittedC[1])) : 0.0;
        // Candidates these files cannot tell from the named one (calibrated,
        // entrained air and valve dead time on one vehicle: held-out shrink
        // 0.363 vs 0.366): named so the engineer tests them apart.
        Json ambiguous = Json::array();
        for (std::size_t k : notToldApart(standing, 0, o.confidenceMargin)) {
            const Candidate& c = *fittedC[k];
            ambiguous.push_back({{"effect", c.effect->name},
                                 {"params", fittedParams(c)},
                                 {"holdout_shrink", c.shrink},
                                 {"holdout_excess_shrink", c.excessShrink}});
        }
        // Excluded effects that could stand in for the named one: excluding the
        // cause must not make its stand-in the confident answer (on the blind
        // harness, entrained air excluded on a ±2 % vehicle had a valve dead
        // time named with high confidence). Each excluded effect is screened
        // on the training files (only now: a diagnosis that names nothing or
        // excludes nothing pays no replay for it) and is a stand-in when its
        // screen predicts at least (1 − confidenceMargin) of the named
        // effect's own screened training gain.
        Json standIns = Json::array();
        const double cost0 = 0.5 * z0.squaredNorm();
        const double bestGain = cost0 > 0 ? 1 - best->screenCost / cost0 : 0.0;
        if (!o.exclude.empty() && bestGain > 0) {  // no screened gain: nothing can stand in
            std::vector<Candidate> shadows;
            for (const std::string& name : o.exclude) shadows.push_back(candidateOf(findEffect(name, "--exclude")));
            say(fmt::format("screening the {} excluded effect(s) as stand-ins for {}", shadows.size(), verdictName));
            screenAll(shadows);
            for (const Candidate& sh : shadows) {
                if (!sh.error.empty()) continue;
                const double g = 1 - sh.screenCost / cost0;
                if (g >= (1 - o.confidenceMargin) * bestGain)
                    standIns.push_back({{"effect", sh.effect->name}, {"screen_gain", g}, {"named_screen_gain", bestGain}});
            }
        }
        const double gain = 1 - best->trainCost / best->trainCostNominal;
        const std::vector<std::string> atEdge = paramsAtRangeEdge(best->params, best->fit.value);
        verdict = {{"effect", verdictName},
                   {"params", params},
                   {"holdout_shrink", best->shrink},
                   {"holdout_excess_shrink", best->excessShrink},
                   {"training_gain", gain},
                   {"training_excess_shrink", excessShrinkOf(best->trainGapBefore, best->trainGapAfter)},
                   {"confidence",
                    rankShrink(*best) - second >= o.confidenceMargin && atEdge.empty() && standIns.empty() ? "high" : "low"},
                   {"runner_up_shrink", second},
                   {"ambiguous_with", ambiguous},
                   {"excluded_stand_ins", standIns},
                   {"at_range_edge", atEdge},
                   {"left_out_cell", leftOutJson(bestLeftOut)}};
        if (cal) {
            verdict["holdout_shrink_vs_nominal"] = best->shrinkVsNominal;
            verdict["holdout_gap_nuisance_only"] = best->holdBefore;
            verdict["holdout_gap_after"] = best->holdAfter;
            verdict["scale"] = best->alphaCal;
            verdict["scale_std_error"] = best->alphaStd;
        }
    } else {
        // "none" only if neither the training nor the held-out files show a
        // gap beyond noise and tolerance; else no allowed candidate removes it.
        // Calibrated: the gaps left by the nuisance-only null decide.
        const double trainGap = cal ? rms(nullFit.z) : rms(z0);
        const double holdGapV = cal ? (holdP.empty() ? trainGap : pooledRms(nullFit.holdZ)) : holdGap0;
        verdictName = std::max(holdGapV, trainGap) <= o.noneGap ? "none" : "unexplained";
        std::string oneCell;
        if (failsOnOneCell) {
            const bool holdFails = excessShrinkOf(bestLeftOut.hold.gapBefore, bestLeftOut.hold.gapAfter) < o.minShrink;
            const LeftOutCell& c = holdFails ? bestLeftOut.hold : bestLeftOut.train;
            oneCell = fmt::format("; {} passes every test but rests on one cell: without {} ({:.0f} % of its {} "
                                  "reduction) the {} gap {:.3g} → {:.3g} shrinks by {:.0f} % of its excess",
                                  best->effect->name, cellText(c), 100 * c.reduction, holdFails ? "held-out" : "training",
                                  holdFails ? "held-out" : "training", c.gapBefore, c.gapAfter,
                                  100 * excessShrinkOf(c.gapBefore, c.gapAfter));
        }
        verdict = {{"effect", verdictName},
                   {"params", Json::object()},
                   {"holdout_shrink", best ? best->shrink : 0.0},
                   {"holdout_excess_shrink", best ? best->excessShrink : 0.0},
                   {"holdout_gap", holdGapV},
                   {"training_gap", trainGap},
                   {"best_candidate", best ? Json(best->effect->name) : Json(nullptr)},
                   {"rests_on_one_cell", failsOnOneCell},
                   {"left_out_cell", leftOutJson(bestLeftOut)},
                   {"reason", verdictName == "none"
                                  ? fmt::format("training gap {:.3g} and held-out gap {:.3g} are within {:.3g} (sensor noise "
                                                "and parameter tolerance) and no candidate passes",
                                                trainGap, holdGapV, o.noneGap)
                                  : fmt::format("no allowed effect removes the gap{} (best: {}, training gain {:.0f} %, "
                                                "training excess shrink {:.0f} %, held-out shrink {:.0f} %)",
                                                cal ? " left by the nuisance-only null" : "",
                                                best ? best->effect->name : "-",
                                                best ? 100 * (1 - best->trainCost / best->trainCostNominal) : 0.0,
                                                best ? 100 * excessShrinkOf(best->trainGapBefore, best->trainGapAfter) : 0.0,
                                                100 * (best ? best->shrink : 0.0)) +
                                      oneCell}};
    }

    // 6. How far: per signal × phase on the held-out files, before and after.
    Json howFar = Json::array();
    DiagnosisResult out;
    if (best && verdictName == best->effect->name && !holdP.empty()) {
        for (std::size_t h = 0; h < holdP.size(); ++h) {
            const Prepared& f = holdP[h];
            // Calibrated: before = nominal model, both in σ_cal units, plus the nuisance-only null.
            const auto before = cellGaps(f, cal ? holdZ0c[h] : holdZ0[h]);
            const auto after = cellGaps(f, best->holdZ[h]);
            const auto nullG = cal && h < nullFit.holdZ.size() ? cellGaps(f, nullFit.holdZ[h]) : before;
            for (std::size_t k = 0; k < f.outputs.size(); ++k)
                for (std::size_t ph = 0; ph < f.phases.phases().size(); ++ph)
                    if (before[k][ph] >= 0) {
                        Json cell = {{"file", f.file->path},
                                     {"signal", f.outputs[k]},
                                     {"phase", f.phases.phases()[ph].name},
                                     {"gap_before", before[k][ph]},
                                     {"gap_after", after[k][ph]}};
                        if (cal) cell["gap_nuisance_only"] = nullG[k][ph];
                        howFar.push_back(cell);
                    }
        }
    }
    // Traces of the worst training cells: measured, nominal, corrected.
    {
        const Candidate* corr = (best && verdictName == best->effect->name) ? best : nullptr;
        std::vector<MeasuredData> corrected;
        if (corr && cal) {
            Eigen::VectorXd th(Eigen::Index(1 + nKeys.size()));
            th[0] = corr->alphaCal;
            th.tail(Eigen::Index(nKeys.size())) = corr->uCal;
            replayCal(0, 1, corr, th, &corrected);
        } else if (corr) {
            stacked(trainP, corr, corr->fit.value, threads, nullptr, &corrected);
        }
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
                         {"role", f.role},
                         {"scenario", f.file->base.name},
                         {"samples", f.file->data.numSamples()},
                         {"outputs", f.outputs},
                         {"phases", f.phases.toJson()}});
    out.report = {{"files", files},
                  {"excluded", o.exclude},
                  {"where", where},
                  {"ranking", ranking},
                  {"verdict", verdict},
                  {"evaluated", evaluated},
                  {"how_far", {{"holdout_gap_before", holdGap0},
                               {"holdout_gap_after", best && verdictName == best->effect->name ? best->holdAfter : holdGap0},
                               {"cells", howFar}}},
                  {"settings", {{"tolerance_samples", o.toleranceSamples},
                                {"tolerance_window", o.toleranceWindow},
                                {"tolerance_spread", o.toleranceSpread},
                                {"screen_sizes", o.screenSizes},
                                {"refine", o.refine},
                                {"min_shrink", o.minShrink},
                                {"none_gap", o.noneGap},
                                {"max_evaluations", o.maxEvaluations},
                                {"calibrate", o.calibrate},
                                {"rank_by", byTolerance ? "tolerance_corrected" : "holdout_shrink"},
                                {"tolerance_null_sds", o.toleranceNullSds}}}};
    if (cal) {
        out.report["calibration"] = calJson;
        out.report["how_far"]["calibrated"] = {
            {"holdout_gap_nominal", holdGap0c},
            {"holdout_gap_nuisance_only", calJson["holdout_gap_nuisance_only"]},
            {"holdout_gap_after", best && verdictName == best->effect->name ? best->holdAfter
                                                                            : calJson["holdout_gap_nuisance_only"].get<double>()}};
        out.report["settings"]["nuisance"] = nKeys;
        out.report["settings"]["nuisance_prior_sd"] = sPrior;
        out.report["settings"]["calibration_iterations"] = o.calibrationIterations;
        out.report["settings"]["calibration_refresh"] = o.calibrationRefresh;
    }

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
        if (bestLeftOut.checked)
            md += fmt::format("- without its strongest cell ({}, {:.0f} % of the held-out reduction) the held-out gap "
                              "{:.3g} → {:.3g}, the training gap {:.3g} → {:.3g} without {}: its signature is more than "
                              "one cell\n",
                              cellText(bestLeftOut.hold), 100 * bestLeftOut.hold.reduction, bestLeftOut.hold.gapBefore,
                              bestLeftOut.hold.gapAfter, bestLeftOut.train.gapBefore, bestLeftOut.train.gapAfter,
                              cellText(bestLeftOut.train));
        for (const Json& a : verdict["ambiguous_with"]) {
            std::string vals;
            for (const auto& [name, v] : a["params"].items())
                vals += fmt::format("{}{} = {:.4g} {}", vals.empty() ? "" : ", ", name, v["value"].get<double>(),
                                    v["unit"].get<std::string>());
            md += fmt::format("- **not told apart from {}** ({}): it passes every test too and its held-out shrink "
                              "{:.0f} % is within {:.0f} points of this one's; a manoeuvre or channel that separates "
                              "the two decides (confidence low)\n",
                              a["effect"].get<std::string>(), vals, 100 * a["holdout_shrink"].get<double>(),
                              100 * o.confidenceMargin);
        }
        for (const Json& a : verdict["excluded_stand_ins"])
            md += fmt::format("- **may stand in for the excluded {}**: on these training files its screen predicts "
                              "{:.0f} % of the gap's cost away against {:.0f} % for this effect; excluding it does "
                              "not make this effect the cause (confidence low)\n",
                              a["effect"].get<std::string>(), 100 * a["screen_gain"].get<double>(),
                              100 * a["named_screen_gain"].get<double>());
        for (const auto& name : verdict["at_range_edge"])
            md += fmt::format("- {} lies at an edge of its plausible range: the data ask for more than this effect "
                              "gives, so another effect may stand in for the cause (confidence low; the ± is not "
                              "reliable at a bound).\n",
                              name.get<std::string>());
        md += "\n";
    }
    if (cal)
        md += fmt::format("Nuisance calibration ({} keys, prior sd {:.3g} relative): held-out gap nominal {:.3g}, "
                          "nuisance-only {:.3g} (σ_cal units); a candidate's shrink is measured against the "
                          "nuisance-only null.\n\n",
                          nKeys.size(), sPrior, holdGap0c, calJson["holdout_gap_nuisance_only"].get<double>());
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
            md += fmt::format("- {} {}: {:+.1f} ms (tolerance ±{:.1f} ms)\n", f["file"].get<std::string>(), name,
                              1e3 * e["offset_s"].get<double>(), 1e3 * e["tolerance_s"].get<double>());
    if (!eventFlags.empty()) {
        md += "\nShift events beyond the parameter tolerance (those files' gaps are dominated by timing):\n\n";
        for (const Json& e : eventFlags) md += "- " + e["message"].get<std::string>() + "\n";
    }
    md += "\n## Which: candidates\n\n| effect | fitted | params | training gap before → after | held-out before | after "
          "| shrink | BIC |\n|---|---|---|---|---|---|---|---|\n";
    for (std::size_t idx : ranked) {
        const Candidate& c = cands[idx];
        if (c.fitted)
            md += fmt::format("| {} | yes | {} | {:.3g} → {:.3g} | {:.3g} | {:.3g} | {:.0f} % | {} |\n", c.effect->name,
                              fmtParams(c, c.fit.value), c.trainGapBefore, c.trainGapAfter, c.holdBefore, c.holdAfter,
                              100 * c.shrink, c.bicPass ? "pass" : "fail");
        else
            md += fmt::format("| {} | screened | | | | | | {} |\n", c.effect->name, c.error.empty() ? "" : "run failed");
    }
    md += fmt::format("\n## What the training files can see\n\nAn effect's signature is the RMS change it makes to the "
                      "training residuals, in σ_tot; from {:.3g} on, the effect alone lifts the gap of a vehicle within its "
                      "tolerance to {:.3g}, where the verdict stops saying `none`. Smaller effects of these kinds are not "
                      "told apart from noise and tolerance by these files.\n\n"
                      "| effect | signature at the screened sizes (× typical: σ_tot) | smallest size seen |\n|---|---|---|\n",
                      detectThr, o.noneGap);
    for (std::size_t idx : ranked) {
        const Candidate& c = cands[idx];
        if (c.signature.empty()) continue;
        std::string sig;
        for (const auto& [m, s] : c.signature) sig += fmt::format("{}{:.3g}: {:.3g}", sig.empty() ? "" : ", ", m, s);
        std::string seen = "not within the catalogue range";
        if (std::isfinite(c.detectable)) {
            std::string v;
            for (const EffectParam* ep : c.params)
                v += fmt::format("{}{} = {:.3g} {}", v.empty() ? "" : ", ", ep->name, valueAtMagnitude(*ep, c.detectable), ep->unit);
            seen = fmt::format("{:.3g} × typical ({})", c.detectable, v);
        }
        md += fmt::format("| {} | {} | {} |\n", c.effect->name, sig, seen);
    }
    if (!evaluated.empty()) {
        md += "\n## Given hypotheses (evaluated as given, not fitted)\n\n| effect spec | training gap | held-out gap "
              "before → after | shrink | beyond the floor | passes the verdict's tests |\n|---|---|---|---|---|---|\n";
        for (const Json& e : evaluated)
            md += e.contains("error")
                      ? fmt::format("| {} | run failed: {} | | | | |\n", e["spec"].get<std::string>(), e["error"].get<std::string>())
                      : fmt::format("| {} | {:.3g} → {:.3g} | {:.3g} → {:.3g} | {:.0f} % | {:.0f} % | {} |\n",
                                    e["spec"].get<std::string>(), e["training_gap_before"].get<double>(),
                                    e["training_gap"].get<double>(), e["holdout_gap_before"].get<double>(),
                                    e["holdout_gap_after"].get<double>(), 100 * e["shrink"].get<double>(),
                                    100 * e["excess_shrink"].get<double>(),
                                    e["passes_verdict_tests"].get<bool>() ? "yes" : "no");
    }
    out.report["markdown"] = nullptr;
    out.report.erase("markdown");
    out.markdown = md;
    return out;
}

}  // namespace amt
