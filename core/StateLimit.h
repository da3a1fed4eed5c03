/** @file
StateLimit: a physical limit the state must never pass (for example a chamber
volume that must stay positive), watched by a witness function. When the run
reaches it the event is located and the run stops with an ImpossibleState
error naming the variable, its value and the rule; core/Simulation turns it
into a SimulationError carrying the time and the discrete mode. The limit
never changes the trajectory before that instant. */
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace SimTK {
class State;
}

namespace amt {

class Plant;

/** Thrown when the state passes a StateLimit. */
class ImpossibleState : public std::runtime_error {
public:
    ImpossibleState(double time, std::string variable, const std::string& what)
        : std::runtime_error(what), time_(time), variable_(std::move(variable)) {}
    /// Simulated time at which the limit was reached [s].
    double getTime() const { return time_; }
    /// The offending variable, e.g. "effective volume of chamber p_1".
    const std::string& getVariable() const { return variable_; }

private:
    double time_;
    std::string variable_;
};

struct StateLimitSpec {
    std::string variable;  ///< name in messages, e.g. "V_1'"
    std::string unit;      ///< SI unit of the value, e.g. "m^3"
    std::string rule;      ///< the law in words, e.g. "V10 + A1*x1 + beta*C/2 > 0"
    /** The limited quantity [unit] at a state realized to Position; the limit
    is reached when it falls to `floor`. */
    std::function<double(const SimTK::State&)> value;
    double floor = 0.0;
    /** Optional context appended to the message (e.g. the positions the value depends on). */
    std::function<std::string(const SimTK::State&)> context;
};

/** Adds the limit to the plant's system as a located event (falling through
`floor`). Call before the system's topology is realized. */
void addStateLimit(Plant& plant, StateLimitSpec spec);

}  // namespace amt
