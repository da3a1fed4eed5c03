#include "studies/Sweep.h"

#include "core/SimulationError.h"
#include "core/Text.h"
#include "io/GnuplotPng.h"
#include "io/OutputFiles.h"
#include "io/ParameterFile.h"
#include "studies/ScenarioChecks.h"
#include "studies/ScenarioRun.h"
#include "studies/ShiftMetrics.h"

#include <fmt/format.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <thread>

namespace amt {

namespace {

/** FNV-1a, 64 bit: a stable digest for the journal's fingerprint. */
std::string fnv1a(const std::string& s) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
    return fmt::format("{:016x}", h);
}

std::string csvField(std::string s) {
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    if (s.find_first_of(",\"") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

std::string fmtMetric(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : ""; }

double nowSeconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

const char* kJournalTag = "# amtsim sweep journal, fingerprint ";
/// Joins the names in the failed_checks column (a check name is free text without it).
const char* kCheckSeparator = "; ";

/** The failed check names of a failed_checks field. */
std::vector<std::string> splitCheckNames(const std::string& field) {
    std::vector<std::string> names;
    for (std::size_t b = 0; b < field.size();) {
        const std::size_t e = std::min(field.find(kCheckSeparator, b), field.size());
        names.push_back(field.substr(b, e - b));
        b = e + std::strlen(kCheckSeparator);
    }
    return names;
}

}  // namespace

// ---------------------------------------------------------------------------
// SweepStudy
// ---------------------------------------------------------------------------
SweepStudy::SweepStudy(SweepSpec spec, const std::string& scenarioText, const std::string& scenarioOrigin,
                       const std::string& paramsFile, const std::vector<std::string>& sets)
    : spec_(std::move(spec)), scenario_(Scenario::loadString(scenarioText, scenarioOrigin)) {
    base_ = Parameters::defaults();
    if (!paramsFile.empty()) loadParameterFile(base_, paramsFile);
    scenario_.applyParameterOverrides(base_);
    for (const std::string& a : sets) setParameter(base_, a);
    base_.validate();
    requestTime_ = shiftRequestTime(scenario_);
    columns_.push_back("case");
    for (const SweepAxis& ax : spec_.axes) columns_.push_back(ax.key);
    columns_.push_back("status");
    for (const ShiftMetricInfo& m : shiftMetricColumns()) columns_.push_back(m.name);
    columns_.push_back("steps");
    columns_.push_back("failed_checks");
    columns_.push_back("error");
    fingerprint_ =
        fnv1a(header() + "\n" + spec_.canonical() + "\n" + scenarioText + "\n" + parametersToJson(base_).dump());
}

std::string SweepStudy::rowStatus(const std::string& row) const { return splitCsvRow(row).at(spec_.axes.size() + 1); }

bool SweepStudy::rowFailed(const std::string& row) const { return rowStatus(row) != SweepStatus::Ok; }

std::string SweepStudy::header() const { return fmt::format("{}", fmt::join(columns_, ",")); }

Parameters SweepStudy::caseParameters(std::size_t id) const {
    Parameters p = base_;
    const std::vector<std::string> v = spec_.caseValues(id);
    for (std::size_t i = 0; i < v.size(); ++i) try {
            setParameter(p, spec_.axes[i].key + "=" + v[i]);
        } catch (const InputError& e) {  // a sampled value: point at its key in the grid file
            throw InputError(spec_.origin, spec_.axes[i].line, e.key(), e.rule());
        }
    p.validate();
    return p;
}

std::string SweepStudy::runCase(std::size_t id) const {
    const std::vector<std::string> values = spec_.caseValues(id);
    std::string status = SweepStatus::Ok, error, failedChecks;
    std::optional<ShiftMetrics> m;
    long steps = -1;
    try {
        const Parameters p = caseParameters(id);
        const ScenarioRunResult r = runScenario(p, scenario_);
        steps = r.stats.steps;
        ShiftMetricsOptions mo;
        mo.requestTime = requestTime_;
        m = computeShiftMetrics(r, p, mo);
        // A run that misses its scenario's checks (a shift that never finished) is not a
        // result: its metrics stay in the row but out of the statistics.
        for (const CheckResult& c : evaluateChecks(scenario_, p, r))
            if (!c.passed) failedChecks += (failedChecks.empty() ? "" : kCheckSeparator) + c.name;
        if (!failedChecks.empty()) status = SweepStatus::ChecksFailed;
    } catch (const InputError& e) {
        status = SweepStatus::BadInput, error = e.what();
    } catch (const SimulationError& e) {
        status = SweepStatus::SolverFailure, error = e.what();
    } catch (const std::exception& e) {
        status = SweepStatus::Error, error = e.what();
    }
    std::string row = std::to_string(id);
    for (const std::string& v : values) row += "," + csvField(v);
    row += "," + status;
    for (const ShiftMetricInfo& mi : shiftMetricColumns()) row += "," + (m ? fmtMetric(mi.get(*m)) : "");
    row += "," + (steps >= 0 ? std::to_string(steps) : std::string());
    row += "," + csvField(failedChecks);
    row += "," + csvField(error);
    return row;
}

std::size_t sweepRowId(const std::string& row) {
    std::size_t id = 0, i = 0;
    for (; i < row.size() && row[i] >= '0' && row[i] <= '9'; ++i) id = id * 10 + std::size_t(row[i] - '0');
    if (i == 0 || i >= row.size() || row[i] != ',') throw std::invalid_argument("not a sweep row: " + row);
    return id;
}

std::vector<std::string> splitCsvRow(const std::string& row) {
    std::vector<std::string> f(1);
    bool quoted = false;
    for (std::size_t i = 0; i < row.size(); ++i) {
        const char c = row[i];
        if (quoted) {
            if (c == '"' && i + 1 < row.size() && row[i + 1] == '"')
                f.back() += '"', ++i;
            else if (c == '"')
                quoted = false;
            else
                f.back() += c;
        } else if (c == '"')
            quoted = true;
        else if (c == ',')
            f.emplace_back();
        else
            f.back() += c;
    }
    return f;
}

// ---------------------------------------------------------------------------
// Journal
// ---------------------------------------------------------------------------
SweepJournal::SweepJournal(const std::string& path, const std::string& fingerprint, bool restart)
    : path_(path), head_(kJournalTag + fingerprint + "\n") {
    const std::string& head = head_;
    std::string text;
    if (!restart && std::filesystem::exists(path)) text = detail::readTextFile(path);
    std::size_t keep = 0;  // bytes of the existing file that stay
    if (!text.empty()) {
        const std::size_t eol = text.find('\n');
        const std::string first = text.substr(0, eol);
        if (first.rfind(kJournalTag, 0) != 0)
            throw InputError(path, 1, "", "not an amtsim sweep journal; remove it or give --restart");
        if (eol == std::string::npos || first + "\n" != head) {
            std::size_t n = 0;
            for (std::size_t i = eol == std::string::npos ? text.size() : eol + 1; i < text.size(); ++i)
                n += text[i] == '\n';
            throw InputError(path, 1, "",
                             fmt::format("was written by a different sweep (grid, scenario or parameters "
                                         "changed); give --restart to discard its {} finished case(s), or use "
                                         "another --out",
                                         n));
        }
        keep = eol + 1;
        for (std::size_t b = keep; b < text.size();) {
            const std::size_t e = text.find('\n', b);
            if (e == std::string::npos) break;  // torn last line: dropped
            const std::string line = text.substr(b, e - b);
            try {
                rows_.emplace(sweepRowId(line), line);
            } catch (const std::invalid_argument&) {
                throw InputError(path, int(std::count(text.begin(), text.begin() + long(b), '\n')) + 1, "",
                                 "damaged journal line; give --restart to start over");
            }
            b = keep = e + 1;
        }
    }
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(path + ": cannot open the journal: " + std::strerror(errno));
    try {
        if (::flock(fd_, LOCK_EX | LOCK_NB) != 0)
            throw InputError(path, 0, "", "another sweep is running on this directory");
        if (keep == 0) {
            if (::ftruncate(fd_, 0) != 0 || ::write(fd_, head.data(), head.size()) != ssize_t(head.size()))
                throw std::runtime_error(path + ": cannot write the journal: " + std::strerror(errno));
            keep = head.size();
        } else if (::ftruncate(fd_, off_t(keep)) != 0) {
            throw std::runtime_error(path + ": cannot truncate the torn journal line: " + std::strerror(errno));
        }
        if (::lseek(fd_, off_t(keep), SEEK_SET) < 0 || ::fsync(fd_) != 0)
            throw std::runtime_error(path + ": cannot prepare the journal: " + std::strerror(errno));
    } catch (...) {
        ::close(fd_);
        throw;
    }
}

SweepJournal::~SweepJournal() {
    if (fd_ >= 0) ::close(fd_);
}

void SweepJournal::append(std::size_t id, const std::string& row) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (rows_.count(id)) return;
    const std::string line = row + "\n";
    std::size_t off = 0;
    while (off < line.size()) {
        const ssize_t n = ::write(fd_, line.data() + off, line.size() - off);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw std::runtime_error(path_ + ": journal write failed: " + std::strerror(errno));
        off += std::size_t(n);
    }
    if (::fsync(fd_) != 0) throw std::runtime_error(path_ + ": journal fsync failed: " + std::strerror(errno));
    rows_.emplace(id, row);
}

void SweepJournal::rewriteSorted() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string text = head_;
    for (const auto& [id, row] : rows_) text += row + "\n";
    writeFileAtomically(path_, text);  // the old inode keeps this process's lock until close
}

// ---------------------------------------------------------------------------
// Queue, workers, progress
// ---------------------------------------------------------------------------
SweepQueue::SweepQueue(std::vector<std::size_t> ids, bool open) : q_(ids.begin(), ids.end()), closed_(!open) {}

void SweepQueue::push(std::size_t id) {
    {
        std::lock_guard<std::mutex> l(m_);
        q_.push_back(id);
    }
    cv_.notify_one();
}

void SweepQueue::close() {
    {
        std::lock_guard<std::mutex> l(m_);
        closed_ = true;
    }
    cv_.notify_all();
}

std::optional<std::size_t> SweepQueue::take() {
    std::unique_lock<std::mutex> l(m_);
    cv_.wait(l, [&] { return !q_.empty() || closed_; });
    if (q_.empty()) return std::nullopt;
    const std::size_t id = q_.front();
    q_.pop_front();
    return id;
}

void runSweepWorkers(const SweepStudy& study, SweepQueue& queue, int threads,
                     const std::function<void(std::size_t, const std::string&)>& done) {
    std::mutex doneMutex;
    std::exception_ptr firstError;
    auto work = [&] {
        while (const auto id = queue.take()) {
            const std::string row = study.runCase(*id);  // each case: its own Parameters, Driveline, System
            std::lock_guard<std::mutex> l(doneMutex);
            if (firstError) continue;  // drain the queue after an I/O error
            try {
                done(*id, row);
            } catch (...) {
                firstError = std::current_exception();
            }
        }
    };
    std::vector<std::thread> pool;
    for (int i = 1; i < threads; ++i) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
    if (firstError) std::rethrow_exception(firstError);
}

SweepProgress::SweepProgress(std::size_t total, std::size_t alreadyDone, bool quiet)
    : total_(total), done_(alreadyDone), quiet_(quiet), tty_(::isatty(STDERR_FILENO)), t0_(nowSeconds()) {
    lastDecile_ = total_ ? int(10 * done_ / total_) : 10;
}

double SweepProgress::elapsedSeconds() const { return nowSeconds() - t0_; }

void SweepProgress::caseDone(bool failed) {
    std::lock_guard<std::mutex> l(m_);
    ++done_, ++session_;
    failed_ += failed;
    draw();
}

void SweepProgress::finish() {
    std::lock_guard<std::mutex> l(m_);
    if (!quiet_ && tty_ && session_ > 0) std::fprintf(stderr, "\n");
}

void SweepProgress::draw() {
    if (quiet_ || total_ == 0) return;
    const int decile = int(10 * done_ / total_);
    if (!tty_ && decile == lastDecile_) return;
    lastDecile_ = decile;
    const double wall = elapsedSeconds(), rate = wall > 0 ? double(session_) / wall : 0;
    const double eta = rate > 0 ? double(total_ - done_) / rate : 0;
    const int width = 30, fill = int(width * done_ / total_);
    const std::string bar = std::string(std::size_t(fill), '#') + std::string(std::size_t(width - fill), '-');
    std::fprintf(stderr,
                 tty_ ? "\ramtsim sweep [%s] %zu/%zu cases, %zu failed, %.2f cases/s, ETA %.0f s "
                      : "amtsim sweep [%s] %zu/%zu cases, %zu failed, %.2f cases/s, ETA %.0f s\n",
                 bar.c_str(), done_, total_, failed_, rate, eta);
    std::fflush(stderr);
}

// ---------------------------------------------------------------------------
// Driver and outputs
// ---------------------------------------------------------------------------
int sweepThreads(int requested) {
    if (requested > 0) return requested;
    const unsigned n = std::thread::hardware_concurrency();
    return n > 0 ? int(n) : 1;
}

std::unique_ptr<SweepJournal> openSweepJournal(const SweepStudy& study, const SweepOptions& o) {
    ensureDirectory(o.outDir);
    if (o.restart) {  // final files of the discarded sweep must not outlive it
        std::error_code ec;
        std::filesystem::remove(o.outDir + "/cases.csv", ec);
        std::filesystem::remove(o.outDir + "/summary.json", ec);
        std::filesystem::remove(o.outDir + "/timing.json", ec);
        std::filesystem::remove_all(o.outDir + "/plots", ec);
    }
    return std::make_unique<SweepJournal>(o.outDir + "/journal.csv", study.fingerprint(), o.restart);
}

std::vector<std::size_t> pendingSweepCases(const SweepStudy& study, const SweepJournal& j, const SweepOptions& o) {
    std::vector<std::size_t> ids;
    for (std::size_t id = 0; id < study.numCases() && ids.size() < o.maxNewCases; ++id)
        if (!j.has(id)) ids.push_back(id);
    return ids;
}

std::function<void(std::size_t, const std::string&)> sweepRecorder(const SweepStudy& study, SweepJournal& j,
                                                                   SweepProgress& progress) {
    return [&study, &j, &progress](std::size_t id, const std::string& row) {
        j.append(id, row);
        progress.caseDone(study.rowFailed(row));
    };
}

void finishSweep(const SweepStudy& study, SweepJournal& j, SweepOutcome& r, const SweepOptions& o) {
    r.complete = j.rows().size() == r.cases;
    r.failed = 0;
    r.byStatus.clear();
    for (const auto& [id, row] : j.rows()) {
        r.failed += study.rowFailed(row);
        ++r.byStatus[study.rowStatus(row)];
    }
    if (r.complete) {
        writeSweepOutputs(study, j.rows(), r, o);
        j.rewriteSorted();
    }
}

SweepOutcome runSweep(const SweepStudy& study, const SweepOptions& o) {
    const std::unique_ptr<SweepJournal> journal = openSweepJournal(study, o);
    SweepOutcome r;
    r.cases = study.numCases();
    r.resumed = journal->rows().size();
    r.threads = sweepThreads(o.threads);
    const std::vector<std::size_t> ids = pendingSweepCases(study, *journal, o);
    SweepProgress progress(r.cases, r.resumed, o.quiet);
    SweepQueue queue(ids);
    runSweepWorkers(study, queue, std::min<int>(r.threads, int(std::max<std::size_t>(ids.size(), 1))),
                    sweepRecorder(study, *journal, progress));
    progress.finish();
    r.ran = progress.sessionCases();
    r.wallSeconds = progress.elapsedSeconds();
    finishSweep(study, *journal, r, o);
    return r;
}

nlohmann::json sweepSummary(const SweepStudy& study, const std::map<std::size_t, std::string>& rows) {
    const SweepSpec& spec = study.getSpec();
    const std::size_t statusAt = spec.axes.size() + 1;
    nlohmann::json j;
    j["grid"] = spec.origin;
    j["kind"] = spec.kindName();
    j["scenario"] = study.getScenario().name;
    nlohmann::json axes = nlohmann::json::array();
    for (const SweepAxis& ax : spec.axes) {
        nlohmann::json a{{"key", ax.key}};
        if (const ParamInfo* pi = Parameters::info(ax.key)) a["unit"] = pi->unit;
        if (ax.dist)
            a["distribution"] = {{"dist", ax.dist->kindName()},
                                 {"a", ax.dist->a},
                                 {"b", ax.dist->b},
                                 {"mean", ax.dist->mean()},
                                 {"sd", std::sqrt(ax.dist->variance())}};
        else
            a["values"] = ax.values;
        axes.push_back(a);
    }
    j["parameters"] = axes;
    if (spec.kind == SweepSpec::Kind::MonteCarlo) j["seed"] = spec.seed;
    std::map<std::string, std::size_t> byStatus;
    nlohmann::json failed = nlohmann::json::array();
    const auto& metrics = shiftMetricColumns();
    std::vector<std::vector<std::pair<double, std::size_t>>> values(metrics.size());
    for (const auto& [id, row] : rows) {
        const std::vector<std::string> f = splitCsvRow(row);
        const std::string& status = f.at(statusAt);
        ++byStatus[status];
        if (status != SweepStatus::Ok) {
            nlohmann::json fc{{"case", id}, {"status", status}, {"error", f.back()}};
            if (status == SweepStatus::ChecksFailed) fc["failed_checks"] = splitCheckNames(f.at(f.size() - 2));
            failed.push_back(fc);
            continue;
        }
        for (std::size_t m = 0; m < metrics.size(); ++m) {
            const std::string& v = f.at(statusAt + 1 + m);
            if (!v.empty()) values[m].push_back({std::stod(v), id});
        }
    }
    j["cases"] = study.numCases();
    j["finished"] = rows.size();
    j["ok"] = byStatus[SweepStatus::Ok];
    j["failed"] = rows.size() - byStatus[SweepStatus::Ok];
    j["completion_rate"] = sweepCompletionRate(byStatus[SweepStatus::Ok], study.numCases());
    j["by_status"] = byStatus;
    j["statistics_cover"] =
        "the cases with status ok that have the metric (n of each metric); a case that failed a scenario "
        "check or did not finish is left out, so a statistic describes the completed shifts only";
    j["failed_cases"] = failed;
    nlohmann::json stats;
    for (std::size_t m = 0; m < metrics.size(); ++m) {
        auto& v = values[m];
        nlohmann::json s{{"unit", metrics[m].unit}, {"doc", metrics[m].doc}, {"n", v.size()}};
        if (!v.empty()) {
            double sum = 0;
            for (const auto& x : v) sum += x.first;
            const double mean = sum / double(v.size());
            double ss = 0;
            for (const auto& x : v) ss += (x.first - mean) * (x.first - mean);
            const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
            std::vector<double> sorted;
            for (const auto& x : v) sorted.push_back(x.first);
            std::sort(sorted.begin(), sorted.end());
            const std::size_t n = sorted.size();
            s["mean"] = mean;
            s["sd"] = n > 1 ? std::sqrt(ss / double(n - 1)) : 0.0;
            s["min"] = lo->first;
            s["min_case"] = lo->second;
            s["max"] = hi->first;
            s["max_case"] = hi->second;
            s["median"] = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
        }
        stats[metrics[m].name] = s;
    }
    j["metrics"] = stats;
    return j;
}

nlohmann::json sweepTiming(const SweepOutcome& outcome) {
    return {{"session_cases", outcome.ran},
            {"resumed_cases", outcome.resumed},
            {"session_wall_s", outcome.wallSeconds},
            {"cases_per_s", outcome.wallSeconds > 0 ? double(outcome.ran) / outcome.wallSeconds : 0.0},
            {"threads_per_rank", outcome.threads},
            {"ranks", outcome.ranks}};
}

namespace {

/** DIR/plots/<key>.png: one panel per metric against a numeric varied key. */
void plotKey(const SweepStudy& study, const std::map<std::size_t, std::string>& rows, std::size_t axis,
             const std::string& png) {
    const SweepSpec& spec = study.getSpec();
    const auto& metrics = shiftMetricColumns();
    const std::size_t statusAt = spec.axes.size() + 1;
    std::string data = "$D << EOD\n";
    std::vector<bool> has(metrics.size(), false);  // a panel only for a metric with values
    for (const auto& [id, row] : rows) {
        const std::vector<std::string> f = splitCsvRow(row);
        if (f.at(statusAt) != SweepStatus::Ok) continue;
        data += f.at(1 + axis);
        for (std::size_t m = 0; m < metrics.size(); ++m) {
            const std::string& v = f.at(statusAt + 1 + m);
            data += " " + (v.empty() ? std::string("?") : v);
            has[m] = has[m] || !v.empty();
        }
        data += "\n";
    }
    data += "EOD\n";
    const SweepAxis& ax = spec.axes[axis];
    const ParamInfo* pi = Parameters::info(ax.key);
    const int panels = int(std::count(has.begin(), has.end(), true));
    if (panels == 0) return;
    const int cols = 2, rowsN = (panels + 1) / 2;
    std::string cmd = data +
                      "set termoption noenhanced\nset datafile missing '?'\nset grid\nset key off\n"
                      "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n";
    if (ax.logScale) cmd += "set logscale x\n";
    cmd += fmt::format("set multiplot layout {},{} title '{} — {} sweep of {}'\n", rowsN, cols,
                       study.getScenario().name, spec.kindName(), ax.key);
    for (std::size_t m = 0; m < metrics.size(); ++m) {
        if (!has[m]) continue;
        cmd += fmt::format("set xlabel '{} [{}]'\nset ylabel '{} [{}]'\n", ax.key, pi ? pi->unit : "", metrics[m].name,
                           metrics[m].unit);
        cmd += fmt::format("plot $D using 1:{} with points pt 7 ps 0.8\n", m + 2);
    }
    cmd += "unset multiplot\n";
    renderPngWithGnuplot(png, cmd, 1100, 300 * rowsN);
}

}  // namespace

void writeSweepOutputs(const SweepStudy& study, const std::map<std::size_t, std::string>& rows,
                       const SweepOutcome& outcome, const SweepOptions& o) {
    std::string csv = study.header() + "\n";
    for (const auto& [id, row] : rows) csv += row + "\n";
    nlohmann::json summary = sweepSummary(study, rows);
    const SweepSpec& spec = study.getSpec();
    std::vector<std::string> plots;
    const bool canPlot = o.plots && summary["ok"].get<std::size_t>() > 0 && gnuplotAvailable();
    if (canPlot)
        for (const SweepAxis& ax : spec.axes)
            if (ax.numeric) plots.push_back("plots/" + ax.key + ".png");
    summary["plots"] = plots;
    writeFileAtomically(o.outDir + "/cases.csv", csv);
    writeFileAtomically(o.outDir + "/summary.json", summary.dump(2) + "\n");
    writeFileAtomically(o.outDir + "/timing.json", sweepTiming(outcome).dump(2) + "\n");
    if (o.plots && !canPlot && summary["ok"].get<std::size_t>() > 0 && !o.quiet)
        std::fprintf(stderr, "amtsim sweep: gnuplot is not installed, no plots written\n");
    if (plots.empty()) return;
    // The rows stand without their pictures: a plot failure is a warning.
    try {
        ensureDirectory(o.outDir + "/plots");
        for (std::size_t i = 0, k = 0; i < spec.axes.size(); ++i)
            if (spec.axes[i].numeric) plotKey(study, rows, i, o.outDir + "/" + plots[k++]);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "amtsim sweep: warning: plots not written: %s\n", e.what());
    }
}

double sweepCompletionRate(std::size_t ok, std::size_t cases) { return cases ? double(ok) / double(cases) : 0.0; }

std::string sweepReportLine(const SweepOutcome& r, const std::string& outDir) {
    const double rate = r.wallSeconds > 0 ? double(r.ran) / r.wallSeconds : 0;
    if (!r.complete)
        return fmt::format(
            "sweep stopped: {} of {} cases finished ({} this run); rerun the same command to "
            "continue\n",
            r.resumed + r.ran, r.cases, r.ran);
    std::string failures;
    for (const auto& [status, n] : r.byStatus)
        if (status != SweepStatus::Ok) failures += fmt::format("{}{} {}", failures.empty() ? "" : ", ", status, n);
    const std::size_t ok = r.cases - r.failed;
    return fmt::format(
        "sweep: {} cases ({} resumed, {} run in {:.1f} s, {:.2f} cases/s, {} rank(s) x {} "
        "thread(s)), {} failed{}\ncompletion rate {:.3g} ({} of {} cases ok); statistics over the ok cases\n"
        "wrote {}/cases.csv, summary.json, timing.json, plots/\n",
        r.cases, r.resumed, r.ran, r.wallSeconds, rate, r.ranks, r.threads, r.failed,
        failures.empty() ? "" : " (" + failures + ")", sweepCompletionRate(ok, r.cases), ok, r.cases, outDir);
}

}  // namespace amt
