# libFuzzer targets for the four readers (built only in an EVO_FUZZ tree; run by tools/fuzz).
# Every fuzz_<reader>.cpp becomes bin/fuzz-<reader>, linked with libFuzzer's main.
set(EVO_FUZZ_TARGETS genome controller_file xml bvh)
foreach(name ${EVO_FUZZ_TARGETS})
  string(REPLACE "_" "-" exe "fuzz-${name}")
  add_executable(${exe} fuzz_${name}.cpp)
  target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz-genome PRIVATE evo_interp)
target_link_libraries(fuzz-controller-file PRIVATE evo_interp evo_sim)
target_link_libraries(fuzz-xml PRIVATE evo_xml evo_sim)
target_link_libraries(fuzz-bvh PRIVATE evo_sim)
