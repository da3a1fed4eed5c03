# core: Simbody plumbing (plant, energy account, auxiliary states and modes,
# integration driver, events, contacts' geometry, tables). No physics, no files.
amt_add_layer(core PUBLIC_LIBS ${Simbody_LIBRARIES} fmt::fmt Threads::Threads PRIVATE_LIBS Eigen3::Eigen)
target_include_directories(amt_core PUBLIC ${Simbody_INCLUDE_DIR})
