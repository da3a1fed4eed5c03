/** @file
AuxStateSubsystem: the Simbody subsystem that owns the model's auxiliary
continuous states (Z) and discrete mode variables.

Hydraulic pressures, spool states, pipeline modes and the energy-bookkeeping
integrals are Z states registered here as named blocks; clutch and gearbox modes
are integer discrete variables (Instance stage, so changing one invalidates the
constraint set as enabling/disabling a constraint does). Derivatives are
evaluated at this subsystem's Acceleration stage, i.e. after the matter
subsystem has computed accelerations and constraint multipliers. */
#pragma once

#include "core/SimbodyGuard.h"

#include <functional>
#include <string>
#include <vector>

namespace amt {

class AuxStateSubsystem;

/** Handle of a block of Z states registered with AuxStateSubsystem::addZBlock
(Simbody style): `block.get(s)` / `block.upd(s)` is the block's slice of the
state's Z, `size()` its length. A default-constructed handle names no block
(isValid() false; get/upd throw std::logic_error). get() returns a const view:
a non-const view of a const Z would throw on element access (Simbody checks). */
class ZBlock {
public:
    ZBlock() = default;
    bool isValid() const { return aux_ != nullptr; }
    int first() const { return first_; }  ///< index of the block's first state in the subsystem's Z
    int size() const { return size_; }
    const SimTK::VectorView get(const SimTK::State& s) const;
    SimTK::VectorView upd(SimTK::State& s) const;

private:
    friend class AuxStateSubsystem;
    ZBlock(const AuxStateSubsystem& aux, int first, int size) : aux_(&aux), first_(first), size_(size) {}
    const AuxStateSubsystem& aux() const;
    const AuxStateSubsystem* aux_ = nullptr;
    int first_ = 0;
    int size_ = 0;
};

/** Handle of a mode registered with AuxStateSubsystem::addMode, read and
written as T (an enum with int values, int or bool; stored as an int). Setting
it invalidates Instance stage and later. A default-constructed handle names no
mode (isValid() false; get/set throw std::logic_error). */
template <class T>
class Mode {
public:
    Mode() = default;
    bool isValid() const { return aux_ != nullptr; }
    int index() const { return index_; }  ///< the mode's number in its subsystem
    T get(const SimTK::State& s) const;
    void set(SimTK::State& s, T value) const;

private:
    friend class AuxStateSubsystem;
    Mode(const AuxStateSubsystem& aux, int index) : aux_(&aux), index_(index) {}
    const AuxStateSubsystem* aux_ = nullptr;
    int index_ = -1;
};

class AuxStateSubsystem : public SimTK::Subsystem {
public:
    /** Computes the time derivative of one Z block. `zdot` has the block's size
    and is the block's slice of the subsystem's ZDot. */
    using Derivative = std::function<void(const SimTK::State&, SimTK::VectorView zdot)>;

    /** Creates the subsystem and adopts it into `system`. */
    explicit AuxStateSubsystem(SimTK::MultibodySystem& system);

    /** Registers a block of Z states (before realizeTopology, else
    std::logic_error). `scale` is the typical magnitude of each state (e.g.
    1e6 Pa for a pressure); its inverse becomes the integrator's error weight.
    Blocks take consecutive ranges of this subsystem's Z in registration order. */
    ZBlock addZBlock(const std::string& name, const SimTK::Vector& initial, const SimTK::Vector& scale,
                     Derivative derivative);

    /** Registers a mode, an integer discrete variable of Instance stage, with
    its initial value (before realizeTopology, else std::logic_error); the
    handle reads and writes it as T. */
    template <class T>
    Mode<T> addMode(const std::string& name, T initial) {
        return Mode<T>(*this, addModeValue(name, static_cast<int>(initial)));
    }

    /** Untyped access to mode `index` (0 .. getNumModes() − 1, else
    std::out_of_range), for code that walks every mode; elements use their
    Mode handles. Setting invalidates Instance stage and later. */
    int getModeValue(const SimTK::State& s, int index) const;
    void setModeValue(SimTK::State& s, int index, int value) const;
    int getNumModes() const;
    const std::string& getModeName(int index) const;

    /** Writes each Z state's error weight 1/scale into `s` (call after
    realizeModel; the integrator copies them). */
    void applyZWeights(SimTK::State& s) const;

    int getNumZ() const;
    const std::string& getZName(int i) const;

    /** Whether a subsystem of a System is one of these, and the handle as
    one (Simbody's handle idiom: a handle holds nothing but its Guts). */
    static bool isInstanceOf(const SimTK::Subsystem& s);
    static const AuxStateSubsystem& downcast(const SimTK::Subsystem& s);

    class Guts;

private:
    int addModeValue(const std::string& name, int initial);
    void requireOpen(const std::string& what) const;
    int checkMode(int mode) const;
    const Guts& getGuts() const;
    Guts& updGuts();
};

/** Throws std::logic_error for a handle that names nothing. */
[[noreturn]] void throwInvalidHandle(const char* kind);

template <class T>
T Mode<T>::get(const SimTK::State& s) const {
    if (!aux_) throwInvalidHandle("mode");
    return static_cast<T>(aux_->getModeValue(s, index_));
}

template <class T>
void Mode<T>::set(SimTK::State& s, T value) const {
    if (!aux_) throwInvalidHandle("mode");
    aux_->setModeValue(s, index_, static_cast<int>(value));
}

}  // namespace amt
