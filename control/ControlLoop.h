/** @file
ControlLoop: a Controller sampled by the plant at a fixed period with
zero-order-hold outputs, on Simbody's own event machinery — a scheduled event
handler at the sample times t_k = k·T and a discrete state variable that holds
the sample count, the controller's state, its commands and the commands as the
plant's actuators see them. Nothing runs outside the integrator's events, so
any driver that honours the system's scheduled events
(calcTimeOfNextScheduledEvent / handleEvents) runs it unchanged, and a run is
deterministic.

The input effects of the parameters act on the held commands as they do on
tables (MODEL.md §8): T_e reaches the engine effects.engine_delay later, a
valve current effects.valve_deadtime later and through the play of
effects.valve_hysteresis_width; a delayed value takes effect at its own
scheduled event. Measured channels are the plant's signals at the sample
instant; a channel named `table:<input>` reads the scenario's table
of that input (e.g. the driver's torque demand T_e), `time` the time.

Through sensors (Options::sensors, control/Sensors.h) a channel of the sensor
model is read as its sensor gives it: the truth at t_k − delay (the initial
value before the start), plus its noise (one seeded source per sample,
streamSeed(seed, k): the draws depend on nothing else), rounded to its
quantum. A delay that is not a multiple of the period takes its own scheduled
event per sample, at t_k − delay, whose values wait in the discrete state.

Trace: cmd_<command> (the held output, e.g. cmd_T_e) for each command written
and ctrl_mode (the controller's mode, with its name). */
#pragma once

#include "control/Controller.h"
#include "control/Sensors.h"
#include "core/NonCopyable.h"
#include "core/Signal.h"
#include "model/Driveline.h"

#include <memory>
#include <vector>

namespace amt {

class ControlLoop : private NonCopyable {
public:
    struct Options {
        double period = 1e-3;       ///< sample period T [s], > 0
        ControllerSensors sensors;  ///< what the controller reads through (none by default)
    };
    /** Attaches `controller` to `d` (from Driveline's Attach callback): the
    commands it writes replace their tables. @throws std::invalid_argument for
    a channel the driveline does not record or a command its topology lacks */
    ControlLoop(Driveline& d, const Controller& controller, const Options& o);
    ~ControlLoop();

    /** The first sample, at the state's time (after makeInitialState): runs
    the controller on the initial state and holds its outputs. */
    void start(SimTK::State& s) const;

    /** Held command j (outputs() order) [SI]; acting: after the input effects. */
    double getCommand(const SimTK::State& s, int j) const;
    double getActing(const SimTK::State& s, int j) const;
    int getMode(const SimTK::State& s) const;
    long getSampleCount(const SimTK::State& s) const;
    double getPeriod() const { return opt_.period; }

    class Guts;

private:
    class Store;
    class Sampler;
    void sample(SimTK::State& s) const;
    void applyDue(SimTK::State& s) const;
    void measureDue(SimTK::State& s) const;
    double nextMeasurement(const SimTK::Vector& v) const;
    /// The store index of input i's measurement j in the ring.
    int measureSlot(long j, std::size_t i) const {
        return measureAt_ + 1 + int(j % measureRing_) * numDelayed_ + delayed_[i];
    }
    double nextEventTime(const SimTK::State& s, bool includeCurrent) const;

    Driveline& d_;
    const Controller& c_;
    Options opt_;
    std::vector<Signal> measured_;           // inputs() as signals of the state
    std::vector<double> delay_;              // per output [s]
    std::vector<double> play_;               // per output: play width [SI]
    std::vector<int> ring_;                  // per output: samples kept for the delay
    std::vector<int> ringAt_;                // per output: index of its ring in the store
    std::vector<const SensorSpec*> sensor_;  // per input: its sensor, or nullptr (read exact)
    std::vector<int> delayed_;               // per input: its column in the measurement ring, or -1
    int measureRing_ = 0;                    // samples kept of the delayed measurements (0: no delay)
    int measureAt_ = 0;                      // index of the last measurement's count, its ring after it
    int numDelayed_ = 0;                     // inputs read through the delay (the ring's row length)
    int nx_ = 0, nu_ = 0, size_ = 0;
    std::unique_ptr<Store> store_;  // a handle; the system owns its guts
};

}  // namespace amt
