#include "core/AuxStateSubsystem.h"
#include "core/SimTKUsing.h"

#include <stdexcept>

namespace amt {

class AuxStateSubsystem::Guts : public Subsystem::Guts {
public:
    struct Block {
        std::string name;
        Vector initial, scale;
        Derivative derivative;
        int first = 0;
    };
    struct Mode {
        std::string name;
        int initial = 0;
    };

    Guts() : Subsystem::Guts("AuxStateSubsystem", "1.0") {}
    Guts* cloneImpl() const override { return new Guts(*this); }

    int realizeSubsystemTopologyImpl(State& s) const override {
        Vector z(nz_);
        for (const Block& b : blocks_)
            for (int i = 0; i < b.initial.size(); ++i) z[b.first + i] = b.initial[i];
        if (nz_ > 0) allocateZ(s, z);
        // Discrete variables are numbered per subsystem in allocation order, so
        // mode i lives at DiscreteVariableIndex(i).
        for (std::size_t i = 0; i < modes_.size(); ++i) {
            const DiscreteVariableIndex dv =
                allocateDiscreteVariable(s, Stage::Instance, new Value<int>(modes_[i].initial));
            if (dv != DiscreteVariableIndex(int(i)))
                throw std::logic_error("AuxStateSubsystem: unexpected discrete variable index");
        }
        return 0;
    }

    int realizeSubsystemAccelerationImpl(const State& s) const override {
        if (nz_ == 0) return 0;
        Vector& zdot = updZDot(s);
        for (const Block& b : blocks_) {
            const int n = b.initial.size();
            b.derivative(s, zdot(b.first, n));
        }
        return 0;
    }

    std::vector<Block> blocks_;
    std::vector<Mode> modes_;
    std::vector<std::string> znames_;
    int nz_ = 0;
};

AuxStateSubsystem::AuxStateSubsystem(MultibodySystem& system) {
    adoptSubsystemGuts(new Guts());
    system.adoptSubsystem(*this);
}

const AuxStateSubsystem::Guts& AuxStateSubsystem::getGuts() const {
    return static_cast<const Guts&>(getSubsystemGuts());
}
AuxStateSubsystem::Guts& AuxStateSubsystem::updGuts() { return static_cast<Guts&>(updSubsystemGuts()); }

void throwInvalidHandle(const char* kind) {
    throw std::logic_error(std::string("AuxStateSubsystem: the ") + kind +
                           " handle names nothing (default-constructed)");
}

const AuxStateSubsystem& ZBlock::aux() const {
    if (!aux_) throwInvalidHandle("Z block");
    return *aux_;
}

const VectorView ZBlock::get(const State& s) const { return aux().getZ(s)(first_, size_); }
VectorView ZBlock::upd(State& s) const { return aux().updZ(s)(first_, size_); }

void AuxStateSubsystem::requireOpen(const std::string& what) const {
    if (subsystemTopologyHasBeenRealized())
        throw std::logic_error("AuxStateSubsystem: " + what + " registered after realizeTopology");
}

ZBlock AuxStateSubsystem::addZBlock(const std::string& name, const Vector& initial, const Vector& scale,
                                    Derivative derivative) {
    requireOpen("Z block '" + name + "'");
    if (initial.size() != scale.size())
        throw std::invalid_argument("AuxStateSubsystem: block '" + name + "': scale size mismatch");
    for (int i = 0; i < scale.size(); ++i)
        if (!(scale[i] > 0)) throw std::invalid_argument("AuxStateSubsystem: block '" + name + "': scale must be > 0");
    Guts& g = updGuts();
    Guts::Block b{name, initial, scale, std::move(derivative), g.nz_};
    g.nz_ += initial.size();
    for (int i = 0; i < initial.size(); ++i)
        g.znames_.push_back(initial.size() == 1 ? name : name + "[" + std::to_string(i) + "]");
    g.blocks_.push_back(std::move(b));
    g.invalidateSubsystemTopologyCache();
    return ZBlock(*this, g.blocks_.back().first, initial.size());
}

int AuxStateSubsystem::addModeValue(const std::string& name, int initial) {
    requireOpen("mode '" + name + "'");
    Guts& g = updGuts();
    g.modes_.push_back({name, initial});
    g.invalidateSubsystemTopologyCache();
    return int(g.modes_.size()) - 1;
}

int AuxStateSubsystem::checkMode(int mode) const {
    if (mode < 0 || mode >= int(getGuts().modes_.size()))
        throw std::out_of_range("AuxStateSubsystem: no mode " + std::to_string(mode));
    return mode;
}

int AuxStateSubsystem::getModeValue(const State& s, int mode) const {
    return Value<int>::downcast(getDiscreteVariable(s, DiscreteVariableIndex(checkMode(mode))));
}

void AuxStateSubsystem::setModeValue(State& s, int mode, int value) const {
    Value<int>::updDowncast(updDiscreteVariable(s, DiscreteVariableIndex(checkMode(mode)))) = value;
}

int AuxStateSubsystem::getNumModes() const { return int(getGuts().modes_.size()); }
const std::string& AuxStateSubsystem::getModeName(int mode) const { return getGuts().modes_[checkMode(mode)].name; }

void AuxStateSubsystem::applyZWeights(State& s) const {
    const Guts& g = getGuts();
    if (g.nz_ == 0) return;
    Vector& w = s.updZWeights(getMySubsystemIndex());
    for (const Guts::Block& b : g.blocks_)
        for (int i = 0; i < b.scale.size(); ++i) w[b.first + i] = 1.0 / b.scale[i];
}

int AuxStateSubsystem::getNumZ() const { return getGuts().nz_; }
const std::string& AuxStateSubsystem::getZName(int i) const { return getGuts().znames_.at(i); }

bool AuxStateSubsystem::isInstanceOf(const Subsystem& s) {
    return dynamic_cast<const Guts*>(&s.getSubsystemGuts()) != nullptr;
}

const AuxStateSubsystem& AuxStateSubsystem::downcast(const Subsystem& s) {
    SimTK_ASSERT_ALWAYS(isInstanceOf(s), "AuxStateSubsystem::downcast(): not an AuxStateSubsystem");
    return static_cast<const AuxStateSubsystem&>(s);
}

}  // namespace amt
