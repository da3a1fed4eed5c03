// The driveline FMU (fmu/, docs/fmu.md) through a master of the project's own
// (tests/fmu/Fmi2Master.h): its modelDescription.xml against the FMI 2.0
// rules it uses, the Fig. 8 inputs at 1 ms steps against `amtsim simulate`,
// two instances at once, the FMU state, reset, and bad calls.
#define AMT_CLI_SUITE "test_fmu"
#include "fmu/Fmi2Master.h"
#include "io/TraceCsv.h"
#include "support/CliHarness.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <set>

namespace {

using namespace amt::testing;

/** The FMU unpacked for this process (ctest runs the cases as parallel processes). */
const UnpackedFmu& theFmu() {
    static const UnpackedFmu fmu(scratch("unpacked_" + std::to_string(getpid())), true);
    return fmu;
}

// ---- modelDescription.xml -----------------------------------------------------

TEST(FmuDescription, FollowsTheFmi2RulesItUses) {
    const XmlElement& md = theFmu().md;
    EXPECT_EQ(md.name, "fmiModelDescription");
    EXPECT_EQ(md.attr("fmiVersion"), "2.0");
    ASSERT_FALSE(md.attr("guid").empty());
    const XmlElement* cs = md.first("CoSimulation");
    ASSERT_NE(cs, nullptr);
    EXPECT_EQ(cs->attr("modelIdentifier"), "amtsim_driveline");  // the binary's name
    EXPECT_TRUE(fs::exists(theFmu().dir / "binaries" / "linux64" / (cs->attr("modelIdentifier") + ".so")));
    EXPECT_EQ(cs->attr("canHandleVariableCommunicationStepSize"), "true");
    EXPECT_EQ(cs->attr("canGetAndSetFMUstate"), "true");
    // The schema's order of the elements.
    const std::vector<std::string> order = {"CoSimulation",   "UnitDefinitions",   "TypeDefinitions",
                                            "LogCategories",  "DefaultExperiment", "VendorAnnotations",
                                            "ModelVariables", "ModelStructure"};
    std::size_t last = 0;
    for (const XmlElement& c : md.children) {
        const auto it = std::find(order.begin(), order.end(), c.name);
        ASSERT_NE(it, order.end()) << c.name;
        EXPECT_GE(std::size_t(it - order.begin()), last) << c.name << " out of order";
        last = std::size_t(it - order.begin());
    }
    std::set<std::string> units;
    for (const XmlElement* u : md.first("UnitDefinitions")->all("Unit"))
        EXPECT_TRUE(units.insert(u->attr("name")).second);
    std::set<std::string> categories;
    for (const XmlElement* c : md.first("LogCategories")->all("Category")) categories.insert(c->attr("name"));
    EXPECT_TRUE(categories.count("logEvents") && categories.count("logStatusError"));

    const auto vars = md.first("ModelVariables")->all("ScalarVariable");
    std::set<std::string> names;
    std::map<std::string, std::set<std::string>> refs;  // per base type
    std::vector<std::size_t> outputs;
    std::size_t nParams = 0;
    for (std::size_t i = 0; i < vars.size(); ++i) {
        const XmlElement& v = *vars[i];
        const std::string name = v.attr("name");
        EXPECT_TRUE(names.insert(name).second) << "name twice: " << name;
        ASSERT_EQ(v.children.size(), 1u) << name;
        const XmlElement& type = v.children[0];
        EXPECT_TRUE(refs[type.name].insert(v.attr("valueReference")).second) << "value reference twice: " << name;
        const std::string c = v.has("causality") ? v.attr("causality") : "local";
        const std::string var = v.has("variability") ? v.attr("variability") : "continuous";
        const std::string init = v.attr("initial");
        // FMI 2.0 section 2.2.7: the allowed combinations, and start where required.
        if (c == "parameter") {
            ++nParams;
            EXPECT_TRUE(var == "fixed" || var == "tunable") << name;
            EXPECT_TRUE(init == "" || init == "exact") << name;
            EXPECT_TRUE(type.has("start")) << name << ": a parameter needs a start value";
        } else if (c == "input") {
            EXPECT_TRUE(var == "continuous" || var == "discrete") << name;
            EXPECT_EQ(init, "") << name << ": an input has no initial attribute";
            EXPECT_TRUE(type.has("start")) << name << ": an input needs a start value";
            EXPECT_EQ(type.name, "Real") << name;
        } else if (c == "output") {
            outputs.push_back(i + 1);
            EXPECT_TRUE(var == "continuous" || var == "discrete") << name;
            if (type.name != "Real") EXPECT_EQ(var, "discrete") << name << ": only a Real is continuous";
            EXPECT_TRUE(init == "" || init == "calculated" || init == "exact" || init == "approx") << name;
            if (init == "" || init == "calculated") EXPECT_FALSE(type.has("start")) << name;
        } else {
            ADD_FAILURE() << name << ": causality " << c;
        }
        if (type.has("unit")) EXPECT_TRUE(units.count(type.attr("unit"))) << name << ": unit not declared";
    }
    for (const char* n : {"T_e", "p_cp", "i_1", "i_2", "T_w"}) {
        ASSERT_TRUE(theFmu().vars.count(n)) << n;
        EXPECT_EQ(theFmu().vars.at(n)->attr("causality"), "input");
        EXPECT_FALSE(theFmu().vars.at(n)->first("Real")->attr("unit").empty()) << n << ": SI unit declared";
    }
    for (const char* n : {"omega_e", "omega_g1", "omega_w", "x_c2", "x_p", "p_u1", "p_u2", "p_1", "p_2"})
        EXPECT_EQ(theFmu().vars.at(n)->attr("causality"), "output") << n;
    for (const char* n : {"gear_state", "clutch_state"}) EXPECT_NE(theFmu().vars.at(n)->first("Integer"), nullptr);
    // Every registry parameter, with its unit and the default as start.
    EXPECT_EQ(nParams, amt::Parameters::registry().size() + 1);  // + the scenario
    for (const amt::ParamInfo& info : amt::Parameters::registry()) {
        ASSERT_TRUE(theFmu().vars.count(info.key)) << info.key;
        const XmlElement& v = *theFmu().vars.at(info.key);
        if (info.type != amt::ParamInfo::Type::Scalar) continue;
        EXPECT_DOUBLE_EQ(std::stod(v.first("Real")->attr("start")), info.scalarOf(amt::Parameters::defaults()));
        if (info.unit != "-") EXPECT_EQ(v.first("Real")->attr("unit"), info.unit) << info.key;
    }
    // ModelStructure: every output once in Outputs (by index), and as an initial unknown.
    const XmlElement* ms = md.first("ModelStructure");
    ASSERT_NE(ms, nullptr);
    std::vector<std::size_t> listed;
    for (const XmlElement* u : ms->first("Outputs")->all("Unknown")) listed.push_back(std::stoul(u->attr("index")));
    EXPECT_EQ(listed, outputs);
    std::vector<std::size_t> initial;
    for (const XmlElement* u : ms->first("InitialUnknowns")->all("Unknown"))
        initial.push_back(std::stoul(u->attr("index")));
    EXPECT_EQ(initial, outputs);
}

TEST(FmuBinary, ExportsOnlyFmi2AndNeedsOnlySystemLibraries) {
    const UnpackedFmu& fmu = theFmu();
    EXPECT_STREQ(fmu.lib->fmi2GetVersion(), "2.0");
    EXPECT_FALSE(fmu.lib->exports("_ZN3amt10Parameters8defaultsEv")) << "the layers' symbols are hidden";
    const fs::path so = fmu.dir / "binaries" / "linux64" / "amtsim_driveline.so";
    FILE* p = popen(("ldd '" + so.string() + "'").c_str(), "r");
    ASSERT_NE(p, nullptr);
    char line[1024];
    std::string all;
    while (fgets(line, sizeof line, p)) all += line;
    pclose(p);
    EXPECT_EQ(all.find("not found"), std::string::npos) << all;
    EXPECT_EQ(all.find(AMT_BINARY_DIR), std::string::npos) << "a library of the build tree:\n" << all;
    EXPECT_NE(all.find("libSimTKsimbody"), std::string::npos) << all;
}

// ---- the Fig. 8 run against amtsim simulate --------------------------------------

struct Reference {
    amt::TraceTable trace;
    std::vector<std::vector<std::string>> events;  // time, subsystem, from, to
};

const Reference& simulateReference() {
    static const Reference ref = [] {
        const fs::path dir = scratch("simulate");
        const Result r = run("simulate --out " + (dir / "out").string(), dir);
        if (r.status != 0) throw std::runtime_error("amtsim simulate failed: " + r.err);
        Reference out{amt::TraceTable::readFile((dir / "out" / "trace.csv").string()), {}};
        std::istringstream ev(slurp(dir / "out" / "events.csv"));
        std::string line;
        std::getline(ev, line);  // header
        while (std::getline(ev, line)) {
            std::vector<std::string> f;
            std::stringstream ss(line);
            for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
            out.events.push_back(f);
        }
        return out;
    }();
    return ref;
}

/** The events the FMU logged: time, subsystem, from, to. */
std::vector<std::vector<std::string>> loggedEvents(const MasterRun& r) {
    std::vector<std::vector<std::string>> out;
    for (const LogRecord& l : r.log) {
        if (l.category != "logEvents") continue;
        char sub[64], from[64], to[64];
        double t = 0;
        if (std::sscanf(l.message.c_str(), "t = %lf s: %63s %63s -> %63s", &t, sub, from, to) == 4)
            out.push_back({std::to_string(t), sub, from, to});
    }
    return out;
}

void expectMatchesSimulate(const MasterRun& run, double h) {
    const Reference& ref = simulateReference();
    // Speeds at every communication point (the trace's 1 ms rows).
    for (const char* name : {"omega_e", "omega_c1", "omega_c2", "omega_g1", "omega_g2", "omega_w"}) {
        const amt::TraceColumn& col = ref.trace.column(name);
        double worst = 0;
        std::size_t at = 0;
        for (std::size_t k = 0; k < run.time.size(); ++k) {
            ASSERT_NEAR(ref.trace.time()[k], run.time[k], 1e-9);
            const double d = std::abs(col.values[k] - run.values.at(name)[k]);
            if (d > worst) worst = d, at = k;
        }
        EXPECT_LT(worst, 0.1) << name << " departs by " << worst << " rad/s at t = " << run.time[at];
    }
    // Every gearbox and clutch event of simulate, located within one step.
    const auto fmuEvents = loggedEvents(run);
    for (const auto& e : ref.events) {
        if (e[1] != "gearbox" && e[1] != "clutch") continue;
        const double t = std::stod(e[0]);
        bool found = false;
        for (const auto& f : fmuEvents)
            found = found || (f[1] == e[1] && f[2] == e[2] && f[3] == e[3] && std::abs(std::stod(f[0]) - t) <= h);
        EXPECT_TRUE(found) << e[1] << " " << e[2] << " -> " << e[3] << " at " << t << " s: not in the FMU's log";
    }
    std::size_t refCount = 0, fmuCount = 0;
    for (const auto& e : ref.events) refCount += e[1] == "gearbox" || e[1] == "clutch";
    for (const auto& f : fmuEvents) fmuCount += f[1] == "gearbox" || f[1] == "clutch";
    EXPECT_EQ(fmuCount, refCount);
    // The Integer outputs change in the step that holds the event.
    const auto& gear = run.values.at("gear_state");
    for (const auto& f : fmuEvents)
        if (f[1] == "gearbox") {
            const double t = std::stod(f[0]);
            const std::size_t k = std::size_t(std::ceil(t / h - 1e-9));
            ASSERT_LT(k, gear.size());
            EXPECT_NE(gear[k], gear[k - 1]) << "gear_state unchanged over the step of " << f[2] << " -> " << f[3];
        }
}

TEST(FmuRun, Fig8InputsAt1msMatchSimulate) {
    // The tables as the scenario holds them: each input ramped over the step by
    // its derivative (canInterpolateInputs). Held constant instead, a ramp lags by
    // half a step and the synchronisation comes up to 1 ms late (docs/fmu.md).
    const double h = 1e-3;
    const MasterRun run = runDefaultInputs(theFmu(), 0.6, h, true);
    ASSERT_EQ(run.status, fmi2OK) << (run.log.empty() ? "" : run.log.back().message);
    expectMatchesSimulate(run, h);
    // The run goes the paper's way: second gear in, clutch locked.
    EXPECT_EQ(run.values.at("gear_state").back(), 12);
    EXPECT_EQ(run.values.at("clutch_state").back(), 0);
}

// ---- instances, state, reset ---------------------------------------------------------

/** omega_e after `steps` steps of 1 ms at the start inputs but T_e. */
std::vector<double> engineSpeeds(Fmi2Instance& in, const UnpackedFmu& fmu, int steps, double te, int from = 0) {
    std::vector<double> w;
    for (int k = from; k < from + steps; ++k) {
        EXPECT_EQ(in.setReal("T_e", te), fmi2OK);
        EXPECT_EQ(fmu.lib->fmi2DoStep(in.c, k * 1e-3, 1e-3, fmi2True), fmi2OK);
        w.push_back(in.real("omega_e"));
    }
    return w;
}

TEST(FmuInstances, TwoAtOnceRunApart) {
    const UnpackedFmu& fmu = theFmu();
    std::vector<double> aloneA, aloneB;
    {
        Fmi2Instance a(fmu, "a");
        ASSERT_EQ(a.initialize({}), fmi2OK);
        aloneA = engineSpeeds(a, fmu, 40, 200);
    }
    {
        Fmi2Instance b(fmu, "b");
        ASSERT_EQ(b.initialize({{"T_e", 0}}), fmi2OK);
        aloneB = engineSpeeds(b, fmu, 40, 0);
    }
    Fmi2Instance a(fmu, "a"), b(fmu, "b");
    ASSERT_EQ(a.initialize({}), fmi2OK);
    ASSERT_EQ(b.initialize({{"T_e", 0}}), fmi2OK);
    std::vector<double> wa, wb;
    for (int k = 0; k < 40; ++k) {  // interleaved
        wa.push_back(engineSpeeds(a, fmu, 1, 200, k)[0]);
        wb.push_back(engineSpeeds(b, fmu, 1, 0, k)[0]);
    }
    EXPECT_EQ(wa, aloneA);
    EXPECT_EQ(wb, aloneB);
    EXPECT_GT(std::abs(wa.back() - wb.back()), 0.2) << "the two instances' engine torques differ";
}

TEST(FmuInstances, TheLoadTorqueInputActsOnTheWheels) {
    const UnpackedFmu& fmu = theFmu();
    Fmi2Instance a(fmu, "a"), b(fmu, "b");
    ASSERT_EQ(a.initialize({}), fmi2OK);
    ASSERT_EQ(b.initialize({}), fmi2OK);  // the same start: T_w = 20 N*m
    for (int k = 0; k < 20; ++k) {
        ASSERT_EQ(b.setReal("T_w", 2000), fmi2OK);
        ASSERT_EQ(fmu.lib->fmi2DoStep(a.c, k * 1e-3, 1e-3, fmi2True), fmi2OK);
        ASSERT_EQ(fmu.lib->fmi2DoStep(b.c, k * 1e-3, 1e-3, fmi2True), fmi2OK);
    }
    // 1980 N*m more load on Jw = 193 kg m^2 (plus the rest, through first gear) for 20 ms.
    const double dw = a.real("omega_w") - b.real("omega_w");
    EXPECT_GT(dw, 0.5 * 1980 / 193 * 0.02) << "T_w brakes the wheels";
    EXPECT_LT(dw, 1.01 * 1980 / 193 * 0.02) << "no more than the wheels alone would lose";
}

TEST(FmuInstances, TheCvodeDriverRunsInsideTheFmu) {
    // The CVODE driver and its private SUNDIALS are compiled into the FMU (fmu/CMakeLists.txt).
    const UnpackedFmu& fmu = theFmu();
    Fmi2Instance a(fmu, "cpodes"), b(fmu, "cvode");
    const fmi2ValueReference vr = fmu.vr("solver.integrator");
    const char* cvode = "cvode";
    ASSERT_EQ(fmu.lib->fmi2SetString(b.c, &vr, 1, &cvode), fmi2OK);
    ASSERT_EQ(a.initialize({}), fmi2OK);
    ASSERT_EQ(b.initialize({}), fmi2OK);
    const std::vector<double> wa = engineSpeeds(a, fmu, 20, 150), wb = engineSpeeds(b, fmu, 20, 150);
    fmi2String got = nullptr;
    ASSERT_EQ(fmu.lib->fmi2GetString(b.c, &vr, 1, &got), fmi2OK);
    EXPECT_STREQ(got, "cvode");
    EXPECT_NEAR(wb.back(), wa.back(), 0.01) << "the two integrators agree";
}

TEST(FmuInstances, StateAndResetReproduceTheRun) {
    const UnpackedFmu& fmu = theFmu();
    Fmi2Instance in(fmu, "state");
    ASSERT_EQ(in.initialize({}), fmi2OK);
    const std::vector<double> first = engineSpeeds(in, fmu, 20, 150);
    fmi2FMUstate saved = nullptr;
    ASSERT_EQ(fmu.lib->fmi2GetFMUstate(in.c, &saved), fmi2OK);
    const std::vector<double> on = engineSpeeds(in, fmu, 20, 150, 20);
    ASSERT_EQ(fmu.lib->fmi2SetFMUstate(in.c, saved), fmi2OK);
    EXPECT_EQ(engineSpeeds(in, fmu, 20, 150, 20), on) << "fmi2SetFMUstate goes back to the saved point";
    ASSERT_EQ(fmu.lib->fmi2FreeFMUstate(in.c, &saved), fmi2OK);
    ASSERT_EQ(fmu.lib->fmi2Reset(in.c), fmi2OK);
    ASSERT_EQ(in.initialize({}), fmi2OK);
    EXPECT_EQ(engineSpeeds(in, fmu, 20, 150), first) << "after fmi2Reset the run starts over";
}

// ---- bad calls ----------------------------------------------------------------------

TEST(FmuErrors, BadCallsReturnErrorWithALoggedMessage) {
    const UnpackedFmu& fmu = theFmu();
    {
        Fmi2Instance wrong(fmu, "guid", true, "{00000000-0000-0000-0000-000000000000}");
        EXPECT_EQ(wrong.c, nullptr);
        EXPECT_TRUE(wrong.logged("logStatusError", "GUID")) << "a wrong GUID is named";
    }
    Fmi2Instance in(fmu, "bad");
    ASSERT_NE(in.c, nullptr);
    EXPECT_EQ(fmu.lib->fmi2DoStep(in.c, 0, 1e-3, fmi2True), fmi2Error);
    EXPECT_TRUE(in.logged("logStatusError", "fmi2DoStep is not allowed")) << "fmi2DoStep before initialisation";
    ASSERT_EQ(in.initialize({}), fmi2OK) << "the instance survives a refused call";
    const fmi2ValueReference out = 100000;
    double v = 0;
    EXPECT_EQ(fmu.lib->fmi2GetReal(in.c, &out, 1, &v), fmi2Error);
    EXPECT_TRUE(in.logged("logStatusError", "value reference 100000 is out of range"));
    EXPECT_EQ(fmu.lib->fmi2SetReal(in.c, &out, 1, &v), fmi2Error);
    EXPECT_EQ(in.setReal("T_e", NAN), fmi2Error);
    EXPECT_TRUE(in.logged("logStatusError", "T_e = nan is not finite"));
    EXPECT_EQ(in.setReal("omega_e", 1), fmi2Error) << "an output is not set";
    EXPECT_EQ(in.setReal("drivetrain.Je", 0.2), fmi2Error) << "a fixed parameter after initialisation";
    EXPECT_TRUE(in.logged("logStatusError", "fixed parameter"));
    EXPECT_EQ(fmu.lib->fmi2DoStep(in.c, 0.5, 1e-3, fmi2True), fmi2Error) << "a step not from the FMU's time";
    EXPECT_EQ(fmu.lib->fmi2DoStep(in.c, 0, -1e-3, fmi2True), fmi2Error);
    EXPECT_EQ(fmu.lib->fmi2DoStep(in.c, 0, 1e-3, fmi2True), fmi2OK) << "and steps on after the errors";
    // canHandleVariableCommunicationStepSize: any step size, step by step.
    EXPECT_EQ(fmu.lib->fmi2DoStep(in.c, 1e-3, 0.25e-3, fmi2True), fmi2OK);
    EXPECT_EQ(fmu.lib->fmi2DoStep(in.c, 1.25e-3, 3e-3, fmi2True), fmi2OK);
    EXPECT_NEAR(in.real("omega_e"), 4020 * M_PI / 30, 5.0) << "a steady start stays near 4020 rpm";
    EXPECT_EQ(fmu.lib->fmi2DoStep(nullptr, 0, 1e-3, fmi2True), fmi2Error);
}

TEST(FmuErrors, ABrokenParameterRuleIsRefusedBeforeInitialisation) {
    const UnpackedFmu& fmu = theFmu();
    Fmi2Instance in(fmu, "rule");
    EXPECT_EQ(in.setReal("drivetrain.Je", -1), fmi2Error);
    EXPECT_TRUE(in.logged("logStatusError", "drivetrain.Je"));
    const fmi2ValueReference sc = fmu.vr("scenario");
    const char* text =
        "name: x\nduration: 1\ninitial: {engine_speed_rpm: 1000, gear: 1, clutch: locked}\n"
        "inputs: {T_cM: 100}\n";
    ASSERT_EQ(fmu.lib->fmi2SetString(in.c, &sc, 1, &text), fmi2OK);
    EXPECT_EQ(in.initialize({}), fmi2Error) << "a T_cM scenario has no clutch actuator for p_cp";
    EXPECT_TRUE(in.logged("logStatusError", "T_cM"));
}

}  // namespace
