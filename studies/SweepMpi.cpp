#include "studies/SweepMpi.h"

#include <cstdlib>
#include <stdexcept>
#include <string>

#ifdef AMT_WITH_MPI
#include <mpi.h>

#include <chrono>
#include <thread>
#endif

namespace amt {

bool sweepUseMpi() {
    bool launched = false;
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
        launched |= std::getenv(v) != nullptr;
    if (!launched || sweepHasMpi()) return launched;
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
        if (const char* n = std::getenv(v)) return std::string(n) != "1";
    return true;
}

#ifndef AMT_WITH_MPI

bool sweepHasMpi() { return false; }

SweepOutcome runSweepMpi(const std::function<SweepStudy()>&, const SweepOptions&, bool& report) {
    report = true;
    throw std::runtime_error(
        "this amtsim was built without MPI: reconfigure with -DAMT_WITH_MPI=ON (Open MPI), "
        "or run the sweep without mpirun (threads only)");
}

#else

bool sweepHasMpi() { return true; }

namespace {

constexpr int kTagReady = 1, kTagWork = 2;

/** An error on one rank that the others learn of through a broadcast. */
struct Failure {
    int kind = 0;  // 0 none, 1 runtime, 2 input
    std::string message;
    std::exception_ptr own;

    void capture() {
        own = std::current_exception();
        try {
            throw;
        } catch (const InputError& e) {
            kind = 2, message = e.what();
        } catch (const std::exception& e) {
            kind = 1, message = e.what();
        }
    }
};

[[noreturn]] void rethrowAs(int kind, const std::string& message) {
    if (kind == 2) throw InputError("", 0, "", message);
    throw std::runtime_error(message);
}

/** Rank 0's failure, if any, reaches every rank; each then throws it. */
void agreeOnRootFailure(Failure& f, int rank) {
    int kind = f.kind;
    MPI_Bcast(&kind, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (!kind) return;
    int n = int(f.message.size());
    MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::string msg(std::size_t(n), '\0');
    if (rank == 0) msg = f.message;
    MPI_Bcast(msg.data(), n, MPI_CHAR, 0, MPI_COMM_WORLD);
    MPI_Finalize();
    if (rank == 0 && f.own) std::rethrow_exception(f.own);
    rethrowAs(kind, msg);
}

[[noreturn]] void abortWith(const std::exception& e) {
    std::fprintf(stderr, "amtsim sweep: error: %s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
    std::abort();
}

/** Rank 0: hand out ids to remote slots while local threads take from the same queue. */
void serve(const SweepStudy& study, SweepJournal& journal, SweepQueue& queue, SweepProgress& progress, int localThreads,
           int remoteSlots) {
    const auto record = sweepRecorder(study, journal, progress);
    std::exception_ptr localError;
    std::thread local([&] {
        try {
            runSweepWorkers(study, queue, localThreads, record);
        } catch (...) {
            localError = std::current_exception();
        }
    });
    try {
        for (int stops = 0; stops < remoteSlots;) {
            int flag = 0;
            MPI_Status st;
            MPI_Iprobe(MPI_ANY_SOURCE, kTagReady, MPI_COMM_WORLD, &flag, &st);
            if (!flag) {  // poll gently: this core is shared with a compute thread
                std::this_thread::sleep_for(std::chrono::microseconds(500));
                continue;
            }
            int len = 0;
            MPI_Get_count(&st, MPI_CHAR, &len);
            std::string row(std::size_t(len), '\0');
            MPI_Recv(row.data(), len, MPI_CHAR, st.MPI_SOURCE, kTagReady, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            if (len > 0) record(sweepRowId(row), row);
            const std::optional<std::size_t> next = queue.take();  // closed queue: never blocks
            long long v = next ? (long long)(*next) : -1;
            MPI_Send(&v, 1, MPI_LONG_LONG, st.MPI_SOURCE, kTagWork, MPI_COMM_WORLD);
            stops += v < 0;
        }
    } catch (const std::exception& e) {
        abortWith(e);  // a journal I/O error: the workers cannot be told otherwise
    }
    local.join();
    if (localError) try {
            std::rethrow_exception(localError);
        } catch (const std::exception& e) {
            abortWith(e);
        }
}

/** Rank > 0: `threads` slots, each asking rank 0 for its next case. */
std::size_t work(const SweepStudy& study, int threads) {
    SweepQueue local({}, true);
    std::mutex m;
    std::condition_variable cv;
    std::deque<std::string> results;
    std::thread pool([&] {
        runSweepWorkers(study, local, threads, [&](std::size_t, const std::string& row) {
            {
                std::lock_guard<std::mutex> l(m);
                results.push_back(row);
            }
            cv.notify_one();
        });
    });
    std::size_t outstanding = 0, ran = 0;
    auto ask = [&](const std::string& row) {
        MPI_Send(row.data(), int(row.size()), MPI_CHAR, 0, kTagReady, MPI_COMM_WORLD);
        long long v = -1;
        MPI_Recv(&v, 1, MPI_LONG_LONG, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (v >= 0) local.push(std::size_t(v)), ++outstanding;
    };
    for (int s = 0; s < threads; ++s) ask("");
    while (outstanding > 0) {
        std::string row;
        {
            std::unique_lock<std::mutex> l(m);
            cv.wait(l, [&] { return !results.empty(); });
            row = std::move(results.front());
            results.pop_front();
        }
        --outstanding, ++ran;
        ask(row);
    }
    local.close();
    pool.join();
    return ran;
}

}  // namespace

SweepOutcome runSweepMpi(const std::function<SweepStudy()>& load, const SweepOptions& o, bool& report) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    report = rank == 0;

    // Every rank reads the files; any failure stops all of them.
    std::optional<SweepStudy> study;
    Failure f;
    try {
        study.emplace(load());
    } catch (...) {
        f.capture();
    }
    int worst = f.kind;
    MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (worst) {
        int rootKind = f.kind;  // rank 0 reports its error; another rank only if rank 0 had none
        MPI_Bcast(&rootKind, 1, MPI_INT, 0, MPI_COMM_WORLD);
        MPI_Finalize();
        if (f.own) {
            report = rank == 0 || rootKind == 0;
            std::rethrow_exception(f.own);
        }
        rethrowAs(worst, "another rank could not read the sweep's files");
    }

    const int threads = o.threads > 0 ? o.threads : 1;
    std::vector<int> slots(std::size_t(size), 0);
    MPI_Gather(&threads, 1, MPI_INT, slots.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);

    std::unique_ptr<SweepJournal> journal;
    std::vector<std::size_t> pending;
    if (rank == 0) try {
            journal = openSweepJournal(*study, o);
            pending = pendingSweepCases(*study, *journal, o);
        } catch (...) {
            f.capture();
        }
    agreeOnRootFailure(f, rank);

    SweepOutcome r;
    r.cases = study->numCases();
    r.ranks = size;
    r.threads = threads;
    if (rank != 0) {
        r.ran = work(*study, threads);
        r.complete = true;
        MPI_Finalize();
        return r;
    }
    r.resumed = journal->rows().size();
    SweepProgress progress(r.cases, r.resumed, o.quiet);
    SweepQueue queue(pending);
    int remote = 0;
    for (int k = 1; k < size; ++k) remote += slots[std::size_t(k)];
    serve(*study, *journal, queue, progress, int(std::min<std::size_t>(std::size_t(threads), pending.size())), remote);
    progress.finish();
    r.ran = progress.sessionCases();
    r.wallSeconds = progress.elapsedSeconds();
    MPI_Finalize();  // before gnuplot is forked for the plots
    finishSweep(*study, *journal, r, o);
    return r;
}

#endif

}  // namespace amt
