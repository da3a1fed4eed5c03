# fmu: the FMI 2.0 co-simulation FMU of the driveline plant (docs/fmu.md). The
# layer amt_fmu holds the instance and the model description; the FMU's shared
# object links it and every layer below statically, with the CVODE driver
# compiled in (its private SUNDIALS hidden as in core/), and exports only the
# fmi2* functions. Simbody and the other Debian libraries stay shared.
amt_add_layer(fmu DEPENDS studies EXCLUDE Fmi2Api.cpp describe_main.cpp)
target_include_directories(amt_fmu PRIVATE ${CMAKE_BINARY_DIR}/generated)  # DefaultScenario.h (apps/)

add_executable(amt_fmu_describe describe_main.cpp)
target_link_libraries(amt_fmu_describe PRIVATE amt_fmu)

add_library(amtsim_driveline MODULE Fmi2Api.cpp ${CMAKE_SOURCE_DIR}/core/CvodeStepper.cpp
                                    ${CMAKE_SOURCE_DIR}/core/JacobianStructure.cpp)
target_link_libraries(amtsim_driveline PRIVATE amt_fmu SUNDIALS::cvode_static)
target_compile_options(amtsim_driveline PRIVATE -Wall -Wextra -Wno-unused-parameter)
# --as-needed drops libamt_cvode.so (its code is compiled in above); the version
# script keeps every symbol but fmi2* local.
target_link_options(amtsim_driveline PRIVATE -Wl,--as-needed -Wl,--exclude-libs,ALL
                    -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/amtsim_driveline.map)
set_target_properties(amtsim_driveline PROPERTIES PREFIX "" LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/amtsim_driveline.map)

# build/fmu/amtsim_driveline.fmu: modelDescription.xml, binaries/linux64/, resources/.
set(stage ${CMAKE_CURRENT_BINARY_DIR}/amtsim_driveline)
set(fmu_file ${CMAKE_CURRENT_BINARY_DIR}/amtsim_driveline.fmu)
set(scenario ${CMAKE_SOURCE_DIR}/examples/scenarios/upshift_1_2.yaml)
add_custom_command(
  OUTPUT ${fmu_file}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${stage}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${stage}/binaries/linux64 ${stage}/resources
  COMMAND amt_fmu_describe ${stage}/modelDescription.xml
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:amtsim_driveline> ${stage}/binaries/linux64/
  COMMAND ${CMAKE_COMMAND} -E copy ${scenario} ${stage}/resources/
  COMMAND ${CMAKE_COMMAND} -E chdir ${stage} ${CMAKE_COMMAND} -E tar cf ${fmu_file} --format=zip modelDescription.xml
          binaries resources
  DEPENDS amtsim_driveline amt_fmu_describe ${scenario}
  COMMENT "Packing amtsim_driveline.fmu")
add_custom_target(amtsim_driveline_fmu ALL DEPENDS ${fmu_file})
