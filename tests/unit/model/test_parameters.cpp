// Parameters: defaults (MODEL.md), registry, the element structs, validation.
#include "model/ElementParams.h"
#include "model/Parameters.h"

#include "support/ParameterTesting.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

using amt::InputError;
using amt::Parameters;
using amt::ParamInfo;
using amt::testing::contains;
using amt::testing::expectError;

namespace {

const std::vector<std::string> kExpectedKeys = {
    "drivetrain.Je",
    "drivetrain.Jc1",
    "drivetrain.Jc2",
    "drivetrain.Jg1",
    "drivetrain.Jg2",
    "drivetrain.Jw",
    "drivetrain.kec",
    "drivetrain.kcg",
    "drivetrain.kgw",
    "drivetrain.bec",
    "drivetrain.bcg",
    "drivetrain.bgw",
    "drivetrain.bg",
    "clutch.mu_c",
    "clutch.ns",
    "clutch.Rm",
    "clutch.TcM_table",
    "clutch.peak",
    "clutch.lock_margin",
    "clutch.mc1",
    "clutch.mc2",
    "clutch.Acp",
    "clutch.fc0",
    "clutch.kc",
    "clutch.fcb_coeffs",
    "clutch.fcb_table",
    "clutch.cr0",
    "clutch.cr1",
    "clutch.bc1_visc",
    "clutch.bc1_coulomb",
    "clutch.bc1_vsmooth",
    "clutch.bc2_visc",
    "clutch.xc1_max",
    "clutch.restitution",
    "clutch.capture_speed",
    "valve.mv",
    "valve.kv",
    "valve.fv0",
    "valve.ps",
    "valve.p0",
    "valve.kf",
    "valve.xvd",
    "valve.xvf",
    "valve.cd",
    "valve.cdb",
    "valve.no",
    "valve.Ac",
    "valve.Ac0",
    "valve.Vc0",
    "valve.Aoc",
    "valve.noc",
    "valve.cdoc",
    "valve.w",
    "valve.bv",
    "valve.xv_min",
    "valve.xv_max",
    "pipeline.lp",
    "pipeline.Ap",
    "pipeline.rp",
    "pipeline.beta_p",
    "pipeline.alpha_pf",
    "pipeline.beta_pf",
    "oil.rho",
    "oil.nu",
    "oil.beta",
    "oil.p_vapour",
    "actuator.V10",
    "actuator.V20",
    "actuator.V1i0",
    "actuator.V2i0",
    "actuator.A1",
    "actuator.A2",
    "actuator.A1i",
    "actuator.A2i",
    "actuator.Ap",
    "actuator.At",
    "actuator.Ati",
    "actuator.mp",
    "actuator.m1",
    "actuator.m2",
    "actuator.bvp",
    "actuator.bvk",
    "actuator.goa",
    "actuator.x1_min",
    "actuator.x2_max",
    "actuator.xD1",
    "actuator.xS1",
    "actuator.xS2",
    "actuator.xD2",
    "actuator.restitution",
    "actuator.capture_speed",
    "actuator.stop_stiffness",
    "actuator.stop_damping",
    "actuator.stop_law",
    "gearbox.r1",
    "gearbox.r2",
    "gearbox.r3",
    "gearbox.r4",
    "gearbox.r5",
    "gearbox.r6",
    "gearbox.kgD",
    "gearbox.kgS",
    "effects.backlash_lash",
    "effects.tyre_stiffness",
    "effects.tyre_damping",
    "effects.tyre_wheel_fraction",
    "effects.engine_delay",
    "effects.clutch_mu_slip_slope",
    "effects.oil_air_fraction",
    "effects.valve_deadtime",
    "effects.valve_hysteresis_width",
    "effects.seal_friction_force",
    "effects.sync_mu_factor",
    "effects.sensor_delay",
    "solver.integrator",
    "solver.accuracy",
    "solver.output_dt",
    "solver.max_step",
    "solver.event_tol",
    "solver.min_step",
    "solver.jacobian",
};

}  // namespace

// ---------------------------------------------------------------------------
// Defaults
// ---------------------------------------------------------------------------

TEST(ParametersDefaults, MatchModelMd) {
    const Parameters p = Parameters::defaults();
    EXPECT_DOUBLE_EQ(p.get("drivetrain.Je"), 0.159);
    EXPECT_DOUBLE_EQ(p.get("drivetrain.Jc1"), 0.0159);
    EXPECT_DOUBLE_EQ(p.get("drivetrain.Jw"), 193);
    EXPECT_DOUBLE_EQ(p.get("drivetrain.kec"), 32000);
    EXPECT_DOUBLE_EQ(p.get("drivetrain.kcg"), 3200);
    EXPECT_DOUBLE_EQ(p.get("drivetrain.bcg"), 4.0);
    EXPECT_DOUBLE_EQ(p.get("drivetrain.bg"), 0.012);
    EXPECT_DOUBLE_EQ(p.get("clutch.fc0"), 8000);
    EXPECT_DOUBLE_EQ(p.get("clutch.Acp"), 665e-6);
    EXPECT_DOUBLE_EQ(p.get("clutch.peak"), 1.0);
    EXPECT_DOUBLE_EQ(p.get("valve.fv0"), -3.33);
    EXPECT_DOUBLE_EQ(p.get("valve.ps"), 50e5);
    EXPECT_DOUBLE_EQ(p.get("valve.kf"), 9);
    EXPECT_DOUBLE_EQ(p.get("valve.w"), 3e-3);
    EXPECT_DOUBLE_EQ(p.get("valve.bv"), 30);
    EXPECT_DOUBLE_EQ(p.get("pipeline.Ap"), 3.16e-5);
    EXPECT_DOUBLE_EQ(p.get("pipeline.rp"), 3.175e-3);
    EXPECT_DOUBLE_EQ(p.get("oil.beta"), 600e6);
    EXPECT_DOUBLE_EQ(p.get("oil.p_vapour"), -0.99e5);
    EXPECT_DOUBLE_EQ(p.get("actuator.goa"), 3.6e-7);
    EXPECT_DOUBLE_EQ(p.get("actuator.x1_min"), -12.2e-3);
    EXPECT_DOUBLE_EQ(p.get("actuator.xS2"), 4.8e-3);
    EXPECT_DOUBLE_EQ(p.get("gearbox.r2"), 2.158);
    EXPECT_DOUBLE_EQ(p.get("gearbox.kgD"), 10);
    EXPECT_DOUBLE_EQ(p.get("solver.accuracy"), 1e-6);
    EXPECT_EQ(p.solver.integrator, "cpodes");
    EXPECT_EQ(p.solver.jacobian, "structured");
    EXPECT_EQ(p.clutch.fcb_coeffs, (std::vector<double>{6.0e5, -6.0e7, 2.5e9}));
    EXPECT_TRUE(p.clutch.TcM_table.empty());
    EXPECT_TRUE(p.clutch.fcb_table.empty());
    EXPECT_NO_THROW(p.validate());
}

TEST(ParametersDefaults, DerivedQuantities) {
    Parameters p;
    EXPECT_NEAR(p.clutchCapacity(8000), 576.0, 1e-9);  // MODEL.md §2
    EXPECT_GE(p.clutchCapacity(8000) / 451.0, 1.27);
    EXPECT_DOUBLE_EQ(p.clutchCapacity(0), 0.0);
    EXPECT_DOUBLE_EQ(p.clutchCapacity(-100), 0.0);
    EXPECT_NEAR(p.clutchSpringForce(10e-3), 2500.0, 1e-9);                   // MODEL.md §3: 2500 N at 10 mm
    EXPECT_NEAR(p.clutchSpringForce(10e-3) / p.clutch.Acp, 3.76e6, 0.01e6);  // 3.76 MPa
    EXPECT_NEAR(p.clutchLeverRatio(5e-3), 4.4, 1e-12);
    // Half line capacitance in the chamber, beta*C/2 ~ 1.28e-4 m^3 (MODEL.md §4.3).
    EXPECT_NEAR(p.oil.beta * p.pipelineCapacitance() / 2, 1.28e-4, 0.01e-4);
    // Valve dead zone i0 = (kv*xvf - fv0)/kf = 0.64 A (MODEL.md §4.1).
    EXPECT_NEAR((p.valve.kv * p.valve.xvf - p.valve.fv0) / p.valve.kf, 0.64, 0.005);
    // Inner radius consistent with the area: pi*rp^2 ~ Ap.
    EXPECT_NEAR(M_PI * p.pipeline.rp * p.pipeline.rp, p.pipeline.Ap, 0.01e-5);

    p.clutch.TcM_table = amt::Table1D({0, 8000}, {0, 400});
    EXPECT_DOUBLE_EQ(p.clutchCapacity(4000), 200);
    EXPECT_DOUBLE_EQ(p.clutchCapacity(20000), 400);  // clamped
    p.clutch.fcb_table = amt::Table1D({0, 0.01}, {0, 1000});
    EXPECT_DOUBLE_EQ(p.clutchSpringForce(0.005), 500);
}

TEST(ParametersDefaults, GearRatios) {
    const Parameters p;
    const double r[] = {3.286, 2.158, 1.609, 1.269, 1.034, 0.848};
    for (int g = 1; g <= 6; ++g) EXPECT_DOUBLE_EQ(p.gearRatio(g), r[g - 1]) << g;
    EXPECT_THROW(p.gearRatio(0), std::out_of_range);
    EXPECT_THROW(p.gearRatio(7), std::out_of_range);
    EXPECT_THROW(p.gearRatio(-1), std::out_of_range);
}

// ---------------------------------------------------------------------------
// Registry
// ---------------------------------------------------------------------------

TEST(ParametersRegistry, HoldsExactlyTheSpecifiedKeys) {
    std::set<std::string> keys;
    for (const ParamInfo& i : Parameters::registry()) {
        EXPECT_TRUE(keys.insert(i.key).second) << "duplicate " << i.key;
        EXPECT_FALSE(i.unit.empty()) << i.key;
        EXPECT_FALSE(i.doc.empty()) << i.key;
        EXPECT_EQ(Parameters::info(i.key), &i);
        const int accessors =
            (i.scalar != nullptr) + (i.table != nullptr) + (i.vector != nullptr) + (i.string != nullptr);
        EXPECT_EQ(accessors, 1) << i.key;
        for (char c : i.key) EXPECT_LT(static_cast<unsigned char>(c), 128u) << i.key;
    }
    EXPECT_EQ(keys, std::set<std::string>(kExpectedKeys.begin(), kExpectedKeys.end()));
    EXPECT_EQ(Parameters::info("drivetrain.nope"), nullptr);
}

TEST(ParametersRegistry, AccessorsBindTheRightMember) {
    Parameters p;
    for (const ParamInfo& i : Parameters::registry()) {
        if (i.type != ParamInfo::Type::Scalar) continue;
        Parameters q;
        i.scalar(q) = 12345.678;
        EXPECT_DOUBLE_EQ(q.get(i.key), 12345.678) << i.key;
        // exactly one field changed
        int changed = 0;
        for (const ParamInfo& j : Parameters::registry())
            if (j.type == ParamInfo::Type::Scalar && j.scalar(q) != j.scalar(p)) ++changed;
        EXPECT_EQ(changed, 1) << i.key;
    }
    EXPECT_EQ(&Parameters::info("drivetrain.kcg")->scalar(p), &p.drivetrain.kcg);
    EXPECT_EQ(&Parameters::info("actuator.Ap")->scalar(p), &p.actuator.Ap);
    EXPECT_EQ(&Parameters::info("pipeline.Ap")->scalar(p), &p.pipeline.Ap);
    EXPECT_EQ(&Parameters::info("clutch.TcM_table")->table(p), &p.clutch.TcM_table);
    EXPECT_EQ(&Parameters::info("clutch.fcb_coeffs")->vector(p), &p.clutch.fcb_coeffs);
    EXPECT_EQ(&Parameters::info("solver.integrator")->string(p), &p.solver.integrator);
}

TEST(ParametersRegistry, Sources) {
    using S = ParamInfo::Source;
    EXPECT_EQ(Parameters::info("drivetrain.Je")->source, S::Paper);
    EXPECT_EQ(Parameters::info("drivetrain.bcg")->source, S::Chosen);
    EXPECT_EQ(Parameters::info("clutch.fc0")->source, S::Chosen);
    EXPECT_EQ(Parameters::info("clutch.mc1")->source, S::Paper);
    EXPECT_EQ(Parameters::info("pipeline.rp")->source, S::Derived);
    EXPECT_EQ(Parameters::info("gearbox.r2")->source, S::Paper);
    EXPECT_EQ(Parameters::info("gearbox.r3")->source, S::Chosen);
    EXPECT_STREQ(ParamInfo::sourceName(S::Paper), "paper");
    EXPECT_STREQ(ParamInfo::sourceName(S::Chosen), "chosen");
    EXPECT_STREQ(ParamInfo::sourceName(S::Derived), "derived");
}

TEST(ParametersRegistry, GetRejectsUnknownAndNonScalarKeys) {
    const Parameters p;
    expectError([&] { p.get("drivetrain.kcgg"); }, "", 0, "drivetrain.kcgg", "did you mean 'drivetrain.kcg'");
    expectError([&] { p.get("clutch.TcM_table"); }, "", 0, "clutch.TcM_table", "table");
    expectError([&] { p.get("solver.integrator"); }, "", 0, "solver.integrator", "not a number");
}

TEST(ParametersRegistry, KeysAndSectionsInFileOrder) {
    EXPECT_EQ(Parameters::keys(), kExpectedKeys);
    const std::vector<std::string> sections{"drivetrain", "clutch",  "valve",   "pipeline", "oil",
                                            "actuator",   "gearbox", "effects", "solver"};
    EXPECT_EQ(Parameters::sections(), sections);
}

// ---------------------------------------------------------------------------
// The element structs (hydraulics, forces) and the registry
// ---------------------------------------------------------------------------

namespace {

// The registry's default of `key`, read through its accessor.
double registryDefault(const std::string& key) {
    const ParamInfo* i = Parameters::info(key);
    EXPECT_NE(i, nullptr) << key;
    return i ? i->scalarOf(Parameters{}) : std::nan("");
}

// The symbols of a list, in order.
#define AMT_SYMBOL(type, sym, ...) #sym,

std::vector<std::string> symbolsOf(const std::string& section) {
    std::vector<std::string> s;
    for (const ParamInfo& i : Parameters::registry())
        if (i.section() == section) s.push_back(i.symbol());
    return s;
}

}  // namespace

TEST(ParametersElements, ElementDefaultsAreTheRegistryDefaults) {
#define AMT_EXPECT_DEFAULT(type, sym, ...) EXPECT_EQ(element.sym, registryDefault(section + #sym)) << section << #sym;
#define AMT_EXPECT_DEFAULTS(Struct, sec, LIST) \
    {                                          \
        const amt::Struct element;             \
        const std::string section = sec;       \
        LIST(AMT_EXPECT_DEFAULT)               \
    }
    AMT_EXPECT_DEFAULTS(OilParams, "oil.", AMT_OIL_PARAMS)
    AMT_EXPECT_DEFAULTS(ValveParams, "valve.", AMT_VALVE_PARAMS)
    AMT_EXPECT_DEFAULTS(PipelineParams, "pipeline.", AMT_PIPELINE_PARAMS)
    AMT_EXPECT_DEFAULTS(ActuatorChambersParams, "actuator.", AMT_CHAMBER_GEOMETRY_PARAMS)
    AMT_EXPECT_DEFAULTS(ActuatorChambersParams, "actuator.", AMT_CHAMBER_ORIFICE_PARAMS)
    AMT_EXPECT_DEFAULTS(ChamberPressureForcesParams, "actuator.", AMT_CHAMBER_FORCE_AREA_PARAMS)
#undef AMT_EXPECT_DEFAULTS
#undef AMT_EXPECT_DEFAULT
    const amt::ActuatorChambersParams chambers;
    EXPECT_EQ(chambers.beta, registryDefault("oil.beta"));
    EXPECT_EQ(chambers.halfLineCapacitance, (std::array<double, 2>{{0, 0}}));  // no line: a blocked chamber
}

TEST(ParametersElements, ElementListsAreTheirSectionsInFileOrder) {
    EXPECT_EQ(symbolsOf("oil"), (std::vector<std::string>{AMT_OIL_PARAMS(AMT_SYMBOL)}));
    EXPECT_EQ(symbolsOf("valve"), (std::vector<std::string>{AMT_VALVE_PARAMS(AMT_SYMBOL)}));
    EXPECT_EQ(symbolsOf("pipeline"), (std::vector<std::string>{AMT_PIPELINE_PARAMS(AMT_SYMBOL)}));
    // The actuator section interleaves the chambers' and the force areas' lists with its own.
    const std::vector<std::string> actuator = symbolsOf("actuator");
    const std::vector<std::string> geometry{AMT_CHAMBER_GEOMETRY_PARAMS(AMT_SYMBOL)};
    const std::vector<std::string> areas{AMT_CHAMBER_FORCE_AREA_PARAMS(AMT_SYMBOL)};
    ASSERT_GE(actuator.size(), geometry.size() + areas.size());
    EXPECT_EQ(std::vector<std::string>(actuator.begin(), actuator.begin() + 8), geometry);
    EXPECT_EQ(std::vector<std::string>(actuator.begin() + 8, actuator.begin() + 11), areas);
    EXPECT_EQ(actuator[16], "goa");
}

TEST(ParametersElements, ChamberAndForceStructsCarryThePerturbedSet) {
    const Parameters p = amt::testing::perturbedSet();
    const amt::ActuatorChambersParams c = amt::actuatorChambersParams(p);
#define AMT_EXPECT_CARRIED(type, sym, ...)               \
    EXPECT_EQ(out.sym, p.get("actuator." #sym)) << #sym; \
    EXPECT_NE(out.sym, std::decay_t<decltype(out)>{}.sym) << #sym << " not perturbed";
#define AMT_EXPECT_ALL_CARRIED(value, LIST) \
    {                                       \
        const auto& out = value;            \
        LIST(AMT_EXPECT_CARRIED)            \
    }
    AMT_EXPECT_ALL_CARRIED(c, AMT_CHAMBER_GEOMETRY_PARAMS)
    AMT_EXPECT_ALL_CARRIED(c, AMT_CHAMBER_ORIFICE_PARAMS)
    AMT_EXPECT_ALL_CARRIED(amt::chamberPressureForcesParams(p.actuator), AMT_CHAMBER_FORCE_AREA_PARAMS)
#undef AMT_EXPECT_ALL_CARRIED
#undef AMT_EXPECT_CARRIED
    EXPECT_EQ(c.beta, p.oil.beta);
    EXPECT_NE(c.beta, amt::ActuatorChambersParams{}.beta);
    // C/2 = lp·Ap/(2 β_p) on both lines (MODEL.md §4.2).
    EXPECT_EQ(c.halfLineCapacitance[0], p.pipelineCapacitance() / 2.0);
    EXPECT_EQ(c.halfLineCapacitance[1], p.pipelineCapacitance() / 2.0);
    EXPECT_NE(p.pipelineCapacitance(), Parameters{}.pipelineCapacitance());
}

#undef AMT_SYMBOL

// ---------------------------------------------------------------------------
// Validation
// ---------------------------------------------------------------------------

TEST(ParametersErrors, ValidateChecksDirectEdits) {
    {
        Parameters p;
        p.drivetrain.Je = -1;
        expectError([&] { p.validate(); }, "", 0, "drivetrain.Je", "> 0");
    }
    {
        Parameters p;
        p.clutch.restitution = 2;
        expectError([&] { p.validate(); }, "", 0, "clutch.restitution", "[0, 1]");
    }
    {
        Parameters p;
        p.solver.integrator = "euler";
        expectError([&] { p.validate(); }, "", 0, "solver.integrator", "cvode|cpodes|rkmerson");
    }
    {
        Parameters p;
        p.solver.jacobian = "colored";
        expectError([&] { p.validate(); }, "", 0, "solver.jacobian", "structured|dense");
    }
    {
        Parameters p;
        p.actuator.xD1 = -0.02;
        try {
            p.validate();
            ADD_FAILURE() << "no error";
        } catch (const InputError& e) {
            EXPECT_TRUE(e.key() == "actuator.x1_min" || e.key() == "actuator.xD1") << e.what();
            EXPECT_TRUE(contains(e.rule(), "x1_min < xD1")) << e.what();
        }
    }
    {
        Parameters p;
        p.drivetrain.kcg = std::nan("");
        expectError([&] { p.validate(); }, "", 0, "drivetrain.kcg", "finite");
    }
    {
        Parameters p;
        p.clutch.fcb_coeffs.clear();
        expectError([&] { p.validate(); }, "", 0, "clutch.fcb_coeffs", "non-empty");
    }
}

TEST(ParametersErrors, SetScalarChecksOnlyItsOwnRule) {
    Parameters p;
    p.setScalar("effects.backlash_lash", 0.04);
    EXPECT_EQ(p.effects.backlash_lash, 0.04);
    p.setScalar("actuator.xD1", -13e-3);  // breaks the threshold chain: validate() tells
    EXPECT_EQ(p.actuator.xD1, -13e-3);
    EXPECT_THROW(p.validate(), InputError);
    const Parameters before = p;
    expectError([&] { p.setScalar("drivetrain.kcg", -1); }, "", 0, "drivetrain.kcg", "must be > 0, got -1");
    expectError([&] { p.setScalar("drivetrain.kcg", std::nan("")); }, "", 0, "drivetrain.kcg", "finite");
    expectError([&] { p.setScalar("drivetrain.kcgg", 1); }, "", 0, "drivetrain.kcgg", "did you mean 'drivetrain.kcg'");
    expectError([&] { p.setScalar("clutch.fcb_coeffs", 1); }, "", 0, "clutch.fcb_coeffs", "not a number");
    EXPECT_EQ(p.drivetrain.kcg, before.drivetrain.kcg);
}

TEST(InputErrorFormat, OmitsUnknownParts) {
    EXPECT_STREQ(InputError("f.yaml", 3, "a.b", "must be > 0").what(), "f.yaml:3: a.b: must be > 0");
    EXPECT_STREQ(InputError("f.yaml", 0, "a.b", "must be > 0").what(), "f.yaml: a.b: must be > 0");
    EXPECT_STREQ(InputError("f.yaml", -1, "", "syntax").what(), "f.yaml: syntax");
    EXPECT_STREQ(InputError("--set", 0, "a.b", "x").what(), "--set: a.b: x");
    EXPECT_STREQ(InputError("", 0, "a.b", "x").what(), "a.b: x");
    EXPECT_STREQ(InputError("f", 2, "k", "two\nlines").what(), "f:2: k: two lines");
    const InputError e("f.yaml", 7, "k", "r");
    EXPECT_EQ(e.file(), "f.yaml");
    EXPECT_EQ(e.line(), 7);
    EXPECT_EQ(e.key(), "k");
    EXPECT_EQ(e.rule(), "r");
}
