# ctest sweep_mpi_matches_threads (AMT_WITH_MPI builds only): a small sweep of
# the drivetrain-level upshift run threaded, then under `mpirun -np 2` in two
# sessions (stopped after 3 cases by --max-new, then resumed); the gathered
# cases.csv must equal the threaded one byte for byte.
#   cmake -DAMTSIM=... -DMPIEXEC=... -DSOURCE=... -DWORK=... -P sweep_mpi_compare.cmake
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
file(WRITE ${WORK}/grid.yaml "grid:\n  drivetrain.kcg: [2800, 3200, 3600]\n  drivetrain.bcg: [2, 8]\n")
set(common sweep --scenario ${SOURCE}/examples/scenarios/upshift_1_2_drivetrain.yaml
    --grid ${WORK}/grid.yaml --quiet --no-plots)

execute_process(COMMAND ${AMTSIM} ${common} --out ${WORK}/threads --threads 2
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "threaded sweep failed (${rc}): ${err}")
endif()

# Open MPI refuses root without these; --oversubscribe: 2 ranks on any machine.
execute_process(COMMAND id -u OUTPUT_VARIABLE uid OUTPUT_STRIP_TRAILING_WHITESPACE)
if(uid STREQUAL "0")
  set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
  set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
endif()
foreach(session "--max-new;3" "")
  execute_process(COMMAND ${MPIEXEC} -np 2 --oversubscribe --bind-to none ${AMTSIM} ${common}
                          --out ${WORK}/mpi ${session}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "mpirun -np 2 sweep (${session}) failed (${rc}): ${out} ${err}")
  endif()
endforeach()

execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/threads/cases.csv ${WORK}/mpi/cases.csv
                RESULT_VARIABLE differ)
if(differ)
  file(READ ${WORK}/threads/cases.csv a)
  file(READ ${WORK}/mpi/cases.csv b)
  message(FATAL_ERROR "cases.csv differs between threads and MPI:\n${a}\n---\n${b}")
endif()
file(READ ${WORK}/mpi/timing.json timing)
string(JSON ranks GET "${timing}" ranks)
string(JSON resumed GET "${timing}" resumed_cases)
if(NOT ranks EQUAL 2 OR NOT resumed EQUAL 3)
  message(FATAL_ERROR "expected 2 ranks and 3 resumed cases, summary says ${ranks} and ${resumed}")
endif()
message(STATUS "threaded and 2-rank MPI sweeps wrote the same cases.csv")
