// Prepare: every file's replay set-up, its outputs and σ_sensor, its nominal replay, phases and events.
#include "diagnosis/Stages_internal.h"

#include "core/InputError.h"
#include "core/ParallelFor.h"
#include "io/ParameterFile.h"
#include "studies/SensorModel.h"
#include "studies/SubsystemReplay.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

namespace amt {

namespace diagnosis_internal {

bool isBench(const Prepared& f) { return f.replay.scenario.rig.has_value(); }

namespace {

/** A bench has no automaton: its phases follow the commanded inputs (ShiftPhases::fromScenarioCommands). */
ShiftPhases benchPhases(const Prepared& f) {
    return ShiftPhases::fromScenarioCommands(f.replay.sampleTimes, {&f.file->base, &f.replay.scenario});
}

/** A file's replay set-up and its outputs: the measured channels with a known σ. */
void setUp(Prepared& f, const Parameters& p) {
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

}  // namespace

void checkInputs(const Parameters& p, const std::vector<DiagnosisFile>& train, const DiagnosisOptions& o) {
    if (train.empty()) throw InputError("--train", 0, "train", "at least one training file is needed");
    checkPerturbSpread(o.toleranceSpread, "--tolerance-spread");  // before any replay
    checkScreenSizes(o.screenSizes, "--screen-sizes");
    if (!(o.evidenceAlpha > 0 && o.evidenceAlpha <= 0.5))
        throw InputError("--evidence-alpha", 0, fmt::format("{}", o.evidenceAlpha), "must lie in (0, 0.5]");
    for (const std::string& e : o.exclude) findEffect(e, "--exclude");
    for (const std::string& e : o.evaluate) {
        Parameters q = p;
        applyEffectSpec(q, e, "--evaluate");
    }
}

std::vector<Prepared> prepareFiles(const Parameters& p, const std::vector<DiagnosisFile>& train,
                                   const std::vector<DiagnosisFile>& holdout, const DiagnosisOptions& o) {
    std::vector<const DiagnosisFile*> all;
    for (const DiagnosisFile& f : train) all.push_back(&f);
    for (const DiagnosisFile& f : holdout) all.push_back(&f);
    std::vector<Prepared> prep(all.size());
    for (std::size_t k = 0; k < all.size(); ++k) {
        Prepared& f = prep[k];
        f.file = all[k];
        f.role = k < train.size() ? "train" : "holdout";
        setUp(f, p);
    }
    say(o, fmt::format("replaying {} files through the nominal model", prep.size()));
    std::vector<std::string> errors(prep.size());
    parallelFor(int(prep.size()), o.threads, [&](int k) {
        Prepared& f = prep[std::size_t(k)];
        try {
            Replayed r = replayCached(f.params, f, o.cache.get());
            f.nominal = std::move(r.record);
            f.nominalTrace = std::move(r.trace);
            f.phases = isBench(f) ? benchPhases(f) : ShiftPhases::fromTrace(f.nominalTrace);
            f.phaseOf = f.phases.indexOf(f.file->data.time());
            if (!isBench(f)) {  // a bench runs no shift: x_p passing a synchro position is no synchro event
                f.nominalEvents = eventsOfRecord(f.nominal, f.params.actuator);
                auto sigmaOf = [&](const std::string& c) {
                    for (std::size_t m = 0; m < f.outputs.size(); ++m)
                        if (f.outputs[m] == c) return f.sigmaSensor[m];
                    return 0.0;
                };
                for (const auto& [name, e] : eventTimesOfRecord(f.file->data, f.params.actuator, sigmaOf)) {
                    f.measuredEvents[name] = e.t;
                    f.measuredEventSigma[name] = e.sigma;
                }
            }
        } catch (const std::exception& e) {
            errors[std::size_t(k)] = e.what();
        }
    });
    for (std::size_t k = 0; k < prep.size(); ++k)
        if (!errors[k].empty())
            throw InputError(prep[k].file->path, 0, "replay", "nominal replay failed: " + errors[k]);
    return prep;
}

FileSet splitRoles(std::vector<Prepared> all, std::vector<std::vector<Eigen::VectorXd>> tolDev, std::size_t numTrain) {
    FileSet s;
    s.train.assign(all.begin(), all.begin() + long(numTrain));
    s.hold.assign(all.begin() + long(numTrain), all.end());
    s.all = std::move(all);
    s.tolDev = std::move(tolDev);
    return s;
}

Nominal nominalOf(const FileSet& files) {
    Nominal n;
    for (const Prepared& f : files.train) n.trainZ.push_back(residuals(f, f.nominal));
    n.z0 = concat(n.trainZ);
    for (const Prepared& f : files.hold) n.holdZ.push_back(residuals(f, f.nominal));
    n.holdGap0 = files.hold.empty() ? rms(n.z0) : pooledRms(n.holdZ);
    return n;
}

}  // namespace diagnosis_internal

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

}  // namespace amt
