/** @file
Sensors: the measured channels of the vehicle and the rig (MODEL.md §9), each
with its sensor's Gaussian noise and quantisation — one model for what a
record holds (studies/SensorModel.h, `amtsim synth`) and for what a sampled
controller reads (control/ControlLoop.h, a scenario's `controller.sensors`).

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

A reading is y = q·round((x + σ·n)/q), n ~ N(0, 1), of the truth x at
t − delay. */
#pragma once

#include <cstdint>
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
    /** The reading of truth x [SI] with the standard normal draw n: x + σ·n,
    then rounded to the quantum if `quantise`. */
    double read(double x, double n, bool quantise) const;
};

/** The channels a sensor model can record, in a fixed order. */
const std::vector<SensorSpec>& sensorSpecs();
/** The spec of `channel`, or nullptr. */
const SensorSpec* findSensor(const std::string& channel);

/** The sensors between the plant and a sampled controller (a scenario's
`controller.sensors`): the controller reads each sensorSpecs() channel at
t − delay, with noise and quantisation if asked; other channels (the
automaton's states, table:<input>, time) reach it exact. */
struct ControllerSensors {
    double delay = 0;        ///< acquisition delay [s], >= 0
    bool quantise = false;   ///< round each reading to its sensor's quantum
    bool noise = false;      ///< add each sensor's Gaussian noise
    std::uint64_t seed = 0;  ///< noise seed
    bool any() const { return delay > 0 || quantise || noise; }
};

}  // namespace amt
