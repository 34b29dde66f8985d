# Benchmarks: programs that print `name: value unit` lines. Never pass/fail tests.
add_executable(bench-interp interp.cpp)
target_link_libraries(bench-interp PRIVATE evo_interp)
if(TARGET evo_sim AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim.cpp)
  add_executable(bench-sim sim.cpp)
  target_link_libraries(bench-sim PRIVATE evo_sim Threads::Threads)
endif()
