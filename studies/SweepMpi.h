/** @file
SweepMpi: `mpirun -np N amtsim sweep …` — the cases of one sweep spread over
MPI ranks (build option AMT_WITH_MPI, Open MPI).

Rank 0 owns the journal and the final files and hands out case ids one at a
time (dynamic load balancing: a rank asks for its next case when it has
finished one, sending the finished row with the request). Every rank reads
the same grid, scenario and parameter files and runs `--threads` compute
threads (default 1 per rank under MPI); only each rank's main thread calls MPI
(MPI_THREAD_FUNNELED). Rank 0's main thread polls for requests while its own
compute threads take cases from the same queue. The gathered rows are the
threaded run's rows, so cases.csv is byte for byte the same.

Protocol (tags): a worker slot sends READY carrying its last row (empty at
first); rank 0 appends the row to the journal and replies WORK with the next
case id, or −1 when none is left, which ends the slot. Rank 0 stops when
every remote slot has had its −1. */
#pragma once

#include "studies/Sweep.h"

#include <functional>

namespace amt {

/** True if this build has MPI support (AMT_WITH_MPI). */
bool sweepHasMpi();

/** True if the sweep must take the MPI path: the process was started by
mpirun/mpiexec (Open MPI, PMIx or PMI environment variables) and either this
build has MPI or the world has more than one rank (then runSweepMpi reports
the missing MPI support instead of N ranks each running the whole sweep). */
bool sweepUseMpi();

/** Runs the sweep across the MPI world: initialises and finalises MPI.
`load` builds the study on each rank (it may throw InputError, reported by
the rank that fails). Returns the outcome on rank 0 (workers return an
outcome with complete = true and ran = their case count); `isRoot` tells the
caller whether to print. @throws InputError (all ranks agree), std::runtime_error */
SweepOutcome runSweepMpi(const std::function<SweepStudy()>& load, const SweepOptions& o, bool& isRoot);

}  // namespace amt
