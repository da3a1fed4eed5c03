# apps: the amtsim command line (parse, call the libraries, map errors to exit
# codes). The program is a library (amtsimMain, apps/Amtsim.h) plus main(), so
# the command-line fuzz target (tests/fuzz) can drive it in-process.
# The default scenario (the paper's upshift) is embedded from its YAML file.
set(AMT_DEFAULT_SCENARIO_FILE ${CMAKE_SOURCE_DIR}/examples/scenarios/upshift_1_2.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${AMT_DEFAULT_SCENARIO_FILE})
file(READ ${AMT_DEFAULT_SCENARIO_FILE} AMT_DEFAULT_SCENARIO)
configure_file(${CMAKE_SOURCE_DIR}/cmake/DefaultScenario.h.in ${CMAKE_BINARY_DIR}/generated/DefaultScenario.h @ONLY)
# The version `amtsim --version` prints and summary.json records: the project
# VERSION, plus `git describe` of the source when git can tell at configure time.
set(AMT_VERSION_STRING ${PROJECT_VERSION})
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS ${CMAKE_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --tags
                  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} RESULT_VARIABLE git_rc
                  OUTPUT_VARIABLE git_describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(git_rc EQUAL 0 AND NOT git_describe STREQUAL "")
    set(AMT_VERSION_STRING "${PROJECT_VERSION} (git ${git_describe})")
  endif()
endif()
configure_file(${CMAKE_SOURCE_DIR}/cmake/Version.h.in ${CMAKE_BINARY_DIR}/generated/AmtVersion.h @ONLY)
amt_add_layer(apps DEPENDS diagnosis PUBLIC_LIBS CLI11::CLI11 EXCLUDE main.cpp)
target_include_directories(amt_apps PRIVATE ${CMAKE_BINARY_DIR}/generated)
add_executable(amtsim main.cpp)
target_link_libraries(amtsim PRIVATE amt_apps)
set_target_properties(amtsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
