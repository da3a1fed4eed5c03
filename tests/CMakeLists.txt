find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test file; each test is registered with ctest.
# Files named study_*.cpp are long studies, labelled `study` and excluded from
# the default run (ctest -LE study); run them with `ctest -L study`.
file(GLOB AMT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${AMT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE amtcore GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
      AMT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      AMT_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
      AMT_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit TIMEOUT 600)
endforeach()

file(GLOB AMT_STUDIES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/study_*.cpp)
foreach(src ${AMT_STUDIES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE amtcore GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE AMT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      AMT_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared" AMT_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS study TIMEOUT 18000)  # the blind harness, design G: ~3 h on 2 cores
endforeach()

# NDEBUG guard: a unit that includes Simbody through model/SimbodyGuard.h must
# refuse to compile with -DNDEBUG (MODEL.md §6) ...
add_test(NAME ndebug_guard_rejects_NDEBUG
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -DNDEBUG -fsyntax-only
                 -I${CMAKE_SOURCE_DIR} -I${Simbody_INCLUDE_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/ndebug_probe.cpp)
set_tests_properties(ndebug_guard_rejects_NDEBUG PROPERTIES WILL_FAIL TRUE LABELS unit)
# ... and no unit of this build may have NDEBUG on its command line.
add_test(NAME ndebug_absent_from_build
         COMMAND ${CMAKE_COMMAND} -DDB=${CMAKE_BINARY_DIR}/compile_commands.json
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_ndebug.cmake)
set_tests_properties(ndebug_absent_from_build PROPERTIES LABELS unit)

# `mpirun -np 2 amtsim sweep` gathers the threaded run's cases.csv (AMT_WITH_MPI only).
if(AMT_WITH_MPI)
  add_test(NAME sweep_mpi_matches_threads
           COMMAND ${CMAKE_COMMAND} -DAMTSIM=$<TARGET_FILE:amtsim> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
                   -DSOURCE=${CMAKE_SOURCE_DIR} -DWORK=${CMAKE_BINARY_DIR}/sweep_mpi_compare
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/sweep_mpi_compare.cmake)
  set_tests_properties(sweep_mpi_matches_threads PROPERTIES LABELS unit TIMEOUT 600)
endif()
add_subdirectory(fuzz)
