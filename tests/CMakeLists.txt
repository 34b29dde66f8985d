# Tests mirror sources: tests/<layer>/test_<concept>.cpp, one Catch2 (v2) executable per layer.
find_package(Catch2 REQUIRED)
include(Catch)

# The mocap walk and its limits ship in data/mocap (data/mocap/README.md); the DeepMimic files
# in data/deepmimic.
set(EVO_MOCAP_DATA_DIR "${CMAKE_SOURCE_DIR}/data/mocap")
add_library(evo_test_main STATIC test_main.cpp)
target_link_libraries(evo_test_main PUBLIC Catch2::Catch2)
target_compile_definitions(evo_test_main PUBLIC
  EVO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  EVO_DATA="${CMAKE_SOURCE_DIR}/data"
  EVO_MOCAP_DATA="${EVO_MOCAP_DATA_DIR}")

file(GLOB EVO_TEST_INTERP CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/interp/*.cpp)
add_executable(test-interp ${EVO_TEST_INTERP})
target_link_libraries(test-interp PRIVATE evo_interp evo_test_main)
catch_discover_tests(test-interp DISCOVERY_MODE PRE_TEST TEST_PREFIX "interp: ")

if(TARGET evo_sim)
  file(GLOB EVO_TEST_SIM CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp)
  add_executable(test-sim ${EVO_TEST_SIM})
  target_link_libraries(test-sim PRIVATE evo_sim evo_test_main)
  catch_discover_tests(test-sim DISCOVERY_MODE PRE_TEST TEST_PREFIX "sim: ")
endif()

# opt: CMA-ES (test-opt), and its comparison with Debian's python3-cmaes on the sphere and
# Rosenbrock (tests/opt/compare-cmaes.py, through test-cmaes-driver; docs/tuning-constants.md,
# "Checked against python3-cmaes"). About a minute on a loaded machine.
file(GLOB EVO_TEST_OPT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/opt/test_*.cpp)
add_executable(test-opt ${EVO_TEST_OPT})
target_link_libraries(test-opt PRIVATE evo_opt evo_interp evo_test_main)
catch_discover_tests(test-opt DISCOVERY_MODE PRE_TEST TEST_PREFIX "opt: ")
add_executable(test-cmaes-driver opt/cmaes_driver.cpp)
target_link_libraries(test-cmaes-driver PRIVATE evo_opt evo_interp)
# Debian's python3, whose dist-packages hold python3-cmaes (a python3 earlier on PATH, such as
# a pyenv shim, would not see it). Not under the sanitizers: the comparison is statistics on
# the same C++ that test-opt runs there, and its minute is mostly the Python side's.
find_program(EVO_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(EVO_DEBIAN_PYTHON3 AND NOT EVO_SANITIZE)
  add_test(NAME "opt: CMA-ES agrees with python3-cmaes on the sphere and Rosenbrock, dimensions 2 to 10"
           COMMAND ${EVO_DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/opt/compare-cmaes.py $<TARGET_FILE:test-cmaes-driver>)
  set_tests_properties("opt: CMA-ES agrees with python3-cmaes on the sphere and Rosenbrock, dimensions 2 to 10"
                       PROPERTIES TIMEOUT 600)
endif()

file(GLOB EVO_TEST_XML CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/xml/test_*.cpp)
add_executable(test-xml ${EVO_TEST_XML})
target_link_libraries(test-xml PRIVATE evo_xml evo_sim evo_test_main)
catch_discover_tests(test-xml DISCOVERY_MODE PRE_TEST TEST_PREFIX "xml: ")

# The (evomotion) module and the evomotion executable: SRFI-64 tests in tests/scheme/.
if(TARGET evomotion)
  add_subdirectory(scheme)
endif()

# The cluster (docs/cluster.md): the MPI backend through the real executable under mpirun
# (tools/mpi-test): the same evolution bit-identical at 1 to 4 ranks and against the thread
# backend, a worker SIGKILLed mid-run and resumed on another rank count, a mismatched build
# refused. Open MPI runs as root here only with the two ALLOW variables; 2 cores need
# --oversubscribe (the script passes it). Not under the sanitizers: Open MPI's own
# allocations at MPI_Init are not ours to fix, and the records are checked bit for bit anyway.
if(TARGET evo_cluster AND TARGET evomotion)
  add_executable(test-cluster-impostor cluster/impostor.cpp)
  target_link_libraries(test-cluster-impostor PRIVATE evo_cluster)
  if(NOT EVO_SANITIZE)
    add_test(NAME "cluster: the same evolution at 1-4 ranks, a killed worker resumed, foreign and malformed workers refused"
             COMMAND bash ${CMAKE_SOURCE_DIR}/tools/mpi-test $<TARGET_FILE:evomotion>
                     $<TARGET_FILE:test-cluster-impostor>)
    set_tests_properties("cluster: the same evolution at 1-4 ranks, a killed worker resumed, foreign and malformed workers refused"
                         PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE
                         ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
    # The Slurm recipe (tools/slurm/evomotion.sbatch, docs/cluster.md): it parses (bash -n), and
    # its command line under mpirun -np 2, SIGTERMed mid-run as at a time limit and submitted
    # again, resumes and ends with the uninterrupted job's files (tools/slurm-test).
    add_test(NAME "cluster: the Slurm batch script parses, and its job ended at a time limit resumes exactly"
             COMMAND bash ${CMAKE_SOURCE_DIR}/tools/slurm-test $<TARGET_FILE:evomotion>)
    set_tests_properties("cluster: the Slurm batch script parses, and its job ended at a time limit resumes exactly"
                         PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE
                         ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endif()
endif()

# The viewer: GL tests run under a virtual X server (xvfb-run -a, Mesa llvmpipe) through the
# test's emulator, which ctest uses both to list the tests and to run them.
if(TARGET evo_viewer)
  file(GLOB EVO_TEST_VIEWER CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/*.cpp)
  add_executable(test-viewer ${EVO_TEST_VIEWER})
  target_link_libraries(test-viewer PRIVATE evo_viewer evo_plot evo_test_main PkgConfig::STB)
  find_program(EVO_XVFB_RUN xvfb-run)
  if(EVO_XVFB_RUN)
    set_target_properties(test-viewer PROPERTIES CROSSCOMPILING_EMULATOR "${EVO_XVFB_RUN};-a")
  endif()
  if(EVO_SANITIZE)
    # Mesa's GL driver (llvmpipe) is dlclose'd at exit and leaves a few allocations behind,
    # reported with no module to suppress them by; the viewer's own leaks are covered by the
    # non-GL tests. ASan's memory-error checks stay on.
    catch_discover_tests(test-viewer DISCOVERY_MODE PRE_TEST TEST_PREFIX "viewer: "
                         PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  else()
    catch_discover_tests(test-viewer DISCOVERY_MODE PRE_TEST TEST_PREFIX "viewer: ")
  endif()
endif()

# glTF export: the unit tests (test-gltf), and the outside readers on the files gltf-fixture
# writes: Blender's glTF importer and the Khronos glTF validator (tests/gltf/CMakeLists.txt).
if(TARGET evo_gltf)
  add_subdirectory(gltf)
endif()
