// The effects catalogue: every entry bound to a real parameter key with the
// same unit, defaults off, typical values inside the ranges, and the
// NAME:param=value spec parsed with one clear error per mistake.
#include "core/InputError.h"
#include "io/ParameterFile.h"
#include "model/Effects.h"

#include <gtest/gtest.h>

namespace {

std::string errorOf(const std::string& spec) {
    amt::Parameters p;
    try {
        amt::applyEffectSpec(p, spec);
    } catch (const amt::InputError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(EffectsCatalogue, EntriesMatchTheParameterRegistryAndDefaultOff) {
    const amt::Parameters p = amt::Parameters::defaults();
    ASSERT_GE(amt::effectCatalogue().size(), 10u);
    for (const amt::EffectInfo& e : amt::effectCatalogue()) {
        EXPECT_FALSE(amt::isEffectOn(p, e)) << e.name;
        EXPECT_FALSE(e.primary.empty()) << e.name;
        for (const amt::EffectParam& ep : e.params) {
            const amt::ParamInfo* info = amt::Parameters::info(ep.key);
            ASSERT_NE(info, nullptr) << ep.key;
            EXPECT_EQ(info->unit, ep.unit) << ep.key;
            EXPECT_EQ(p.get(ep.key), ep.off) << ep.key << ": the default must be off";
            EXPECT_LE(ep.min, ep.typical) << ep.key;
            EXPECT_LE(ep.typical, ep.max) << ep.key;
        }
    }
    EXPECT_TRUE(amt::activeEffects(p).empty());
}

TEST(EffectsCatalogue, SpecsSetParametersAndBareNamesUseTypicalValues) {
    amt::Parameters p;
    amt::applyEffectSpec(p, "tyre:stiffness=3e4,damping=150");
    EXPECT_DOUBLE_EQ(p.effects.tyre_stiffness, 3e4);
    EXPECT_DOUBLE_EQ(p.effects.tyre_damping, 150);
    amt::applyEffectSpec(p, "valve_deadtime");
    EXPECT_DOUBLE_EQ(p.effects.valve_deadtime, amt::findEffect("valve_deadtime").params[0].typical);
    EXPECT_EQ(amt::activeEffects(p), (std::vector<std::string>{"tyre", "valve_deadtime"}));
    amt::setEffectOff(p, amt::findEffect("tyre"));
    EXPECT_EQ(amt::activeEffects(p), (std::vector<std::string>{"valve_deadtime"}));
    EXPECT_EQ(p.effects.tyre_damping, 0);
}

TEST(EffectsCatalogue, BadSpecsAreOneClearLineAndLeaveParametersUnchanged) {
    EXPECT_NE(errorOf("backlsh:lash=0.1").find("backlsh: unknown effect (known: backlash"), std::string::npos);
    EXPECT_NE(errorOf("backlash:gap=0.1").find("backlash:gap: unknown parameter of backlash (has: lash)"),
              std::string::npos);
    EXPECT_NE(errorOf("backlash:lash").find("expected param=value"), std::string::npos);
    EXPECT_NE(errorOf("backlash:").find("expected NAME:param=value"), std::string::npos);
    EXPECT_NE(errorOf("backlash:lash=-1").find("must be >= 0"), std::string::npos);
    EXPECT_NE(errorOf("backlash:lash=nan").find("backlash:lash"), std::string::npos);
    EXPECT_NE(errorOf("sync_mu:factor=0").find("must be > 0"), std::string::npos);
    amt::Parameters p;
    EXPECT_THROW(amt::applyEffectSpec(p, "tyre:stiffness=3e4,damping=-1"), amt::InputError);
    EXPECT_EQ(p.effects.tyre_stiffness, 0) << "transactional";
}
