# model: the AMT plant assembled from the elements; parameters; unmodelled effects.
amt_add_layer(model DEPENDS forces hydraulics PRIVATE_LIBS Eigen3::Eigen)
# TEMPORARY (issue 32, until the driveline takes a plain configuration): the
# driveline still reads io/Scenario.h.
target_include_directories(amt_model PUBLIC ${CMAKE_BINARY_DIR}/layers/io)
target_link_libraries(amt_model PUBLIC amt_io)
