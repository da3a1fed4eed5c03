# hydraulics: oil, orifice, valve, pipeline and actuator chambers (auxiliary states).
amt_add_layer(hydraulics DEPENDS core)
# TEMPORARY (issue 32, until the parameter structs move down): the elements still
# read model/Parameters.h.
target_include_directories(amt_hydraulics PUBLIC ${CMAKE_BINARY_DIR}/layers/model)
