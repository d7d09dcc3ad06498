# distributed: the processes of a command (this one, or the ranks of an MPI
# job) and work over them (docs/cluster.md).
#   distributed_core  Cluster and dispatch/serve (no tasks: swarmsim links it)
#   distributed       the runs of annevo benchmark/experiment (RunDispatcher)
add_library(distributed_core STATIC cluster.cpp dispatch.cpp)
target_include_directories(distributed_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(distributed_core PUBLIC Threads::Threads)
if(ANNEVO_HAVE_MPI)
  # The C API from C++ (no MPI C++ bindings: Open MPI and MPICH spellings).
  target_compile_definitions(distributed_core PRIVATE ANNEVO_HAVE_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  target_link_libraries(distributed_core PRIVATE MPI::MPI_C)
endif()
add_library(distributed STATIC runs.cpp)
target_link_libraries(distributed PUBLIC distributed_core tasks)
