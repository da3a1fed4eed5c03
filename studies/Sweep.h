/** @file
Sweep: batch studies of one scenario over a grid or a Monte Carlo sample of
parameters (studies/SweepSpec.h, docs/sweep.md) — one run per case on a thread
pool, a journal that makes an interrupted sweep resumable, and the result
files:

    DIR/cases.csv     one row per case, sorted by case id: case, the varied
                      values, status, the metrics of studies/ShiftMetrics.h,
                      solver steps, the failed scenario checks, error text
    DIR/summary.json  counts, completion rate, failed cases, statistics of
                      every metric over the ok cases (with their number n)
    DIR/timing.json   this session's throughput: cases run and resumed, wall
                      time, cases/s, threads per rank, ranks
    DIR/plots/<key>.png  every metric against each numeric varied key (gnuplot)
    DIR/journal.csv   the finished rows in completion order, each appended and
                      fsync'd as its case ends; its first line is a fingerprint
                      of the grid, the scenario and the base parameters

A row depends only on its case id and the fingerprinted inputs, never on the
thread, rank or order that ran it, so cases.csv is the same for any --threads
and any number of MPI ranks (studies/SweepMpi.h). */
#pragma once

#include "core/InputError.h"
#include "io/Scenario.h"
#include "model/Parameters.h"
#include "studies/SweepSpec.h"

#include <nlohmann/json.hpp>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace amt {

/** The case statuses written in cases.csv. */
struct SweepStatus {
    static constexpr const char* Ok = "ok";
    /// The run finished but a check of the scenario's checks: block failed (names in failed_checks).
    static constexpr const char* ChecksFailed = "checks_failed";
    static constexpr const char* SolverFailure = "solver_failure";  ///< SimulationError
    static constexpr const char* BadInput = "bad_input";            ///< InputError (e.g. a sampled value)
    static constexpr const char* Error = "error";                   ///< anything else
};

/** Everything that defines the cases: the spec, the scenario and the base
parameters (defaults → --params → the scenario's overrides → --set). */
class SweepStudy {
public:
    /** @param scenarioText the scenario file's text; @param scenarioOrigin its
    path or label. The base set must validate. @throws InputError */
    SweepStudy(SweepSpec spec, const std::string& scenarioText, const std::string& scenarioOrigin,
               const std::string& paramsFile = "", const std::vector<std::string>& sets = {});

    const SweepSpec& getSpec() const { return spec_; }
    const Scenario& getScenario() const { return scenario_; }
    const Parameters& getBaseParameters() const { return base_; }
    std::size_t numCases() const { return spec_.numCases(); }

    /** The case's parameter set: the base, then each varied key, then
    validate(). @throws InputError */
    Parameters caseParameters(std::size_t id) const;

    /** Runs case `id` and returns its cases.csv row (no newline). Never throws
    for a failing case: its status and error are in the row. */
    std::string runCase(std::size_t id) const;

    /// cases.csv header: case,<keys>,status,<metrics>,steps,failed_checks,error
    std::string header() const;
    /// The row's status (a SweepStatus value).
    std::string rowStatus(const std::string& row) const;
    /// True if the row's status is not ok.
    bool rowFailed(const std::string& row) const;
    /// Column names of header(), in order.
    const std::vector<std::string>& columns() const { return columns_; }
    /// Hex digest of header, spec, scenario text and base parameters.
    const std::string& fingerprint() const { return fingerprint_; }

private:
    SweepSpec spec_;
    Scenario scenario_;
    Parameters base_;
    double requestTime_;
    std::vector<std::string> columns_;
    std::string fingerprint_;
};

/** Case id of a row (its first field). @throws std::invalid_argument */
std::size_t sweepRowId(const std::string& row);
/** Fields of one CSV row ("…" quoting with "" for a quote). */
std::vector<std::string> splitCsvRow(const std::string& row);

/** DIR/journal.csv: the finished rows of a sweep. */
class SweepJournal {
public:
    /** Opens (creates) the journal at `path`. An existing journal with another
    fingerprint is an InputError unless `restart`, which empties it. A last
    line without its newline (torn by a crash) is dropped. */
    SweepJournal(const std::string& path, const std::string& fingerprint, bool restart);
    ~SweepJournal();
    SweepJournal(const SweepJournal&) = delete;
    SweepJournal& operator=(const SweepJournal&) = delete;

    /// Finished rows by case id (those read at open and those appended).
    const std::map<std::size_t, std::string>& rows() const { return rows_; }
    bool has(std::size_t id) const { return rows_.count(id) != 0; }
    /** Appends one row (thread-safe), write(2) of the whole line then fsync.
    @throws std::runtime_error on an I/O error */
    void append(std::size_t id, const std::string& row);
    /** Rewrites the journal atomically with its rows sorted by case id, so a
    finished sweep's files do not depend on the order the threads or ranks
    finished in. @throws std::runtime_error on an I/O error */
    void rewriteSorted();

private:
    std::string path_, head_;
    int fd_ = -1;
    std::mutex mutex_;
    std::map<std::size_t, std::string> rows_;
};

/** A thread-safe queue of case ids; take() blocks until an id or close(). */
class SweepQueue {
public:
    explicit SweepQueue(std::vector<std::size_t> ids = {}, bool open = false);
    void push(std::size_t id);
    /// No more pushes: take() returns nullopt once empty.
    void close();
    std::optional<std::size_t> take();

private:
    std::mutex m_;
    std::condition_variable cv_;
    std::deque<std::size_t> q_;
    bool closed_;
};

/** Runs cases from `queue` on `threads` threads until it is closed and empty;
`done(id, row)` is called as each ends (from the worker threads, serialised
by a lock). */
void runSweepWorkers(const SweepStudy& study, SweepQueue& queue, int threads,
                     const std::function<void(std::size_t, const std::string&)>& done);

/** The progress bar on stderr: a live line on a terminal, else one line per
10 %. Thread-safe. */
class SweepProgress {
public:
    SweepProgress(std::size_t total, std::size_t alreadyDone, bool quiet);
    /// One case finished (`failed`: its status is not ok).
    void caseDone(bool failed);
    void finish();
    std::size_t sessionCases() const { return session_; }
    double elapsedSeconds() const;

private:
    void draw();
    std::mutex m_;
    std::size_t total_, done_, session_ = 0, failed_ = 0;
    bool quiet_, tty_;
    int lastDecile_ = -1;
    double t0_;
};

/** Options of a sweep run. */
struct SweepOptions {
    std::string outDir;    ///< DIR
    int threads = 0;       ///< compute threads; <= 0: all cores
    bool restart = false;  ///< discard a journal of another sweep (or of this one)
    bool quiet = false;    ///< no progress bar or summary line
    bool plots = true;     ///< write DIR/plots/*.png (needs gnuplot)
    /// Stop after this many new cases, leaving the journal (as if interrupted).
    std::size_t maxNewCases = std::numeric_limits<std::size_t>::max();
};

/** What a sweep run did. */
struct SweepOutcome {
    std::size_t cases = 0;    ///< cases of the sweep
    std::size_t resumed = 0;  ///< finished rows found in the journal
    std::size_t ran = 0;      ///< cases run in this session
    std::size_t failed = 0;   ///< rows whose status is not ok (all rows)
    double wallSeconds = 0;   ///< this session
    bool complete = false;    ///< every case has a row and the final files are written
    int ranks = 1, threads = 1;
    /// Rows per status (all rows).
    std::map<std::string, std::size_t> byStatus;
};

/** Number of compute threads for `requested` (<= 0: all cores). */
int sweepThreads(int requested);

/** Opens the journal for `study` in o.outDir (creating the directory; with
restart also removing old final files). @throws InputError, std::runtime_error */
std::unique_ptr<SweepJournal> openSweepJournal(const SweepStudy& study, const SweepOptions& o);

/** The case ids the journal does not hold, ascending, at most o.maxNewCases. */
std::vector<std::size_t> pendingSweepCases(const SweepStudy& study, const SweepJournal& j, const SweepOptions& o);

/** The `done` callback of runSweepWorkers for a sweep: journal, then progress. */
std::function<void(std::size_t, const std::string&)> sweepRecorder(const SweepStudy& study, SweepJournal& j,
                                                                   SweepProgress& progress);

/** After the cases of a session: counts the failed rows and, if every case
has its row, writes the final files (o.complete set) and sorts the journal. */
void finishSweep(const SweepStudy& study, SweepJournal& j, SweepOutcome& r, const SweepOptions& o);

/** Threaded sweep: journal, workers, final files. @throws InputError on a bad
journal, std::runtime_error on I/O errors */
SweepOutcome runSweep(const SweepStudy& study, const SweepOptions& o);

/** summary.json of a finished set of rows (by id): what was computed, the
same for any thread or rank count. */
nlohmann::json sweepSummary(const SweepStudy& study, const std::map<std::size_t, std::string>& rows);
/** timing.json: this session's cases, resumed cases, wall time, rate,
threads per rank and ranks (the only sweep output that differs between runs). */
nlohmann::json sweepTiming(const SweepOutcome& outcome);

/** Writes cases.csv and summary.json atomically, then the plots (skipped
with a note on stderr when gnuplot is missing). */
void writeSweepOutputs(const SweepStudy& study, const std::map<std::size_t, std::string>& rows,
                       const SweepOutcome& outcome, const SweepOptions& o);

/** Cases with status ok / all cases of the sweep (0 for an empty sweep): the
share of the study whose every scenario check passed, which every statistic
of summary.json is conditional on. */
double sweepCompletionRate(std::size_t ok, std::size_t cases);

/** The one-line report of a finished or stopped sweep. */
std::string sweepReportLine(const SweepOutcome& r, const std::string& outDir);

}  // namespace amt
