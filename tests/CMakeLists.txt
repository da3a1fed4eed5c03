find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test file; each test is registered with ctest. The
# layout mirrors the source layers: unit/<layer>/ (one element or unit each),
# system/ (whole runs of the plant), cli/ (the amtsim program end to end),
# fuzz/ (libFuzzer targets and their corpora), build/ (checks of the build
# itself), studies/ (long studies, label `study`, excluded from the default
# run: ctest -LE study; run them with ctest -L study). support/ holds the
# helpers they share, data/ the reference data they read.
function(amt_add_test_file src label timeout)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE amt_diagnosis GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
      AMT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      AMT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
      AMT_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label} TIMEOUT ${timeout})
endfunction()

file(GLOB AMT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*/test_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/system/test_*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_*.cpp)
foreach(src ${AMT_TESTS})
  amt_add_test_file(${src} unit 600)
endforeach()
file(GLOB AMT_STUDIES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/studies/study_*.cpp)
foreach(src ${AMT_STUDIES})
  amt_add_test_file(${src} study 18000)  # the blind harness, design G: ~3 h on 2 cores
endforeach()

# NDEBUG guard: a unit that includes Simbody through core/SimbodyGuard.h must
# refuse to compile with -DNDEBUG (MODEL.md §6) ...
add_test(NAME ndebug_guard_rejects_NDEBUG
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -DNDEBUG -fsyntax-only
                 -I${CMAKE_BINARY_DIR}/layers/core -I${Simbody_INCLUDE_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/build/ndebug_probe.cpp)
set_tests_properties(ndebug_guard_rejects_NDEBUG PROPERTIES WILL_FAIL TRUE LABELS unit)
# ... and no unit of this build may have NDEBUG on its command line.
add_test(NAME ndebug_absent_from_build
         COMMAND ${CMAKE_COMMAND} -DDB=${CMAKE_BINARY_DIR}/compile_commands.json
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/build/check_no_ndebug.cmake)
set_tests_properties(ndebug_absent_from_build PROPERTIES LABELS unit)

# The layering (cmake/AmtLayer.cmake): the sources' include graph climbs
# nowhere, and the build refuses an include that would.
function(amt_layer_closure layer out)
  get_property(direct GLOBAL PROPERTY AMT_LAYER_DEPENDS_${layer})
  set(all ${direct})
  foreach(d ${direct})
    amt_layer_closure(${d} sub)
    list(APPEND all ${sub})
  endforeach()
  list(REMOVE_DUPLICATES all)
  set(${out} ${all} PARENT_SCOPE)
endfunction()
get_property(AMT_ALL_LAYERS GLOBAL PROPERTY AMT_LAYERS)
set(layer_args)
foreach(layer ${AMT_ALL_LAYERS})
  amt_layer_closure(${layer} below)
  string(REPLACE ";" "," below "${below}")
  list(APPEND layer_args "-DBELOW_${layer}=${below}")
endforeach()
string(REPLACE ";" "," layers_arg "${AMT_ALL_LAYERS}")
add_test(NAME layers_include_graph
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_SOURCE_DIR} "-DLAYERS=${layers_arg}" ${layer_args}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/build/check_layers.cmake)
set_tests_properties(layers_include_graph PROPERTIES LABELS unit)
get_property(forces_root GLOBAL PROPERTY AMT_LAYER_ROOT_forces)
get_property(core_root GLOBAL PROPERTY AMT_LAYER_ROOT_core)
set(probe_args -std=c++17 -fsyntax-only -I${forces_root} -I${core_root} -I${Simbody_INCLUDE_DIR}
    ${CMAKE_CURRENT_SOURCE_DIR}/build/climbing_include_probe.cpp)
add_test(NAME layers_own_and_lower_headers_compile COMMAND ${CMAKE_CXX_COMPILER} ${probe_args})
string(REPLACE ";" "," climb_args "${probe_args};-DAMT_PROBE_CLIMB")
add_test(NAME layers_climbing_include_is_refused
         COMMAND ${CMAKE_COMMAND} -DCOMPILER=${CMAKE_CXX_COMPILER} "-DARGS=${climb_args}"
                 "-DEXPECT=model/Driveline.h(: No such file|' file not found)" -P ${CMAKE_CURRENT_SOURCE_DIR}/build/expect_compile_error.cmake)
set_tests_properties(layers_own_and_lower_headers_compile layers_climbing_include_is_refused PROPERTIES LABELS unit)
# The tree as .clang-format formats it (clang-format is in .ci/packages.txt).
find_program(AMT_CLANG_FORMAT NAMES clang-format)
if(AMT_CLANG_FORMAT)
  add_test(NAME sources_clang_formatted
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_SOURCE_DIR} -DCLANG_FORMAT=${AMT_CLANG_FORMAT}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/build/check_format.cmake)
  set_tests_properties(sources_clang_formatted PROPERTIES LABELS unit)
else()
  message(STATUS "clang-format not found: test sources_clang_formatted not registered")
endif()

# `mpirun -np 2 amtsim sweep` gathers the threaded run's cases.csv (AMT_WITH_MPI only).
if(AMT_WITH_MPI)
  add_test(NAME sweep_mpi_matches_threads
           COMMAND ${CMAKE_COMMAND} -DAMTSIM=$<TARGET_FILE:amtsim> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
                   -DSOURCE=${CMAKE_SOURCE_DIR} -DWORK=${CMAKE_BINARY_DIR}/sweep_mpi_compare
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/system/sweep_mpi_compare.cmake)
  set_tests_properties(sweep_mpi_matches_threads PROPERTIES LABELS unit TIMEOUT 600)
endif()
add_subdirectory(fuzz)

# The Python module (python/, AMT_WITH_PYTHON): tests/python/test_<name>.py as ctest python_<name>,
# pytest under the interpreter the module was built for, against the amtsim program.
if(TARGET amt_python)
  file(GLOB AMT_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(src ${AMT_PY_TESTS})
    get_filename_component(name ${src} NAME_WE)
    string(REGEX REPLACE "^test_" "python_" name ${name})
    add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${src}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(${name} PROPERTIES LABELS unit TIMEOUT 300
                         ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${AMT_PYTHON_DIR};AMTSIM=$<TARGET_FILE:amtsim>;AMT_SOURCE_DIR=${CMAKE_SOURCE_DIR};MPLBACKEND=Agg")
  endforeach()
endif()

# The independent generator (tests/independent/: Python 3 with NumPy/SciPy, Debian's
# /usr/bin/python3): its test against amtsim simulate as independent_generator (unit),
# its diagnosis study as independent_diagnosis (label study). Without the Python
# packages both are registered and report themselves skipped.
find_program(AMT_INDEP_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(AMT_INDEP_OK FALSE)
if(AMT_INDEP_PYTHON3)
  execute_process(COMMAND ${AMT_INDEP_PYTHON3} -c "import numpy, scipy, yaml, pytest" RESULT_VARIABLE indep_rc
                  OUTPUT_QUIET ERROR_QUIET)
  if(indep_rc EQUAL 0)
    set(AMT_INDEP_OK TRUE)
  endif()
endif()
set(indep_dir ${CMAKE_CURRENT_SOURCE_DIR}/independent)
set(indep_env "PYTHONDONTWRITEBYTECODE=1;AMTSIM=$<TARGET_FILE:amtsim>;AMT_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
if(AMT_INDEP_OK)
  add_test(NAME independent_generator COMMAND ${AMT_INDEP_PYTHON3} -m pytest -q -p no:cacheprovider
                                              ${indep_dir}/test_generator.py WORKING_DIRECTORY ${indep_dir})
  add_test(NAME independent_diagnosis COMMAND ${AMT_INDEP_PYTHON3} ${indep_dir}/study_diagnosis.py
                                              --out ${CMAKE_BINARY_DIR}/independent_diagnosis)
else()
  foreach(name independent_generator independent_diagnosis)
    add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -E echo "skipped: /usr/bin/python3 lacks numpy, scipy, yaml or pytest")
  endforeach()
  set_tests_properties(independent_generator independent_diagnosis PROPERTIES SKIP_REGULAR_EXPRESSION "skipped:")
endif()
set_tests_properties(independent_generator PROPERTIES LABELS unit TIMEOUT 300 ENVIRONMENT "${indep_env}")
set_tests_properties(independent_diagnosis PROPERTIES LABELS study TIMEOUT 18000 ENVIRONMENT "${indep_env}")

# Controller plugins (control/amt_controller.h) that the control tests load:
# one of the current ABI and one that claims another version; a plugin is C.
enable_language(C)
foreach(variant current wrong_abi)
  add_library(speed_pi_${variant} MODULE plugins/speed_pi_controller.c)
  target_include_directories(speed_pi_${variant} PRIVATE ${CMAKE_SOURCE_DIR})
  set_target_properties(speed_pi_${variant} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)
endforeach()
target_compile_definitions(speed_pi_wrong_abi PRIVATE SPEED_PI_ABI=99)
if(TARGET test_control_loop)
  add_dependencies(test_control_loop speed_pi_current speed_pi_wrong_abi)
endif()

# The FMU (fmu/, docs/fmu.md) through a master of the project's own (tests/fmu):
# dlopen of the unpacked build/fmu/amtsim_driveline.fmu.
if(TARGET amtsim_driveline_fmu)
  set(AMT_FMU_FILE ${CMAKE_BINARY_DIR}/fmu/amtsim_driveline.fmu)
  amt_add_test_file(${CMAKE_CURRENT_SOURCE_DIR}/fmu/test_fmu.cpp unit 600)
  get_property(fmu_root GLOBAL PROPERTY AMT_LAYER_ROOT_fmu)
  foreach(t test_fmu)
    target_include_directories(${t} PRIVATE ${fmu_root})
    target_link_libraries(${t} PRIVATE ${CMAKE_DL_LIBS})
    target_compile_definitions(${t} PRIVATE AMT_FMU_FILE="${AMT_FMU_FILE}" AMT_CMAKE_COMMAND="${CMAKE_COMMAND}")
    add_dependencies(${t} amtsim_driveline_fmu amtsim)
  endforeach()
  # The Python ctypes master against the C++ master's short run (Debian's python3:
  # the one on PATH may be another interpreter). Not under the sanitizers: an
  # instrumented FMU cannot be loaded into an uninstrumented python3.
  set(Python3_FIND_UNVERSIONED_NAMES FIRST)
  find_program(AMT_DEBIAN_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(AMT_DEBIAN_PYTHON3)
    set(Python3_EXECUTABLE ${AMT_DEBIAN_PYTHON3})
  endif()
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND AND NOT AMT_SANITIZE)
    add_executable(fmu_master fmu/fmu_master.cpp)
    target_include_directories(fmu_master PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${fmu_root})
    target_link_libraries(fmu_master PRIVATE amt_io ${CMAKE_DL_LIBS})
    target_compile_definitions(fmu_master PRIVATE AMT_SOURCE_DIR="${CMAKE_SOURCE_DIR}" AMT_FMU_FILE="${AMT_FMU_FILE}"
                                                  AMT_CMAKE_COMMAND="${CMAKE_COMMAND}")
    add_dependencies(fmu_master amtsim_driveline_fmu)
    set(fmu_work ${CMAKE_BINARY_DIR}/test_fmu_python)
    add_test(NAME fmu_cpp_master_reference COMMAND fmu_master ${fmu_work}/cpp_master.csv 0.05 ${fmu_work}/cpp)
    set_tests_properties(fmu_cpp_master_reference PROPERTIES LABELS unit FIXTURES_SETUP fmu_reference)
    add_test(NAME fmu_python_ctypes_master
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fmu/fmu_ctypes_master.py ${AMT_FMU_FILE}
                     ${fmu_work}/cpp_master.csv ${fmu_work}/python)
    set_tests_properties(fmu_python_ctypes_master PROPERTIES LABELS unit FIXTURES_REQUIRED fmu_reference)
  endif()
endif()
