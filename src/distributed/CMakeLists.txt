# distributed: the processes of a command (this one, or the ranks of an MPI
# job) and the runs of annevo benchmark/experiment over them (docs/cluster.md).
add_library(distributed STATIC cluster.cpp runs.cpp)
target_include_directories(distributed PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(distributed PUBLIC tasks Threads::Threads)
if(ANNEVO_HAVE_MPI)
  # The C API from C++ (no MPI C++ bindings: Open MPI and MPICH spellings).
  target_compile_definitions(distributed PRIVATE ANNEVO_HAVE_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  target_link_libraries(distributed PRIVATE MPI::MPI_C)
endif()
