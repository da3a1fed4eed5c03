# studies: scenario runs and checks, phases and metrics, sensor model, replay,
# synth, sweeps (threads, MPI), identification.
amt_add_layer(studies DEPENDS io PUBLIC_LIBS Eigen3::Eigen)
if(AMT_WITH_MPI)
  target_link_libraries(amt_studies PUBLIC MPI::MPI_CXX)
  target_compile_definitions(amt_studies PUBLIC AMT_WITH_MPI=1)
endif()
