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
