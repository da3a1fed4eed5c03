/** @file
Rig: the interface every bench's unit (rigs/RigRegistry.h lists them) offers
its runner (studies/SubsystemReplay.h): its Plant, its initial state, its
signals and the description of its discrete mode for failure messages. */
#pragma once

#include "core/NonCopyable.h"
#include "core/Plant.h"
#include "core/Signal.h"
#include "rigs/RigRegistry.h"

#include <memory>
#include <string>
#include <vector>

namespace amt {

/** What a runner needs of a bench: build it (the constructor, Plant still
open for breakpoints), then makeInitialState() once, then integrate its
Plant sampling getSignals(). The signals refer to the bench: it is neither
copied nor moved. */
class Rig : private NonCopyable {
public:
    virtual ~Rig() = default;
    Plant& getPlant() { return *plant_; }
    const Plant& getPlant() const { return *plant_; }
    /** Finalizes the Plant and returns the bench's state at t = 0. */
    virtual SimTK::State makeInitialState() = 0;
    /** Output channels in MODEL.md §9 naming and SI units. */
    const std::vector<Signal>& getSignals() const { return signals_; }
    /** The discrete mode at s for a failure message; "?" if the bench names none. */
    virtual std::string describeMode(const SimTK::State& s) const { return "?"; }

protected:
    Rig() : plant_(std::make_unique<Plant>()) {}
    std::unique_ptr<Plant> plant_;  ///< the bench's one system, built first
    std::vector<Signal> signals_;   ///< filled by the bench's constructor
};

}  // namespace amt
