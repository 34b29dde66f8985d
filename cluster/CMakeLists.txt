# cluster: evaluation across MPI ranks (Open MPI). Links sim and MPI only (never Guile or GL).
# The evomotion executable links it; the Guile extension for a plain `guile` does not.
find_package(MPI REQUIRED COMPONENTS C)
pkg_check_modules(ODE_FOR_CLUSTER REQUIRED IMPORTED_TARGET ode)
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE EVO_SOURCE_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT EVO_SOURCE_COMMIT)
  set(EVO_SOURCE_COMMIT "unknown")
endif()
add_library(evo_cluster STATIC job.cpp worker.cpp mpi_backend.cpp)
target_include_directories(evo_cluster PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(evo_cluster PUBLIC evo_sim MPI::MPI_C PRIVATE PkgConfig::ODE_FOR_CLUSTER)
target_compile_definitions(evo_cluster PRIVATE EVO_VERSION="${PROJECT_VERSION}"
                                               EVO_SOURCE_COMMIT="${EVO_SOURCE_COMMIT}")
# The C API only (the deprecated C++ bindings would need libmpi_cxx).
target_compile_definitions(evo_cluster PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
set_target_properties(evo_cluster PROPERTIES POSITION_INDEPENDENT_CODE ON)
