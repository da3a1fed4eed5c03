// Replays of a file through the model, and the cache diagnoses share (ReplayCache).
#include "diagnosis/Stages_internal.h"

#include "io/ParameterFile.h"
#include "studies/ScenarioRun.h"
#include "studies/SensorModel.h"
#include "studies/SubsystemReplay.h"

#include <future>
#include <limits>
#include <mutex>

namespace amt {

using namespace diagnosis_internal;

namespace {

/** Everything a replay depends on, as bytes: the parameters, the manoeuvre
(initial state, inputs, gear schedule), the sample times and the outputs. */
std::string replayKey(const Parameters& q, const Prepared& f) {
    std::string k = parametersToJson(q).dump();
    auto put = [&](const auto& v) { k.append(reinterpret_cast<const char*>(&v), sizeof v); };
    auto putV = [&](const std::vector<double>& v) {
        put(v.size());
        if (!v.empty()) k.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
    };
    const Scenario& s = f.replay.scenario;
    k += '\x1f' + std::string(s.modelName()) + '\x1f' + s.clutch0 + '\x1f';
    put(s.duration);
    put(s.outputDt.value_or(-1.0));
    put(s.omegaE0);
    put(s.gear0);
    put(s.steady);
    put(s.omegaW0.value_or(std::numeric_limits<double>::quiet_NaN()));
    for (const auto& [name, t] : s.inputs) {
        k += name + '\x1f';
        putV(t.x());
        putV(t.y());
    }
    for (const auto& [t, g] : s.gearSchedule) {
        put(t);
        put(g);
    }
    putV(f.replay.sampleTimes);
    for (const std::string& c : f.outputs) k += c + '\x1f';
    return k;
}

}  // namespace

struct ReplayCache::Impl {
    std::mutex m;
    // A replay in flight is already in the map: a second request for the
    // same key waits for it instead of running it twice.
    std::map<std::string, std::shared_future<std::shared_ptr<const Replayed>>> replays;
    long hits = 0, misses = 0;
};

ReplayCache::ReplayCache() : impl_(std::make_unique<Impl>()) {}
ReplayCache::~ReplayCache() = default;
std::size_t ReplayCache::size() const {
    std::lock_guard<std::mutex> lock(impl_->m);
    return impl_->replays.size();
}
long ReplayCache::getHits() const {
    std::lock_guard<std::mutex> lock(impl_->m);
    return impl_->hits;
}
long ReplayCache::getMisses() const {
    std::lock_guard<std::mutex> lock(impl_->m);
    return impl_->misses;
}

namespace diagnosis_internal {

Replayed replayRecord(const Parameters& q, const Prepared& f) {
    const double delay = q.effects.sensor_delay;
    // runModelScenario: a vehicle record on the driveline, a bench record on its bench.
    const ScenarioRunResult run = runModelScenario(q, f.replay.scenario, truthSampleTimes(f.replay.sampleTimes, delay));
    SensorOptions so;
    so.delay = delay;
    MeasuredData rec = recordChannels(f.outputs, f.replay.sampleTimes, f.replay.scenario, traceLookup(run.trace), so,
                                      f.file->path, "diagnose replay");
    return Replayed{std::move(rec), TraceTable::readString(run.trace.toCsv(), f.file->path + " (replay)")};
}

/** replayRecord through the cache (null: no cache). One replay per key: a
request for a key in flight waits for it (a hit). A failed replay is not
stored; its waiters get its error. */
Replayed replayCached(const Parameters& q, const Prepared& f, ReplayCache* cache) {
    if (!cache) return replayRecord(q, f);
    const std::string key = replayKey(q, f);
    ReplayCache::Impl& c = cache->upd();
    std::promise<std::shared_ptr<const Replayed>> mine;
    std::shared_future<std::shared_ptr<const Replayed>> theirs;
    {
        std::lock_guard<std::mutex> lock(c.m);
        const auto it = c.replays.find(key);
        if (it != c.replays.end()) {
            ++c.hits;
            theirs = it->second;  // a copy: wait outside the lock
        } else {
            c.replays.emplace(key, mine.get_future().share());
            ++c.misses;
        }
    }
    if (theirs.valid()) return *theirs.get();
    try {
        auto r = std::make_shared<const Replayed>(replayRecord(q, f));
        mine.set_value(r);
        return *r;
    } catch (...) {
        {
            std::lock_guard<std::mutex> lock(c.m);
            c.replays.erase(key);
            --c.misses;
        }
        mine.set_exception(std::current_exception());
        throw;
    }
}

}  // namespace diagnosis_internal

}  // namespace amt
