cmake_minimum_required(VERSION 3.20)
project(amtsim VERSION 0.1.0 LANGUAGES CXX)

# Debian's Simbody 3.7 is built WITHOUT NDEBUG and SimTK::State changes layout
# with it (MODEL.md §6). CMake's Release/RelWithDebInfo add -DNDEBUG, so every
# configuration is overridden here: -O2, assertions left as the library expects.
include(cmake/NoNDEBUG.cmake)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The layers are static libraries that the Python module and the FMU link into shared objects.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Sanitizer and fuzzing builds (docs/verification.md "Robustness"), each in its own build
# directory, e.g. -DCMAKE_CXX_COMPILER=clang++ -DAMT_SANITIZE=ON -DAMT_FUZZ=ON.
option(AMT_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(AMT_FUZZ "Also build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(AMT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AMT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AMT_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Simbody REQUIRED)
find_package(SUNDIALS 6 REQUIRED COMPONENTS cvode)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Boost 1.67 REQUIRED)  # header-only: the diagnosis's chi-square tail (boost::math::gamma_q)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

include(cmake/AmtLayer.cmake)

# ---- the layers, bottom up (docs/architecture.md): each folder one library,
# linking only the layers below it --------------------------------------------
option(AMT_WITH_MPI "Distribute amtsim sweep cases over MPI ranks (Open MPI)" OFF)
if(AMT_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()
# fmu/ (the FMU, docs/fmu.md) links studies and below; it comes last for apps' generated DefaultScenario.h.
foreach(layer core forces hydraulics model control rigs io studies diagnosis apps fmu)
  add_subdirectory(${layer})
endforeach()

# ---- the Python module (python/, docs/python.md): above apps ------------------
# Option AMT_WITH_PYTHON, ON by default when pybind11 and a python3 with numpy are found.
add_subdirectory(python)

# ---- examples ----------------------------------------------------------------
file(GLOB AMT_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/examples/*.cpp)
foreach(src ${AMT_EXAMPLES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE amt_diagnosis CLI11::CLI11)
  target_compile_definitions(${name} PRIVATE AMT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
endforeach()

# ---- benchmarks ----------------------------------------------------------------
file(GLOB AMT_BENCH CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
foreach(src ${AMT_BENCH})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_BINARY_DIR}/generated)
  target_link_libraries(${name} PRIVATE amt_diagnosis CLI11::CLI11)
  target_compile_definitions(${name} PRIVATE AMT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()

# ---- tests -------------------------------------------------------------------
option(AMT_BUILD_TESTS "Build the GoogleTest suite" ON)
if(AMT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
