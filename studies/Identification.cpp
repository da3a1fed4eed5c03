#include "studies/Identification.h"

#include "core/InputError.h"
#include "core/Text.h"
#include "studies/SensorModel.h"
#include "studies/ShiftPhases.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

namespace amt {

namespace {

/** The start with x at the fitted keys, validated (InputError: infeasible point). */
Parameters withValues(const Parameters& start, const std::vector<std::string>& keys, const std::vector<double>& x) {
    Parameters q = start;
    for (std::size_t j = 0; j < keys.size(); ++j) Parameters::info(keys[j])->scalar(q) = x[j];
    q.validate();
    return q;
}

/** Residual scale of a channel and where it comes from (see the header):
channelNoise, else 1 % of the channel's range. */
std::pair<double, std::string> channelSigma(const MeasuredChannel& c) {
    if (const ChannelNoise n = channelNoise(c); n.sigma > 0) return {n.sigma, n.source};
    const auto [lo, hi] = std::minmax_element(c.values.begin(), c.values.end());
    const double range = c.values.empty() ? 0.0 : *hi - *lo;
    return {range > 0 ? 0.01 * range : 1.0, "1 % of range"};
}

/** The perturbable keys of the sections a replay's plant is built from (the
default nuisance keys): a gearbox bench's hydraulics and actuator, a clutch
bench's clutch; the driveline every section. */
std::vector<std::string> plantNuisance(const std::vector<SubsystemSetup>& setups) {
    std::vector<std::string> sections;
    for (const SubsystemSetup& su : setups) {
        std::vector<std::string> s{"valve", "pipeline", "oil", "actuator", "gearbox", "clutch", "drivetrain"};
        if (su.scenario.rig) switch (*su.scenario.rig) {
                case RigKind::ValveBench:
                case RigKind::GearActuator:
                case RigKind::GearActuatorMechanics: s = {"valve", "pipeline", "oil", "actuator", "gearbox"}; break;
                case RigKind::ClutchActuator:
                case RigKind::ClutchDyno: s = {"clutch", "oil", "drivetrain"}; break;
            }
        for (const std::string& x : s)
            if (std::find(sections.begin(), sections.end(), x) == sections.end()) sections.push_back(x);
    }
    std::vector<std::string> keys;
    for (const std::string& k : perturbableKeys())
        if (std::find(sections.begin(), sections.end(), k.substr(0, k.find('.'))) != sections.end()) keys.push_back(k);
    return keys;
}

}  // namespace

IdentifyResult identifyParameters(const Parameters& start, const Scenario& base, const std::vector<MeasuredData>& data,
                                  const IdentifyOptions& o) {
    const auto wall0 = std::chrono::steady_clock::now();
    auto log = [&](const std::string& s) {
        if (o.log) o.log(s);
    };
    if (o.keys.empty()) throw InputError("--fit", 0, "", "missing: the parameter keys to fit, e.g. --fit actuator.bvp");
    if (data.empty()) throw InputError("--data", 0, "", "missing: at least one measured data file");
    IdentifyResult r;
    r.subsystem = o.subsystem;
    r.start = start;
    std::vector<FitParameter> fp;
    for (const std::string& k : o.keys) {
        if (std::count(o.keys.begin(), o.keys.end(), k) > 1) throw InputError("--fit", 0, k, "given twice");
        const ParamInfo* pi = Parameters::info(k);
        const auto [lo, hi] = Parameters::fitRange(k, pi && pi->type == ParamInfo::Type::Scalar ? start.get(k) : 1.0);
        const double x0 = start.get(k);
        r.bounds.emplace_back(lo, hi);
        r.units.push_back(Parameters::info(k)->unit);
        fp.push_back({k, x0, lo, hi, std::abs(x0)});
    }

    // Each file's replay, its run at the start, and the channels to fit.
    struct Target {
        std::size_t file;
        std::string channel;
        const std::vector<double>* measured;
        double sigma;
    };
    std::vector<Target> targets;
    for (std::size_t f = 0; f < data.size(); ++f) {
        r.files.push_back(data[f].origin());
        r.setups.push_back(makeSubsystemReplay(o.subsystem, base, data[f]));
        const SubsystemSetup& su = r.setups.back();
        log(fmt::format("{}: {} replay of {} samples on {} (boundary: {})", data[f].origin(),
                        subsystemName(o.subsystem), su.sampleTimes.size(), su.scenario.modelName(),
                        su.imposed.empty() ? std::string("none") : fmt::format("{}", fmt::join(su.imposed, ", "))));
        r.before.push_back(runSubsystem(start, su));
        const Recorder& tr = r.before.back().trace;
        std::size_t n = 0;
        for (const MeasuredChannel& c : data[f].channels()) {
            if (c.discrete || MeasuredData::isInputChannel(c.name) || tr.findSignal(c.name) < 0) continue;
            if (std::find(su.imposed.begin(), su.imposed.end(), c.name) != su.imposed.end()) continue;
            const auto [sigma, source] = channelSigma(c);
            targets.push_back({f, c.name, &c.values, sigma});
            r.channels.push_back({f, c.name, sigma, source, c.values.size(), 0, 0});
            ++n;
        }
        if (n == 0)
            throw InputError(data[f].origin(), 1, "",
                             fmt::format("no measured channel that the {} run predicts (it gives the boundary {} and "
                                         "predicts other channels, e.g. {})",
                                         subsystemName(o.subsystem),
                                         su.imposed.empty() ? std::string("nothing")
                                                            : fmt::format("{}", fmt::join(su.imposed, ", ")),
                                         tr.getSignals().empty() ? "" : tr.getSignals().front().name));
    }
    std::size_t m = 0;
    std::vector<ResidualSegment> segments;  // each target's rows and its samples' phases
    for (const Target& t : targets) {
        const MeasuredData& d = data[t.file];
        const ShiftPhases ph = d.has("gear_state") && d.has("clutch_state")
                                   ? ShiftPhases::fromMeasured(d)
                                   : ShiftPhases::fromScenarioCommands(d.time(), {&base, &r.setups[t.file].scenario});
        ResidualSegment seg{t.file, t.channel, m, t.measured->size(), {}, ph.indexOf(d.time())};
        for (const ShiftPhase& p : ph.phases())  // a bench repeats a phase name: the times tell them apart
            seg.phaseNames.push_back(fmt::format("{} {:.3g}–{:.3g} s", p.name, p.t0, p.t1));
        segments.push_back(std::move(seg));
        m += t.measured->size();
    }
    if (m <= fp.size())
        throw InputError("--data", 0, "", fmt::format("{} residuals for {} parameters: too few samples", m, fp.size()));
    log(fmt::format("fitting {} parameter(s) to {} channel(s), {} residuals", fp.size(), targets.size(), m));

    // Stacked normalised residuals of a set of runs (one per file).
    auto stack = [&](const std::vector<ScenarioRunResult>& runs) {
        Eigen::VectorXd res(static_cast<Eigen::Index>(m));
        Eigen::Index i = 0;
        for (const Target& t : targets) {
            const std::vector<double>& sim = runs[t.file].trace.getColumn(t.channel);
            const std::vector<double>& y = *t.measured;
            if (sim.size() != y.size())
                throw std::runtime_error(fmt::format("{} run gave {} samples of {}, the data {}", r.files[t.file],
                                                     sim.size(), t.channel, y.size()));
            for (std::size_t k = 0; k < y.size(); ++k) res[i++] = (sim[k] - y[k]) / t.sigma;
        }
        return res;
    };
    const auto residualOf = [&](const Parameters& q) {
        std::vector<ScenarioRunResult> runs;
        for (const SubsystemSetup& su : r.setups) runs.push_back(runSubsystem(q, su));
        return stack(runs);
    };
    const ResidualFunction residual = [&](const std::vector<double>& x) {
        return residualOf(withValues(start, o.keys, x));
    };
    FitOptions fo = o.fit;
    if (!fo.progress)
        fo.progress = [&](int evals, double cost) { log(fmt::format("  {} evaluations, cost {:.6g}", evals, cost)); };
    r.fit = fitLeastSquares(fp, residual, fo);

    UncertaintyInputs ui;
    ui.fit = &r.fit;
    ui.point = withValues(start, o.keys, r.fit.value);
    ui.residual = residualOf;
    ui.segments = segments;
    ui.tolerance = r.tolerance = o.tolerance;
    ui.nuisance = o.nuisance.empty() ? plantNuisance(r.setups) : o.nuisance;
    ui.known = o.known.keys.empty() ? nullptr : &o.known;
    ui.threads = o.fit.threads;
    ui.log = o.log;
    r.uncertainty = assessUncertainty(ui);
    r.fit.warnings.insert(r.fit.warnings.end(), r.uncertainty.warnings.begin(), r.uncertainty.warnings.end());

    // The fitted set: identified keys at their values, the rest at the start.
    std::vector<double> x = r.fit.initial;
    for (std::size_t j = 0; j < x.size(); ++j)
        if (r.identified(j)) x[j] = r.fit.value[j];
    r.fitted = withValues(start, o.keys, x);
    for (const SubsystemSetup& su : r.setups) r.after.push_back(runSubsystem(r.fitted, su));
    for (ChannelFit& c : r.channels) {
        const std::vector<double>& y = data[c.file].channel(c.channel).values;
        auto rms = [&](const ScenarioRunResult& run) {
            const std::vector<double>& s = run.trace.getColumn(c.channel);
            double sum = 0;
            for (std::size_t k = 0; k < y.size(); ++k) sum += (s[k] - y[k]) * (s[k] - y[k]);
            return std::sqrt(sum / double(y.size()));
        };
        c.rmsBefore = rms(r.before[c.file]);
        c.rmsAfter = rms(r.after[c.file]);
    }
    for (const std::string& w : r.fit.warnings) log("warning: " + w);
    r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return r;
}

nlohmann::json IdentifyResult::toJson() const {
    const Uncertainty& u = uncertainty;
    nlohmann::json ps = nlohmann::json::array();
    for (std::size_t j = 0; j < fit.names.size(); ++j) {
        nlohmann::json dom = nlohmann::json::array();
        for (const NuisanceShare& d : u.dominant[j]) dom.push_back({{"key", d.key}, {"std_error", d.stdError}});
        ps.push_back({{"key", fit.names[j]},
                      {"unit", units[j]},
                      {"initial", fit.initial[j]},
                      {"value", fit.value[j]},
                      {"std_error", u.stdError[j]},
                      {"relative_std_error", fit.value[j] != 0 ? u.stdError[j] / std::abs(fit.value[j]) : 0.0},
                      {"std_error_noise", u.stdErrorNoise[j]},
                      {"std_error_tolerance", u.stdErrorTolerance[j]},
                      {"dominant_nuisance", dom},
                      {"lower", bounds[j].first},
                      {"upper", bounds[j].second},
                      {"identifiable", bool(fit.identifiable[j])},
                      {"determined", bool(u.determined[j])},
                      {"written_to_params", identified(j)}});
    }
    nlohmann::json cells = nlohmann::json::array();
    for (const MisfitCell& c : u.misfit.cells)
        cells.push_back({{"file", files[c.file]},
                         {"channel", c.channel},
                         {"phase", c.phase},
                         {"samples", c.samples},
                         {"rms_sigma", c.rms},
                         {"share", c.share}});
    nlohmann::json corr = nlohmann::json::array();
    for (Eigen::Index i = 0; i < fit.correlation.rows(); ++i) {
        nlohmann::json row = nlohmann::json::array();
        for (Eigen::Index j = 0; j < fit.correlation.cols(); ++j) row.push_back(fit.correlation(i, j));
        corr.push_back(row);
    }
    nlohmann::json ch = nlohmann::json::array();
    for (const ChannelFit& c : channels)
        ch.push_back({{"file", files[c.file]},
                      {"channel", c.channel},
                      {"unit", signalUnit(c.channel)},
                      {"sigma", c.sigma},
                      {"sigma_source", c.sigmaSource},
                      {"samples", c.samples},
                      {"rms_before", c.rmsBefore},
                      {"rms_after", c.rmsAfter},
                      {"rms_before_sigma", c.rmsBefore / c.sigma},
                      {"rms_after_sigma", c.rmsAfter / c.sigma}});
    nlohmann::json fl = nlohmann::json::array();
    for (std::size_t f = 0; f < files.size(); ++f)
        fl.push_back({{"file", files[f]}, {"model", setups[f].scenario.modelName()}, {"boundary", setups[f].imposed}});
    return {{"subsystem", subsystemName(subsystem)},
            {"files", fl},
            {"parameters", ps},
            {"correlation", corr},
            {"channels", ch},
            {"cost_initial", fit.costInitial},
            {"cost", fit.cost},
            {"rms_initial_sigma", fit.rmsInitial},
            {"rms_sigma", fit.rms},
            {"residuals", fit.residuals.size()},
            {"evaluations", fit.evaluations},
            {"iterations", fit.iterations},
            {"converged", fit.converged},
            {"status", fit.status},
            {"condition_number",
             std::isfinite(fit.conditionNumber) ? nlohmann::json(fit.conditionNumber) : nlohmann::json("inf")},
            {"covariance", ParameterCovariance{fit.names, u.covariance}.toJson()["covariance"]},
            {"tolerance", {{"spread", tolerance}, {"nuisance_keys", u.nuisanceKeys}, {"nuisance_sd", u.nuisanceSd}}},
            {"misfit",
             {{"flagged", u.misfit.flagged},
              {"rms_sigma", u.misfit.rms},
              {"threshold_sigma", kMisfitRms},
              {"noise_widening", u.misfit.widen},
              {"cells", cells}}},
            {"warnings", fit.warnings}};
}

std::string IdentifyResult::toMarkdown() const {
    std::ostringstream md;
    md << "# Parameter identification\n\n";
    md << fmt::format("Subsystem: **{}**. Data: ", subsystemName(subsystem));
    for (std::size_t f = 0; f < files.size(); ++f)
        md << (f ? ", " : "") << "`" << files[f] << "` (" << setups[f].scenario.modelName() << ")";
    md << fmt::format(".\n\n{} residual evaluations in {} iterations; {}{}.\n", fit.evaluations, fit.iterations,
                      fit.status, fit.converged ? "" : " (not converged)");
    md << fmt::format(
        "Normalised RMS residual {:.4g} σ → {:.4g} σ at the optimiser's point (cost {:.6g} → {:.6g}).\n\n",
        fit.rmsInitial, fit.rms, fit.costInitial, fit.cost);
    const Uncertainty& u = uncertainty;
    md << fmt::format(
        "Standard errors combine sensor noise with the ±{:g} % tolerance of {} parameter(s) not fitted "
        "that these data see.\n\n",
        100 * tolerance, u.nuisanceKeys.size());
    md << "| parameter | unit | start | fitted | std. error | of it: noise | of it: tolerance (largest) | range | "
          "identified |\n|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t j = 0; j < fit.names.size(); ++j) {
        const bool ok = identified(j);
        std::string dom;
        for (const NuisanceShare& d : u.dominant[j])
            dom += fmt::format("{}`{}` {:.3g}", dom.empty() ? "" : ", ", d.key, d.stdError);
        md << fmt::format(
            "| `{}` | {} | {:.6g} | {} | {:.3g} | {:.3g} | {:.3g}{} | [{:.4g}, {:.4g}] | {} |\n", fit.names[j],
            units[j], fit.initial[j], ok ? fmt::format("{:.6g}", fit.value[j]) : "— (kept at start)", u.stdError[j],
            u.stdErrorNoise[j], u.stdErrorTolerance[j], dom.empty() ? "" : " (" + dom + ")", bounds[j].first,
            bounds[j].second,
            ok                    ? "yes"
            : fit.identifiable[j] ? fmt::format("**not determined** ({:.6g} ± {:.3g})", fit.value[j], u.stdError[j])
                                  : "**no**");
    }
    if (u.misfit.flagged) {
        md << fmt::format(
            "\n**Misfit**: {:.3g} σ RMS after the fit (more than {:g} σ is more than noise explains); "
            "noise standard errors widened ×{:.3g}. Cells carrying it:\n\n| file | channel | phase | "
            "samples | RMS | share of Σr² |\n|---|---|---|---|---|---|\n",
            u.misfit.rms, kMisfitRms, u.misfit.widen);
        for (const MisfitCell& c : u.misfit.cells)
            md << fmt::format("| `{}` | {} | {} | {} | {:.3g} σ | {:.0f} % |\n", files[c.file], c.channel, c.phase,
                              c.samples, c.rms, 100 * c.share);
    }
    if (!fit.warnings.empty()) {
        md << "\n**Warnings** (values of parameters that are not identifiable are not reported and not written to "
              "params.yaml):\n\n";
        for (const std::string& w : fit.warnings) md << "- " << w << "\n";
    }
    if (fit.names.size() > 1) {
        md << "\nCorrelation:\n\n|   |";
        for (const std::string& n : fit.names) md << " `" << n << "` |";
        md << "\n|---|";
        for (std::size_t j = 0; j < fit.names.size(); ++j) md << "---|";
        md << "\n";
        for (std::size_t i = 0; i < fit.names.size(); ++i) {
            md << "| `" << fit.names[i] << "` |";
            for (std::size_t j = 0; j < fit.names.size(); ++j)
                md << fmt::format(" {:+.3f} |", fit.correlation(Eigen::Index(i), Eigen::Index(j)));
            md << "\n";
        }
    }
    md << "\nResidual RMS per channel (SI, and in units of the channel's σ):\n\n"
          "| file | channel | σ | before | after |\n|---|---|---|---|---|\n";
    for (const ChannelFit& c : channels)
        md << fmt::format("| `{}` | {} | {:.3g} {} ({}) | {:.4g} ({:.3g} σ) | {:.4g} ({:.3g} σ) |\n", files[c.file],
                          c.channel, c.sigma, signalUnit(c.channel), c.sigmaSource, c.rmsBefore, c.rmsBefore / c.sigma,
                          c.rmsAfter, c.rmsAfter / c.sigma);
    return md.str();
}

std::string IdentifyResult::paramsYaml() const {
    std::map<std::string, std::vector<std::string>> sections;
    std::vector<std::string> order;
    for (std::size_t j = 0; j < fit.names.size(); ++j) {
        const ParamInfo* pi = Parameters::info(fit.names[j]);
        if (!sections.count(pi->section())) order.push_back(pi->section());
        std::string& dummy = sections[pi->section()].emplace_back();
        dummy = identified(j) ? fmt::format("  {}: {}  # [{}] identified, std. error {:.3g} (start {})", pi->symbol(),
                                            detail::fmtNum(fit.value[j]), pi->unit, uncertainty.stdError[j],
                                            detail::fmtNum(fit.initial[j]))
                : fit.identifiable[j]
                    ? fmt::format("  # {}: not determined by these data ({} ± {:.3g}; start {} kept)", pi->symbol(),
                                  detail::fmtNum(fit.value[j]), uncertainty.stdError[j], detail::fmtNum(fit.initial[j]))
                    : fmt::format("  # {}: not identifiable from these data (start {} kept)", pi->symbol(),
                                  detail::fmtNum(fit.initial[j]));
    }
    std::ostringstream y;
    y << "# amtsim identify: parameters fitted on the " << subsystemName(subsystem) << " (load with --params)\n";
    for (const std::string& s : order) {
        const auto& lines = sections[s];
        const bool any = std::any_of(lines.begin(), lines.end(), [](const std::string& l) { return l[2] != '#'; });
        y << (any ? "" : "# ") << s << ":\n";
        for (const std::string& l : lines) y << l << "\n";
    }
    return y.str();
}

}  // namespace amt
