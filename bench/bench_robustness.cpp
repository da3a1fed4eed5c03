// Robustness of the shift controller (issue 34, docs/verification.md
// "Closed-loop robustness"): each manoeuvre of the closed-loop scenario
// library run by its amt_shift controller and by today's open-loop tables
// (the scenario without `_closed_loop`) on the nominal vehicle, on units drawn
// within ±5 % (synth --perturb seeds 1..N) and with each catalogue effect at
// its typical size and at twice it (the open-loop tables on the nominal
// vehicle and the units only). A run completes when it ends in the
// target gear with the clutch locked and no solver failure. Prints a markdown
// table: completions of both, and the closed loop's metrics (median [min,
// max]) over the completed runs. Runs on a thread pool; a case is one run.
#include "core/ParallelFor.h"
#include "io/ParameterFile.h"
#include "io/Scenario.h"
#include "model/Effects.h"
#include "studies/ScenarioRun.h"
#include "studies/ShiftMetrics.h"
#include "studies/Synth.h"

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <string>
#include <vector>

namespace {

struct Manoeuvre {
    std::string name;  // the open-loop scenario; + "_closed_loop" the closed one
    std::string target;
};

struct Variant {
    std::string group;  // nominal | units | effect name
    std::string label;
    int seed = 0;                      // > 0: a unit
    std::vector<std::string> setting;  // key=value assignments
};

struct Outcome {
    bool done = false;
    std::string why;
    amt::ShiftMetrics m;
};

Outcome runOne(const amt::Scenario& sc, const Variant& v, const std::string& target) {
    Outcome o;
    try {
        amt::Parameters p = amt::Parameters::defaults();
        sc.applyParameterOverrides(p);
        if (v.seed > 0) amt::perturbParameters(p, std::uint64_t(v.seed));
        for (const std::string& a : v.setting) amt::setParameter(p, a);
        p.validate();
        const amt::ScenarioRunResult r = amt::runScenario(p, sc);
        const auto& fin = r.summary["final"];
        o.done = fin.value("gear_state", "") == target && fin.value("clutch_state", "") == "locked";
        if (!o.done) o.why = fin.value("gear_state", "") + "/" + fin.value("clutch_state", "");
        amt::ShiftMetricsOptions mo;
        mo.requestTime = amt::shiftRequestTime(sc);
        o.m = amt::computeShiftMetrics(r, p, mo);
    } catch (const std::exception& e) {
        o.why = std::string("failed: ") + e.what();
        o.why.resize(std::min<std::size_t>(o.why.size(), 80));
    }
    return o;
}

std::string stat(std::vector<double> v, double scale, const char* fmtSpec) {
    v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
    if (v.empty()) return "-";
    std::sort(v.begin(), v.end());
    const double med = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
    if (v.size() == 1) return fmt::format(fmt::runtime(fmtSpec), med * scale);
    return fmt::format(fmt::runtime(std::string(fmtSpec) + " [" + fmtSpec + ", " + fmtSpec + "]"), med * scale,
                       v.front() * scale, v.back() * scale);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Closed-loop robustness table of the shift controller (docs/verification.md)"};
    int threads = 2, units = 20;
    bool effects = true, openLoop = true, closedLoop = true;
    std::vector<std::string> only;
    std::string dir = std::string(AMT_SOURCE_DIR) + "/examples/scenarios";
    app.add_option("--threads", threads, "worker threads (default 2)");
    app.add_option("--units", units, "units drawn within +-5 % (seeds 1..N, default 20)");
    app.add_option("--only", only, "manoeuvres (default upshift_1_2 upshift_2_3 downshift_2_1 launch_1)");
    app.add_flag("!--no-effects", effects, "leave out the catalogue effects");
    app.add_flag("!--no-open-loop", openLoop, "leave out the open-loop tables");
    app.add_flag("!--no-closed-loop", closedLoop, "leave out the controller (the open-loop tables only)");
    app.add_option("--scenarios", dir, "folder of the scenario library");
    CLI11_PARSE(app, argc, argv);

    std::vector<Manoeuvre> ms{{"upshift_1_2", "Engaged2"},
                              {"upshift_2_3", "Engaged3"},
                              {"downshift_2_1", "Engaged1"},
                              {"launch_1", "Engaged1"}};
    if (!only.empty())
        ms.erase(std::remove_if(
                     ms.begin(), ms.end(),
                     [&](const Manoeuvre& m) { return std::find(only.begin(), only.end(), m.name) == only.end(); }),
                 ms.end());
    std::vector<Variant> vs{{"nominal", "nominal", 0, {}}};
    for (int s = 1; s <= units; ++s) vs.push_back({"units", fmt::format("unit {}", s), s, {}});
    if (effects)
        for (const amt::EffectInfo& e : amt::effectCatalogue())
            for (double mag : {1.0, 2.0}) {
                Variant v{e.name, fmt::format("{} x{}", e.name, mag), 0, {}};
                for (const amt::EffectParam& q : e.params)
                    if (std::find(e.primary.begin(), e.primary.end(), q.name) != e.primary.end())
                        v.setting.push_back(fmt::format("{}={:.17g}", q.key, amt::valueAtMagnitude(q, mag)));
                vs.push_back(v);
            }
    struct Case {
        std::size_t m, v;
        bool closed;
    };
    std::vector<Case> cases;
    for (std::size_t i = 0; i < ms.size(); ++i)
        for (std::size_t j = 0; j < vs.size(); ++j)
            for (bool closed : {true, false})
                // The open-loop tables on the nominal vehicle and the units (the
                // question is how many units today's tables fail), not the effects.
                if (closed ? closedLoop : openLoop && (vs[j].group == "nominal" || vs[j].group == "units"))
                    cases.push_back({i, j, closed});
    std::vector<amt::Scenario> closedSc, openSc;
    for (const Manoeuvre& m : ms) {
        closedSc.push_back(amt::Scenario::loadFile(dir + "/" + m.name + "_closed_loop.yaml"));
        openSc.push_back(amt::Scenario::loadFile(dir + "/" + m.name + ".yaml"));
    }
    std::vector<Outcome> out(cases.size());
    const auto t0 = std::chrono::steady_clock::now();
    amt::parallelFor(int(cases.size()), threads, [&](int k) {
        const Case& c = cases[k];
        out[k] = runOne(c.closed ? closedSc[c.m] : openSc[c.m], vs[c.v], ms[c.m].target);
        std::cerr << fmt::format("{} {} {}: {}\n", ms[c.m].name, vs[c.v].label, c.closed ? "closed" : "open",
                                 out[k].done ? "ok" : out[k].why);
    });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    std::cout << "| manoeuvre | variants | closed loop completes | open-loop tables complete | shift time [ms] | "
                 "lurch [rad/s^2] | RMS jerk [rad/s^3] | synchro time [ms] | clutch energy [J] |\n"
                 "|---|---|---|---|---|---|---|---|---|\n";
    std::vector<std::string> failures;
    for (std::size_t i = 0; i < ms.size(); ++i) {
        std::vector<std::string> groups{"nominal", "units"};
        if (effects) groups.push_back("effects");
        for (const std::string& g : groups) {
            int n = 0, closedOk = 0, nOpen = 0, openOk = 0;
            std::vector<double> st, lu, rj, sy, ce;
            for (std::size_t k = 0; k < cases.size(); ++k) {
                const Case& c = cases[k];
                const Variant& v = vs[c.v];
                const bool in =
                    c.m == i && (g == "effects" ? (v.group != "nominal" && v.group != "units") : v.group == g);
                if (!in) continue;
                if (c.closed) {
                    ++n;
                    if (out[k].done) {
                        ++closedOk;
                        st.push_back(out[k].m.shiftTime), lu.push_back(out[k].m.lurch);
                        rj.push_back(out[k].m.rmsJerk), sy.push_back(out[k].m.synchroTime);
                        ce.push_back(out[k].m.clutchEnergy);
                    } else {
                        failures.push_back(fmt::format("closed {} {}: {}", ms[i].name, v.label, out[k].why));
                    }
                } else {
                    ++nOpen;
                    openOk += out[k].done;
                }
            }
            std::cout << fmt::format("| {} | {} ({}) | {} | {} | {} | {} | {} | {} | {} |\n", ms[i].name, g,
                                     std::max(n, nOpen), closedLoop ? fmt::format("{}/{}", closedOk, n) : "-",
                                     nOpen > 0 ? fmt::format("{}/{}", openOk, nOpen) : "-", stat(st, 1e3, "{:.0f}"),
                                     stat(lu, 1, "{:.0f}"), stat(rj, 1, "{:.1f}"), stat(sy, 1e3, "{:.0f}"),
                                     stat(ce, 1, "{:.0f}"));
        }
    }
    for (const std::string& f : failures) std::cout << "\n- " << f;
    std::cout << fmt::format("\n\n{} runs on {} threads, {:.0f} s wall\n", cases.size(), threads, wall);
    return 0;
}
