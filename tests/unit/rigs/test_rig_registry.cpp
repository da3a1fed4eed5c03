// The rig registry (rigs/RigRegistry.h) against the rigs: every RigKind has one entry
// with a unique name that `model:` parses back; a scenario with exactly the
// inputs the entry lists runs on its rig, and one missing a required input
// is refused naming it.
#include "core/InputError.h"
#include "io/Scenario.h"
#include "rigs/RigRegistry.h"
#include "studies/SubsystemReplay.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

using namespace amt;

namespace {

const RigKind kLast = RigKind::ClutchDyno;  // the enum's last value

/** A short run of rig `r` with `inputs` (each a constant) of the registry's. */
std::string benchScenario(const RigInfo& r, const std::vector<std::string>& inputs) {
    std::string yaml = std::string("model: ") + r.name + "\nduration: 0.01\noutput_dt: 0.005\n";
    if (r.kind == RigKind::ClutchDyno) yaml += "initial: {omega_e: 100}\n";
    yaml += "inputs: {";
    for (std::size_t k = 0; k < inputs.size(); ++k)
        yaml += (k ? ", " : "") + inputs[k] + ": " + (inputs[k][0] == 'i' ? "0.5" : "1.0e5");
    return yaml + "}\n";
}

/** The key of the InputError a run of the scenario raises ("" if none). */
std::string refusedKey(const std::string& yaml) {
    try {
        runModelScenario(Parameters::defaults(), Scenario::loadString(yaml, "rig.yaml"));
    } catch (const InputError& e) {
        return e.key();
    }
    return "";
}

}  // namespace

TEST(RigRegistry, EveryRigHasOneEntryWhoseNameParsesBack) {
    const std::vector<RigInfo>& reg = rigRegistry();
    ASSERT_EQ(reg.size(), std::size_t(kLast) + 1);
    std::set<std::string> names;
    for (int k = 0; k <= int(kLast); ++k) {
        const RigKind kind = RigKind(k);
        const RigInfo& r = rigInfo(kind);
        EXPECT_EQ(r.kind, kind);
        EXPECT_EQ(reg[std::size_t(k)].kind, kind) << "the registry is in RigKind order";
        EXPECT_TRUE(names.insert(r.name).second) << "name given twice: " << r.name;
        EXPECT_FALSE(r.inputs.empty()) << r.name;
        EXPECT_NE(std::string(r.needs), "") << r.name;
        EXPECT_NE(std::string(r.description), "") << r.name;
        EXPECT_EQ(findRig(r.name), &r);
        EXPECT_EQ(std::string(modelName(kind)), r.name);
        const Scenario sc = Scenario::loadString(benchScenario(r, r.inputs), "rig.yaml");
        ASSERT_TRUE(sc.rig.has_value()) << r.name;
        EXPECT_EQ(*sc.rig, kind);
        EXPECT_EQ(std::string(sc.modelName()), r.name);
    }
    // The driveline: the default, first of the known names, no rig.
    const std::vector<std::string>& models = modelNames();
    ASSERT_EQ(models.size(), reg.size() + 1);
    EXPECT_EQ(models.front(), modelName(std::nullopt));
    EXPECT_EQ(findRig(models.front()), nullptr);
    EXPECT_FALSE(names.count(models.front()));
    for (std::size_t k = 0; k < reg.size(); ++k) EXPECT_EQ(models[k + 1], reg[k].name);
    EXPECT_EQ(Scenario::knownModels(), models);
    const Scenario dl = Scenario::loadString(
        "model: " + models.front() + "\nduration: 0.1\ninitial: {engine_speed_rpm: 3000, gear: 1, clutch: locked}\n",
        "dl.yaml");
    EXPECT_FALSE(dl.rig.has_value());
    EXPECT_EQ(std::string(rigSubsystemName(rigInfo(RigKind::ClutchDyno).subsystem)), "clutch");
    EXPECT_EQ(std::string(rigSubsystemName(rigInfo(RigKind::ValveBench).subsystem)), "gearbox");
}

TEST(RigRegistry, ListedInputsAreWhatTheRigRequires) {
    for (const RigInfo& r : rigRegistry()) {
        SCOPED_TRACE(r.name);
        EXPECT_EQ(refusedKey(benchScenario(r, r.inputs)), "") << "runs with exactly its inputs";
        if (r.anyInput) {  // any one of them suffices; none is refused naming the first
            for (const std::string& only : r.inputs) EXPECT_EQ(refusedKey(benchScenario(r, {only})), "") << only;
            EXPECT_EQ(refusedKey(benchScenario(r, {})), "inputs." + r.inputs.front());
            continue;
        }
        for (const std::string& missing : r.inputs) {
            std::vector<std::string> rest;
            std::copy_if(r.inputs.begin(), r.inputs.end(), std::back_inserter(rest),
                         [&](const std::string& n) { return n != missing; });
            EXPECT_EQ(refusedKey(benchScenario(r, rest)), "inputs." + missing);
        }
    }
}
