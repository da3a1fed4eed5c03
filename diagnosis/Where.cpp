// Where: the gap map of the training files (signal × phase), the shift events against the
// tolerance draws, and the subsystem of the largest gap, tested by replaying that subsystem alone.
#include "diagnosis/Stages_internal.h"

#include "rigs/RigRegistry.h"
#include "studies/ScenarioRun.h"
#include "studies/SensorModel.h"
#include "studies/SubsystemReplay.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace amt::diagnosis_internal {

std::string channelOwner(const std::string& c) {
    if (c == "x_c1" || c == "x_c2" || c == "n_c") return "clutch";
    if (c.rfind("omega", 0) == 0 || c.rfind("T_", 0) == 0) return "drivetrain";
    return "gearbox";  // x_p, x_1, x_2, p_*, x_v*, q_*
}

namespace {

/** The subsystem a bench model tests. */
std::string benchSubsystem(const std::string& model) {
    const RigInfo* rig = findRig(model);
    return rig ? rigSubsystemName(rig->subsystem) : "gearbox";
}

/** The gap map of the training files, pooled per signal × phase, largest gap first; their event
timing in `eventsJson`. */
std::vector<GapCell> gapMap(const std::vector<Prepared>& trainP, const std::vector<Eigen::VectorXd>& trainZ,
                            Json& eventsJson) {
    std::map<std::pair<std::string, std::string>, GapCell> cells;
    for (const Prepared& f : trainP) {
        const Eigen::VectorXd& z = trainZ[std::size_t(&f - &trainP[0])];
        const Eigen::VectorXd za = alignedResiduals(f, f.nominal, f.measuredEvents, f.nominalEvents);
        Json ev = Json::object();
        for (const EventCheck& e : f.eventChecks)
            if (!std::isnan(e.measured) && !std::isnan(e.nominal)) {
                const EventSigma es = eventSigma(f, e.event);
                ev[e.event] = {{"measured_s", e.measured},
                               {"nominal_s", e.nominal},
                               {"offset_s", e.measured - e.nominal},
                               {"tolerance_s", e.tolerance},
                               {"sigma_s", es.sigma},
                               {"offset_sigma", normalEquivalent((e.measured - e.nominal) / es.sigma, es.dof)}};
            }
        eventsJson.push_back({{"file", f.file->path}, {"events", ev}});
        const std::size_t n = f.file->data.numSamples();
        for (std::size_t k = 0; k < f.outputs.size(); ++k)
            for (std::size_t i = 0; i < n; ++i) {
                if (f.phaseOf[i] < 0) continue;
                const std::string ph = f.phases.phases()[std::size_t(f.phaseOf[i])].name;
                GapCell& c = cells[{f.outputs[k], ph}];
                c.channel = f.outputs[k];
                c.phase = ph;
                if (isBench(f)) c.bench = f.replay.scenario.modelName();
                c.sum += z[Eigen::Index(k * n + i)] * z[Eigen::Index(k * n + i)];
                c.alignedSum += za[Eigen::Index(k * n + i)] * za[Eigen::Index(k * n + i)];
                c.tolSum += f.sigmaTolRow[k * n + i] * f.sigmaTolRow[k * n + i];
                ++c.n;
            }
    }
    std::vector<GapCell> sorted;
    for (auto& [key, c] : cells) sorted.push_back(c);
    std::sort(sorted.begin(), sorted.end(),
              [](const GapCell& a, const GapCell& b) { return a.sum / a.n > b.sum / b.n; });
    return sorted;
}

/** The largest gap's phase on each training file's clutch and gear actuator replayed alone from its
measured boundary. */
Json subsystemAlone(const std::vector<Prepared>& trainP, const std::vector<Eigen::VectorXd>& trainZ,
                    const GapCell& top) {
    Json alone = Json::array();
    for (const Prepared& f : trainP) {
        if (isBench(f)) continue;  // a bench is one subsystem already, driven by its measured boundary
        for (SubsystemKind sk : {SubsystemKind::Clutch, SubsystemKind::Gearbox}) {
            const std::string own = subsystemName(sk);
            std::vector<std::string> chans;
            for (const std::string& c : f.outputs)
                if (channelOwner(c) == own) chans.push_back(c);
            if (chans.empty()) continue;
            try {
                const SubsystemSetup ss = makeSubsystemReplay(sk, f.file->base, f.file->data);
                const ScenarioRunResult run = runSubsystem(f.params, ss);
                const TruthLookup look = traceLookup(run.trace);
                for (const std::string& c : chans) {
                    if (run.trace.findSignal(c) < 0) continue;
                    const std::size_t k =
                        std::size_t(std::find(f.outputs.begin(), f.outputs.end(), c) - f.outputs.begin());
                    const auto& m = f.file->data.channel(c).values;
                    double sA = 0, sW = 0;
                    long n = 0;
                    const std::size_t N = f.file->data.numSamples();
                    for (std::size_t i = 0; i < N; ++i) {
                        if (f.phaseOf[i] < 0 || f.phases.phases()[std::size_t(f.phaseOf[i])].name != top.phase)
                            continue;
                        const double tol = f.sigmaTolRow[k * N + i];
                        const double sig = std::sqrt(f.sigmaSensor[k] * f.sigmaSensor[k] + tol * tol);
                        const double za = (m[i] - look(c, f.file->data.time()[i])) / sig;
                        sA += za * za;
                        sW += trainZ[std::size_t(&f - &trainP[0])][Eigen::Index(k * N + i)] *
                              trainZ[std::size_t(&f - &trainP[0])][Eigen::Index(k * N + i)];
                        ++n;
                    }
                    if (!n) continue;
                    alone.push_back({{"file", f.file->path},
                                     {"subsystem", own},
                                     {"signal", c},
                                     {"phase", top.phase},
                                     {"gap_whole_model", std::sqrt(sW / double(n))},
                                     {"gap_subsystem_alone", std::sqrt(sA / double(n))}});
                }
            } catch (const std::exception& e) {
                alone.push_back({{"file", f.file->path}, {"subsystem", own}, {"error", e.what()}});
            }
        }
    }
    return alone;
}

/** Shift events no parameter tolerance explains, on every file (a failed or
re-timed shift dominates that file's gap; no catalogue effect is fitted
to it any better than the tolerance is). */
Json eventFlagsOf(const std::vector<Prepared>& prep) {
    Json eventFlags = Json::array();
    for (const Prepared& f : prep) {
        for (const EventCheck& e : f.eventChecks) {
            if (e.kind.empty()) continue;
            auto num = [](double x) { return std::isnan(x) ? Json(nullptr) : Json(x); };
            std::string msg;
            if (e.kind == "missing")
                msg = fmt::format(
                    "{}: {} (nominal {:.3f} s) not seen in the measured record: a failed or unfinished shift",
                    f.file->path, e.event, e.nominal);
            else if (e.kind == "extra")
                msg = fmt::format(
                    "{}: {} at {:.3f} s in the measured record, none in the nominal replay of {} "
                    "(is that the file's manoeuvre? FILE.csv@SCENARIO.yaml names it)",
                    f.file->path, e.event, e.measured, f.file->base.name);
            else
                msg = fmt::format(
                    "{}: {} {:+.1f} ms from nominal, beyond the tolerance draws' ±{:.1f} ms: a re-timed shift",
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
    return eventFlags;
}

/** One set's evidence beside its global gap: the events' offsets in σ and the strongest cells. */
Json evidenceJson(const SetEvidence& e, const std::vector<NullCell>& cells, const std::vector<Prepared>& files) {
    Json events = Json::array();
    Eigen::Index r = 0;
    for (const Prepared& f : files)
        for (const auto& [name, tn] : f.nominalEvents) {
            const auto m = f.measuredEvents.find(name);
            if (m == f.measuredEvents.end() || r >= e.eventZ.size()) continue;
            events.push_back({{"file", f.file->path},
                              {"event", name},
                              {"offset_s", m->second - tn},
                              {"sigma_s", eventSigma(f, name).sigma},
                              {"offset_sigma", e.eventZ[r++]}});
        }
    Json strongest = Json::array();
    std::vector<std::size_t> order(cells.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return e.cellP[a] < e.cellP[b]; });
    for (std::size_t k = 0; k < std::min<std::size_t>(5, order.size()); ++k) {
        const NullCell& c = cells[order[k]];
        strongest.push_back(
            {{"file", c.file},
             {"signal", c.signal},
             {"phase", c.phase},
             {"subsystem", c.subsystem},
             {"gap", std::sqrt(e.cellQ[order[k]] / double(c.rows.size()))},
             {"null_dof", c.null.nu},
             {"p_adjusted", e.cellP[order[k]]},
             {"significant", std::count(e.strongCells.begin(), e.strongCells.end(), int(order[k])) > 0}});
    }
    return {{"global_gap", e.gap},         {"global_significant", e.globalSignificant}, {"event_gap", e.eventGap},
            {"event_p", e.eventP},         {"events_significant", e.eventsSignificant}, {"events", events},
            {"local_p", e.localP},         {"local_significant", e.localSignificant},   {"cells", cells.size()},
            {"strongest_cells", strongest}};
}

}  // namespace

Where locateGap(const FileSet& files, const Nominal& nom) {
    Where w;
    Json& where = w.json;
    Json eventsJson = Json::array();
    w.sorted = gapMap(files.train, nom.trainZ, eventsJson);
    const std::vector<GapCell>& sorted = w.sorted;
    Json table = Json::array();
    for (const GapCell& c : sorted)
        table.push_back({{"signal", c.channel},
                         {"phase", c.phase},
                         {"gap", std::sqrt(c.sum / double(c.n))},
                         {"gap_after_event_alignment", std::sqrt(c.alignedSum / double(c.n))},
                         {"sigma_tolerance", std::sqrt(c.tolSum / double(c.n))},
                         {"samples", c.n}});

    // Subsystem: the owner of the worst cell, tested by the subsystem alone.
    const GapCell& top = sorted.front();
    // A bench cell's subsystem is its bench's (the dyno's speeds are the clutch's).
    std::string subsystem = top.bench.empty() ? channelOwner(top.channel) : benchSubsystem(top.bench);
    const Json alone = subsystemAlone(files.train, nom.trainZ, top);
    // The owner driven by its measured boundary reproduces the channel: the
    // gap reaches it through that boundary (the drivetrain's speeds for the
    // gear actuator in the synchro, the engine for the clutch speeds).
    for (const Json& a : alone)
        if (a.contains("signal") && a["signal"] == top.channel && a["subsystem"] == subsystem &&
            a["gap_subsystem_alone"].get<double>() < 0.5 * a["gap_whole_model"].get<double>())
            subsystem = "drivetrain";
    where["top"] = {{"signal", top.channel},
                    {"phase", top.phase},
                    {"subsystem", subsystem},
                    {"gap", std::sqrt(top.sum / double(top.n))}};
    where["table"] = table;
    where["events"] = eventsJson;
    where["event_flags"] = eventFlagsOf(files.all);
    where["subsystem_alone"] = alone;
    // The evidence beside the global gaps (issue 38): which events and which cells carry it.
    const NominalEvidence& ne = nom.evidence;
    where["evidence"] = {
        {"alpha", ne.alpha},
        {"training", evidenceJson(ne.train, ne.trainCells, files.train)},
        {"holdout", files.hold.empty() ? Json(nullptr) : evidenceJson(ne.hold, ne.holdCells, files.hold)}};
    where["gap_unit"] = "RMS of (measured - model) / sqrt(sigma_sensor^2 + sigma_tolerance^2)";
    w.subsystem = subsystem;
    return w;
}

}  // namespace amt::diagnosis_internal
