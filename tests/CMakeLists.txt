# Tests mirror sources: tests/<layer>/test_<concept>.cpp, one Catch2 (v2) executable per layer.
find_package(Catch2 REQUIRED)
include(Catch)

# The shared data directory (the mocap walk): beside the checkout by default; a git worktree
# elsewhere points it at the real one with -DEVO_SHARED_DATA_DIR=...
set(EVO_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "shared test data (mocapbank-walk.bvh)")
add_library(evo_test_main STATIC test_main.cpp)
target_link_libraries(evo_test_main PUBLIC Catch2::Catch2)
target_compile_definitions(evo_test_main PUBLIC
  EVO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  EVO_SHARED_DATA="${EVO_SHARED_DATA_DIR}")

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

# The (evomotion) module and the evomotion executable: SRFI-64 tests in tests/scheme/.
if(TARGET evomotion)
  add_subdirectory(scheme)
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
