# Benchmarks: programs that print `name: value unit` lines. Never pass/fail tests.
# Sources are named bench_<what>.cpp so that none shadows a layer's header (sim.hpp, interp.hpp).
add_executable(bench-interp bench_interp.cpp)
target_link_libraries(bench-interp PRIVATE evo_interp)
if(TARGET evo_sim)
  add_executable(bench-sim bench_sim.cpp)
  target_link_libraries(bench-sim PRIVATE evo_sim Threads::Threads)
endif()
# The one test of the benchmarks: they run and print well-formed lines (never a timing check).
if(EVO_BUILD_TESTS AND TARGET bench-sim)
  add_test(NAME "bench: programs print well-formed name: value unit lines"
           COMMAND bash ${CMAKE_SOURCE_DIR}/tests/bench/test_bench_output.sh
                   $<TARGET_FILE:bench-interp> $<TARGET_FILE:bench-sim>)
endif()
