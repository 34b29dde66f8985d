# cluster: evaluation across MPI ranks (Open MPI). Links sim and MPI only (never Guile or GL).
# The evomotion executable links it; the Guile extension for a plain `guile` does not.
find_package(MPI REQUIRED COMPONENTS C)
pkg_check_modules(ODE_FOR_CLUSTER REQUIRED IMPORTED_TARGET ode)
# The source state of the build identity (commit, clean or dirty with a digest of the changes):
# a header rewritten at every build when it changes (cmake/source_identity.cmake).
add_custom_target(evo_source_identity
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/cluster/source_identity.h
                          -P ${CMAKE_SOURCE_DIR}/cmake/source_identity.cmake
                  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/cluster/source_identity.h
                  COMMENT "MPI build identity: the source state")
add_library(evo_cluster STATIC job.cpp worker.cpp mpi_backend.cpp)
target_include_directories(evo_cluster PUBLIC ${CMAKE_SOURCE_DIR}
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(evo_cluster evo_source_identity)
target_link_libraries(evo_cluster PUBLIC evo_sim MPI::MPI_C PRIVATE PkgConfig::ODE_FOR_CLUSTER)
target_compile_definitions(evo_cluster PRIVATE EVO_VERSION="${PROJECT_VERSION}")
# The C API only (the deprecated C++ bindings would need libmpi_cxx).
target_compile_definitions(evo_cluster PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
set_target_properties(evo_cluster PROPERTIES POSITION_INDEPENDENT_CODE ON)
