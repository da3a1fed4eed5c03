# core: Simbody plumbing (plant, energy account, auxiliary states and modes,
# integration driver, events, contacts' geometry, tables). No physics, no files.
amt_add_layer(core PUBLIC_LIBS ${Simbody_LIBRARIES} fmt::fmt Threads::Threads amt_cvode PRIVATE_LIBS Eigen3::Eigen
              EXCLUDE CvodeStepper.cpp JacobianStructure.cpp)
target_include_directories(amt_core PUBLIC ${Simbody_INCLUDE_DIR})

# The CVODE driver is a shared library of its own holding a private copy of
# SUNDIALS (the static archive, its symbols hidden): Simbody's SimTKmath
# exports the N_Vector functions of the SUNDIALS 2 it embeds under the same
# names, so a shared libsundials would have CVODE 6 calls bound to Simbody's
# copies (incompatible structs) by symbol interposition.
add_library(amt_cvode SHARED CvodeStepper.cpp JacobianStructure.cpp)
target_include_directories(amt_cvode PUBLIC ${Simbody_INCLUDE_DIR} PRIVATE ${CMAKE_BINARY_DIR}/layers/core)
target_link_libraries(amt_cvode PUBLIC ${Simbody_LIBRARIES} PRIVATE SUNDIALS::cvode_static)
target_link_options(amt_cvode PRIVATE -Wl,--exclude-libs,ALL)
target_compile_options(amt_cvode PRIVATE -Wall -Wextra -Wno-unused-parameter)
