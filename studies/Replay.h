/** @file
Replay: a scenario driven by measured data (`amtsim simulate --inputs
DATA.csv`). The data file's input channels (T_e, p_cp, i_1, i_2 and T_w if
present; io/MeasuredData.h) become piecewise-linear tables through every
sample, replacing the scenario's tables of the same name; the scenario keeps
its initial state, parameters and (drivetrain-level runs) gear schedule; a
channel the sidecar marks `hold: true` (a sampled controller's command,
io/MeasuredData.h) holds each sample's value until the next instead (a
zero-order hold: steps at the samples where it changes); the
duration is the file's last sample time and the run samples the model at
exactly the file's sample times.

Rules (each an InputError naming the data file, one line):
- T_e must be in the file (the engine torque drives every manoeuvre);
- p_cp, i_1 and i_2 may be missing only if the scenario gives them (its
  table is kept; for the clutch, a T_cM or n_c table counts as given) — p_cp
  without currents is fine with a scenario that has i_1/i_2;
- the first sample must be at the scenario's start t = 0 (to 1e-9 s): the
  initial state is the scenario's and is defined there;
- at least two samples; the CSV rules of TraceCsv (strictly increasing time,
  finite numbers) and the unit rules of the sidecar apply.
The scenario's acceptance checks are dropped: they describe its own inputs.
A closed-loop scenario's controller is dropped too: the record holds the
commands it gave (studies/SensorModel.h), and the rank follows its shift
requests. */
#pragma once

#include "io/MeasuredData.h"
#include "io/Scenario.h"

#include <string>
#include <vector>

namespace amt {

/** A scenario set up to replay measured inputs. */
struct ReplaySetup {
    Scenario scenario;                 ///< the base scenario with the file's inputs
    std::vector<double> sampleTimes;   ///< the file's sample times [s]
    std::vector<std::string> imposed;  ///< input channels taken from the file
};

/** A record's input channel as the table its replay imposes: linear through
the samples, or, for a held channel, each value held until the next sample
where it changes, then a step to the new value (a ramp of kHoldStep [s]
ending at that sample, so the integrator stops at both ends of it). */
Table1D replayTable(const std::vector<double>& time, const MeasuredChannel& c);
constexpr double kHoldStep = 1e-9;  ///< [s], far below any record's sampling

/** Builds the replay of `data` on `base`. @throws InputError (see the file comment) */
ReplaySetup makeReplay(const Scenario& base, const MeasuredData& data);

}  // namespace amt
