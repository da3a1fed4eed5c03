/** @file
SensorModel: what a test rig or a vehicle data logger records of a run —
the paper's measured channels (MODEL.md §9) sampled every 5 ms (the paper's
rig), each with Gaussian noise, quantisation and the acquisition delay
effects.sensor_delay (MODEL.md §8), as `amtsim synth` writes them and
`amtsim effects --signatures` compares them.

Channel figures (σ = noise standard deviation, q = quantum; SI):

| channel | σ | q | sensor |
|---|---|---|---|
| omega_e | 0.3 rad/s | 0.1 rad/s | crank toothed wheel, tooth period timed at 1 MHz |
| omega_g1, omega_c2 | 0.3 rad/s | 0.1 rad/s | main-shaft toothed wheel |
| omega_w | 0.1 rad/s | 0.05 rad/s | ABS wheel-speed sensors referred to the secondary shaft |
| x_c2 | 5 µm | 2.44 µm | plate LVDT, 12-bit ADC over 10 mm |
| x_p | 10 µm | 7.32 µm | piston LVDT, 12-bit ADC over ±15 mm |
| p_u1 p_u2 p_1 p_2 | 5 kPa | 2.44 kPa | 0–10 MPa transducers, 12-bit ADC |
| T_e i_1 i_2 p_cp | 0 | 0 | inputs: recorded as commanded |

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

#include "core/Recorder.h"
#include "io/MeasuredData.h"
#include "io/Scenario.h"

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace amt {

/** One recordable channel. */
struct SensorSpec {
    std::string channel;
    double sigma = 0;    ///< noise standard deviation [SI]
    double quantum = 0;  ///< quantisation step [SI]; 0 = none
    bool input = false;  ///< recorded as commanded (scenario table), noise-free and undelayed
    /** Total σ of the recorded value: sqrt(σ² + q²/12) [SI]. */
    double totalSigma() const;
};

/** Noise scale of a measured channel [SI] and where it comes from: the data
sidecar's σ ("sidecar"), else the sensor model's total σ ("sensor model");
{0, ""} if neither knows it. */
struct ChannelNoise {
    double sigma = 0;
    std::string source;
};
ChannelNoise channelNoise(const MeasuredChannel& c);

/** The channels a sensor model can record, in a fixed order. */
const std::vector<SensorSpec>& sensorSpecs();
/** The spec of `channel`, or nullptr. */
const SensorSpec* findSensor(const std::string& channel);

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

/** Standard normal draws from std::mt19937_64 with Box–Muller written out
(the engine's sequence is fixed by the C++ standard; std::normal_distribution's
is not, so the transformation stays here and every platform draws the same). */
class GaussianSource {
public:
    explicit GaussianSource(std::uint64_t seed);
    double uniform();  ///< in [0, 1)
    double normal();   ///< N(0, 1)

private:
    std::mt19937_64 engine_;
    bool spare_ = false;
    double spareValue_ = 0;
};

}  // namespace amt
