#include "control/ControlLoop.h"

#include "core/GaussianSource.h"
#include "core/SimTKUsing.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace amt {

namespace {
// Layout of the loop's discrete variable (one Vector): the sample count k,
// the mode, the start time t0, then x (nx), the held commands (nu), the
// acting commands (nu), one ring of past commands per delayed output and,
// with a sensor delay, the count j of the last measurement (taken at
// t0 + j·T − delay) and the ring of measurements (one row per sample).
constexpr int kK = 0, kMode = 1, kT0 = 2, kX = 3;
constexpr double kTimeTol = 1e-12;  // [s] an event at a sample time is that sample
}  // namespace

/** The subsystem that owns the loop's discrete variable (Stage::Time: a
change of a held command invalidates every force that reads it). The system
owns it; the loop reaches its variable through the state by index. */
class ControlLoop::Store {
public:
    Store(MultibodySystem& system, Vector initial) {
        Subsystem handle;
        handle.adoptSubsystemGuts(new Guts(std::move(initial)));
        subsystem_ = system.adoptSubsystem(handle);
    }
    const Vector& get(const State& s) const {
        return Value<Vector>::downcast(s.getDiscreteVariable(subsystem_, DiscreteVariableIndex(0)));
    }
    Vector& upd(State& s) const {
        return Value<Vector>::updDowncast(s.updDiscreteVariable(subsystem_, DiscreteVariableIndex(0)));
    }

private:
    class Guts : public Subsystem::Guts {
    public:
        explicit Guts(Vector initial) : Subsystem::Guts("ControlLoop", "1.0"), initial_(std::move(initial)) {}
        Guts* cloneImpl() const override { return new Guts(*this); }
        int realizeSubsystemTopologyImpl(State& s) const override {
            // The subsystem's first (only) discrete variable: index 0.
            allocateDiscreteVariable(s, Stage::Time, new Value<Vector>(initial_));
            return 0;
        }
        Vector initial_;
    };
    SimTK::SubsystemIndex subsystem_;
};

/** The scheduled event of the loop: the next sample time t0 + (k+1)·T, or
an earlier time at which a delayed command takes effect. */
class ControlLoop::Sampler : public ScheduledEventHandler {
public:
    explicit Sampler(const ControlLoop& loop) : loop_(loop) {}
    Real getNextEventTime(const State& s, bool includeCurrentTime) const override {
        return loop_.nextEventTime(s, includeCurrentTime);
    }
    void handleEvent(State& s, Real, bool&) const override {
        const Vector& v = loop_.store_->get(s);
        const double tNext = v[kT0] + (v[kK] + 1) * loop_.opt_.period;
        loop_.measureDue(s);
        if (s.getTime() >= tNext - kTimeTol) loop_.sample(s);
        loop_.applyDue(s);
    }

private:
    const ControlLoop& loop_;
};

ControlLoop::ControlLoop(Driveline& d, const Controller& c, const Options& o) : d_(d), c_(c), opt_(o) {
    if (!(opt_.period > 0) || !std::isfinite(opt_.period))
        throw std::invalid_argument("ControlLoop: the period must be > 0 s");
    const DrivelineConfig& cfg = d.getConfig();
    // Measured channels: the driveline's signals, `time` and `table:<input>`.
    for (const std::string& name : c.inputs()) {
        if (name == "time") {
            measured_.push_back({name, "s", [](const State& s) { return s.getTime(); }});
            continue;
        }
        if (name.rfind("table:", 0) == 0) {
            const std::string in = name.substr(6);
            const Table1D* t = in == "T_e"    ? &cfg.engineTorque
                               : in == "T_w"  ? &cfg.loadTorque
                               : in == "p_cp" ? &cfg.clutchInput
                               : in == "i_1"  ? &cfg.current1
                               : in == "i_2"  ? &cfg.current2
                               : in == "rank" ? &cfg.rank
                                              : nullptr;
            if (!t) throw std::invalid_argument("ControlLoop: no input table '" + in + "'");
            measured_.push_back({name, "-", [t](const State& s) { return t->empty() ? 0.0 : (*t)(s.getTime()); }});
            continue;
        }
        const auto& sig = d.getSignals();
        const auto it = std::find_if(sig.begin(), sig.end(), [&](const Signal& g) { return g.name == name; });
        if (it == sig.end())
            throw std::invalid_argument("ControlLoop: the driveline records no channel '" + name + "'");
        measured_.push_back(*it);
    }
    // The sensors between the plant and the controller: the sensor model's channels.
    const ControllerSensors& sn = opt_.sensors;
    if (!(sn.delay >= 0) || !std::isfinite(sn.delay))
        throw std::invalid_argument("ControlLoop: the sensor delay must be >= 0 s");
    for (const std::string& name : c.inputs()) {
        const SensorSpec* spec = sn.any() ? findSensor(name) : nullptr;
        sensor_.push_back(spec && !spec->input ? spec : nullptr);
        delayed_.push_back(sensor_.back() && sn.delay > 0 ? numDelayed_++ : -1);
    }
    // Measurements that may still wait for their sample: those within the delay.
    if (numDelayed_ > 0) measureRing_ = int(std::floor(sn.delay / opt_.period)) + 2;
    nx_ = c.numStates();
    nu_ = int(c.outputs().size());
    const EffectsParams& fx = d.getParameters().effects;
    int size = kX + nx_ + 2 * nu_;
    for (const Command cmd : c.outputs()) {
        const bool valve = cmd == Command::Current1 || cmd == Command::Current2;
        const double delay = cmd == Command::EngineTorque ? fx.engine_delay : valve ? fx.valve_deadtime : 0.0;
        delay_.push_back(delay);
        play_.push_back(valve ? fx.valve_hysteresis_width : 0.0);
        // Samples whose command may still be pending: those within the delay.
        const int ring = delay > 0 ? int(std::floor(delay / opt_.period)) + 2 : 0;
        ring_.push_back(ring);
        ringAt_.push_back(size);
        size += ring;
    }
    measureAt_ = size;
    if (measureRing_ > 0) size += 1 + measureRing_ * numDelayed_;
    size_ = size;
    Vector v(size_, 0.0);
    std::vector<double> x(std::max(nx_, 1)), u(std::max(nu_, 1));
    c.initialize(x.data(), u.data());
    for (int i = 0; i < nx_; ++i) v[kX + i] = x[i];
    v[kMode] = c.mode(x.data());
    for (int j = 0; j < nu_; ++j) {
        // Before the first sample takes effect: the table's value at t = 0 if
        // the scenario gives one (the plant was settled on it), else u0.
        const Command cmd = c.outputs()[j];
        const Table1D* t = cmd == Command::EngineTorque     ? &cfg.engineTorque
                           : cmd == Command::ClutchPressure ? &cfg.clutchInput
                           : cmd == Command::Current1       ? &cfg.current1
                           : cmd == Command::Current2       ? &cfg.current2
                                                            : &cfg.rank;
        v[kX + nx_ + j] = u[j];
        v[kX + nx_ + nu_ + j] = t->empty() ? u[j] : (*t)(0.0);
        for (int r = 0; r < ring_[j]; ++r) v[ringAt_[j] + r] = u[j];
    }
    store_ = std::make_unique<Store>(d.updPlant().updSystem(), v);  // the system adopts its guts
    for (int j = 0; j < nu_; ++j) {
        const Store* store = store_.get();
        const int at = kX + nx_ + nu_ + j;
        d.setCommand(c.outputs()[j], [store, at](const State& s) { return store->get(s)[at]; });
        d.addSignal({std::string("cmd_") + commandName(c.outputs()[j]), commandUnit(c.outputs()[j]),
                     [this, j](const State& s) { return getCommand(s, j); }});
    }
    d.addSignal({"ctrl_mode", "-", [this](const State& s) { return double(getMode(s)); },
                 [this](const State& s) { return c_.modeName(getMode(s)); }});
    d.updPlant().updSystem().addEventHandler(new Sampler(*this));
}

ControlLoop::~ControlLoop() = default;

double ControlLoop::getCommand(const State& s, int j) const { return store_->get(s)[kX + nx_ + j]; }
double ControlLoop::getActing(const State& s, int j) const { return store_->get(s)[kX + nx_ + nu_ + j]; }
int ControlLoop::getMode(const State& s) const { return int(store_->get(s)[kMode]); }
long ControlLoop::getSampleCount(const State& s) const { return long(store_->get(s)[kK]); }

void ControlLoop::start(State& s) const {
    Vector& v = store_->upd(s);
    v[kT0] = s.getTime();
    v[kK] = -1;  // so that the sample below is sample 0
    if (measureRing_ > 0) {
        // Before the start the sensors read the initial state: every row of the
        // ring holds it, and the first measurement is the first at t >= t0.
        d_.getNetwork().getSystem().realize(s, Stage::Acceleration);
        for (std::size_t i = 0; i < measured_.size(); ++i)
            if (delayed_[i] >= 0)
                for (int r = 0; r < measureRing_; ++r) v[measureSlot(r, i)] = measured_[i].value(s);
        v[measureAt_] = std::ceil(opt_.sensors.delay / opt_.period - 1e-9) - 1;
        measureDue(s);
    }
    sample(s);
    applyDue(s);
}

void ControlLoop::sample(State& s) const {
    d_.getNetwork().getSystem().realize(s, Stage::Acceleration);
    std::vector<double> y(measured_.size() + 1);
    Vector& v = store_->upd(s);
    const long k = long(v[kK]) + 1;
    const double t = v[kT0] + k * opt_.period;  // the sample instant, exact
    const ControllerSensors& sn = opt_.sensors;
    GaussianSource noise(streamSeed(sn.seed, std::uint64_t(k)));
    for (std::size_t i = 0; i < measured_.size(); ++i) {
        // A delayed channel: the measurement taken at t_k − delay.
        y[i] = delayed_[i] >= 0 ? v[measureSlot(k, i)] : measured_[i].value(s);
        if (sensor_[i]) y[i] = sensor_[i]->read(y[i], sn.noise ? noise.normal() : 0.0, sn.quantise);
    }
    std::vector<double> x(std::max(nx_, 1)), u(std::max(nu_, 1));
    for (int i = 0; i < nx_; ++i) x[i] = v[kX + i];
    for (int j = 0; j < nu_; ++j) u[j] = v[kX + nx_ + j];  // a controller that skips an output holds it
    c_.step(t, y.data(), x.data(), u.data());
    v[kK] = double(k);
    for (int i = 0; i < nx_; ++i) v[kX + i] = x[i];
    v[kMode] = c_.mode(x.data());
    for (int j = 0; j < nu_; ++j) {
        if (!std::isfinite(u[j]))
            throw std::runtime_error("controller " + c_.name() + ": non-finite output " + commandName(c_.outputs()[j]) +
                                     " at t = " + std::to_string(t) + " s");
        v[kX + nx_ + j] = u[j];
        if (ring_[j] > 0) v[ringAt_[j] + int(k % ring_[j])] = u[j];
    }
}

void ControlLoop::applyDue(State& s) const {
    Vector& v = store_->upd(s);
    const double now = s.getTime(), t0 = v[kT0], T = opt_.period;
    const long k = long(v[kK]);
    for (int j = 0; j < nu_; ++j) {
        double value;
        if (ring_[j] == 0) {
            value = v[kX + nx_ + j];
        } else {
            // The latest sample k' whose command is due: t0 + k'·T + delay <= now.
            const long due = long(std::floor((now - delay_[j] - t0) / T + 1e-9));
            if (due < 0) continue;  // nothing due yet: the initial value holds
            const long kk = std::min(due, k);
            value = v[ringAt_[j] + int(kk % ring_[j])];
        }
        double& act = v[kX + nx_ + nu_ + j];
        // The valves' magnetic hysteresis: the play operator of InputEffects.
        act = play_[j] > 0 ? std::clamp(act, value - play_[j] / 2, value + play_[j] / 2) : value;
    }
}

double ControlLoop::nextMeasurement(const Vector& v) const {
    // (j − delay/T)·T rather than j·T − delay: a delay a simple fraction of the period
    // then lands exactly on the output grid's times (no event a rounding from a row).
    return v[kT0] + (v[measureAt_] + 1 - opt_.sensors.delay / opt_.period) * opt_.period;
}

void ControlLoop::measureDue(State& s) const {
    if (measureRing_ == 0) return;
    const double now = s.getTime();
    if (nextMeasurement(store_->get(s)) > now + kTimeTol) return;
    d_.getNetwork().getSystem().realize(s, Stage::Acceleration);
    Vector& v = store_->upd(s);
    // Measurement j at t0 + j·T − delay, for sample j (one per event: they are a period apart).
    const long j = long(v[measureAt_]) + 1;
    for (std::size_t i = 0; i < measured_.size(); ++i)
        if (delayed_[i] >= 0) v[measureSlot(j, i)] = measured_[i].value(s);
    v[measureAt_] = double(j);
}

double ControlLoop::nextEventTime(const State& s, bool includeCurrent) const {
    const Vector& v = store_->get(s);
    const double now = s.getTime(), t0 = v[kT0], T = opt_.period;
    const long k = long(v[kK]);
    auto ahead = [&](double t) { return t > now + kTimeTol || (includeCurrent && std::abs(t - now) <= kTimeTol); };
    double next = t0 + (k + 1) * T;
    while (!ahead(next)) next += T;  // only if the state's count lags its time
    const double sampleTime = next;
    if (measureRing_ > 0) {
        // A measurement on a sample instant is that sample's event (measureDue runs first).
        const double tm = nextMeasurement(v);
        if (ahead(tm) && std::abs(tm - sampleTime) > kTimeTol) next = std::min(next, tm);
    }
    for (int j = 0; j < nu_; ++j) {
        if (ring_[j] == 0) continue;
        for (long kk = std::max(0L, k - ring_[j] + 1); kk <= k; ++kk) {
            const double ta = t0 + kk * T + delay_[j];
            // A delay that is a multiple of the period lands on a sample: one
            // event (the sample applies what is due), not two a rounding apart.
            if (std::abs(ta - sampleTime) <= kTimeTol) break;
            if (ahead(ta)) {
                next = std::min(next, ta);
                break;
            }
        }
    }
    return next;
}

}  // namespace amt
