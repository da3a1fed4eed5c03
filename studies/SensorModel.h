/** @file
SensorModel: what a test rig or a vehicle data logger records of a run —
the paper's measured channels (MODEL.md §9) sampled every 5 ms (the paper's
rig), each with Gaussian noise, quantisation and the acquisition delay
effects.sensor_delay (MODEL.md §8), as `amtsim synth` writes them and
`amtsim effects --signatures` compares them.

The channels, their noise and quanta are control/Sensors.h's (the same
model a sampled controller reads through).

The inputs T_e, p_cp, i_1, i_2 are recorded as commanded — noise-free,
undelayed, straight from the scenario's tables, or from the held commands
cmd_<input> of a controller in the loop (control/ControlLoop.h) — because
they are what a replay (`simulate --inputs`) imposes: the rig logs its own
commands; a controller's are marked held (zero-order hold, sidecar `hold:
true`), so the replay steps them at the samples as the controller did. Every
other channel is the truth at t − sensor_delay (the initial value before the
start), plus noise, then quantised: y = q·round((x + σ·n)/q). The σ written
to the data sidecar is the total sqrt(σ² + q²/12). */
#pragma once

#include "control/Sensors.h"
#include "core/GaussianSource.h"
#include "core/Recorder.h"
#include "io/MeasuredData.h"
#include "io/Scenario.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace amt {

/** Noise scale of a measured channel [SI] and where it comes from: the data
sidecar's σ ("sidecar"), else the sensor model's total σ ("sensor model");
{0, ""} if neither knows it. */
struct ChannelNoise {
    double sigma = 0;
    std::string source;
};
ChannelNoise channelNoise(const MeasuredChannel& c);

/** Channel set of `--channels`: vehicle (MODEL.md §9: omega_e omega_g1 omega_w
x_c2 x_p i_1 i_2 p_cp T_e), bench (p_u1 p_u2 p_1 p_2 x_p and the currents
i_1 i_2; on the clutch dyno omega_e omega_c2 x_c2 p_cp; a bench records those
it has), all (every channel but omega_c2, whose sensor only the dyno has), or
a comma-separated list of sensorSpecs() channels. @throws InputError (origin `--channels`) for an unknown name */
std::vector<std::string> parseChannelSet(const std::string& option);

/** Sampling settings. */
struct SensorOptions {
    double sampleTime = 0.005;  ///< [s], the paper's rig
    double delay = 0;           ///< effects.sensor_delay [s]
    bool noise = false;         ///< add noise and quantise
    std::uint64_t seed = 0;     ///< noise seed
};

/** The times [s] the truth run must be sampled at to record `grid`:
the grid itself and each grid time − delay that is > 0 (sorted, unique). */
std::vector<double> truthSampleTimes(const std::vector<double>& grid, double delay);

/** The uniform grid 0, dt, 2dt, … up to `duration` [s]. */
std::vector<double> sampleGrid(double duration, double dt);

/** Truth signal lookup: name → value at time t [s] (linear between the truth
run's samples; t below the first sample gives the first). */
using TruthLookup = std::function<double(const std::string& channel, double t)>;

/** Lookup into a run's trace, linear between its samples and clamped at its
ends (exact at a sample time). `r` must outlive the lookup. */
TruthLookup traceLookup(const Recorder& r);

/** Records `channels` on the grid of `o`. Inputs come from `sc`'s tables,
the rest from `truth`. Deterministic for a seed. */
MeasuredData recordChannels(const std::vector<std::string>& channels, const std::vector<double>& grid,
                            const Scenario& sc, const TruthLookup& truth, const SensorOptions& o,
                            const std::string& origin, const std::string& source);

}  // namespace amt
