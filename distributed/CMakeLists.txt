# Runs spread over processes with Open MPI (docs/distributed.md): rank 0's coordinator (no MPI,
# unit-tested alone) and, when MPI was found, the transport and the nodes' WorkShare over it.
# Includes only core/, graph/ and itself.
add_library(utexgen_distributed STATIC coordinator.cpp launcher.cpp run_ranks.cpp)
if(UTEXGEN_MPI)
  target_sources(utexgen_distributed PRIVATE mpi_run.cpp)
  target_link_libraries(utexgen_distributed PRIVATE MPI::MPI_CXX)
  target_compile_definitions(utexgen_distributed PUBLIC UTEXGEN_WITH_MPI=1)
endif()
utexgen_include_view(utexgen_distributed PUBLIC core graph distributed)
target_link_libraries(utexgen_distributed PUBLIC utexgen_graph nlohmann_json::nlohmann_json)
