# Benchmarks: programs that print `name: value unit` lines. Never pass/fail tests.
# Sources are named bench_<what>.cpp so that none shadows a layer's header (sim.hpp, interp.hpp).
add_executable(bench-interp bench_interp.cpp)
target_link_libraries(bench-interp PRIVATE evo_interp)
if(TARGET evo_sim)
  add_executable(bench-sim bench_sim.cpp)
  target_link_libraries(bench-sim PRIVATE evo_sim Threads::Threads)
endif()
if(TARGET evo_sim)
  add_executable(bench-humanoid bench_humanoid.cpp)
  target_link_libraries(bench-humanoid PRIVATE evo_sim)
endif()
# bench-mujoco: the humanoid in another engine (docs/sim.md, "What else was tried for the 150 us target").
# Built where Debian's libmujoco-dev is installed (tools/install-deps installs it; its CMake
# package names a missing qhull include directory, so the library and header are found directly).
find_library(EVO_MUJOCO_LIB mujoco)
find_path(EVO_MUJOCO_INCLUDE mujoco/mujoco.h)
if(TARGET evo_sim AND EVO_MUJOCO_LIB AND EVO_MUJOCO_INCLUDE)
  add_executable(bench-mujoco bench_mujoco.cpp)
  target_include_directories(bench-mujoco PRIVATE ${EVO_MUJOCO_INCLUDE})
  target_link_libraries(bench-mujoco PRIVATE evo_sim ${EVO_MUJOCO_LIB})
endif()
# The one test of the benchmarks: they run and print well-formed lines (never a timing check).
if(EVO_BUILD_TESTS AND TARGET bench-sim AND TARGET bench-humanoid)
  add_test(NAME "bench: programs print well-formed name: value unit lines"
           COMMAND bash ${CMAKE_SOURCE_DIR}/tests/bench/test_bench_output.sh
                   $<TARGET_FILE:bench-interp> $<TARGET_FILE:bench-sim> $<TARGET_FILE:bench-humanoid>
                   ${CMAKE_SOURCE_DIR}/tests/data $<$<TARGET_EXISTS:bench-mujoco>:$<TARGET_FILE:bench-mujoco>>)
endif()
# The instruction-count guard (issue 39): the quartic run and a thesis generation's serial work
# may not grow more than 10% over bench/counts-baseline. Counts, not times: load does not move
# them. Only in a Release build with compiled modules, as the baseline was taken; not in the
# sanitizer build (valgrind under ASan would count the instrumentation).
if(EVO_BUILD_TESTS)
  add_test(NAME "bench: guard-compare passes within the limit and fails over it, naming the figure"
           COMMAND bash ${CMAKE_SOURCE_DIR}/tests/bench/test_guard_compare.sh ${CMAKE_SOURCE_DIR}/bench/guard-compare)
endif()
if(EVO_BUILD_TESTS AND NOT EVO_SANITIZE AND TARGET evomotion AND CMAKE_BUILD_TYPE STREQUAL "Release" AND EVO_COMPILE_SCHEME)
  add_test(NAME "bench: the quartic run and a thesis generation's serial work within 10% of bench/counts-baseline (instructions)"
           COMMAND bash ${CMAKE_SOURCE_DIR}/bench/counts --build ${CMAKE_BINARY_DIR} --guard ${CMAKE_SOURCE_DIR}/bench/counts-baseline)
  set_tests_properties("bench: the quartic run and a thesis generation's serial work within 10% of bench/counts-baseline (instructions)"
                       PROPERTIES TIMEOUT 900)
endif()

