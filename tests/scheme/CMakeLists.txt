# SRFI-64 tests of the (evomotion) module and the evomotion executable. Each test-*.scm runs in
# a plain guile that finds the module in build/scheme (and brings the extension in with
# load-extension); test-genomes.scm also runs inside the evomotion executable, where the
# extension is built in. A test file exits non-zero when any of its tests fails.
find_program(GUILE_EXECUTABLE NAMES guile-3.0 guile REQUIRED)

set(EVO_SCHEME_TEST_ENV
  GUILE_AUTO_COMPILE=0
  EVO_TEST_DATA=${CMAKE_SOURCE_DIR}/tests/data
  EVOMOTION_BIN=$<TARGET_FILE:evomotion>)
if(EVO_SANITIZE)
  # A plain guile is not instrumented: preload the sanitizer runtime for the extension, and
  # ignore the collector's deliberate "leaks".
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE EVO_LIBASAN OUTPUT_STRIP_TRAILING_WHITESPACE)
  # libstdc++ too: otherwise ASan's __cxa_throw interceptor finds no real __cxa_throw (guile
  # loads libstdc++ only later, with the extension) and aborts at the first C++ throw.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                  OUTPUT_VARIABLE EVO_LIBSTDCXX OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND EVO_SCHEME_TEST_ENV "LD_PRELOAD=${EVO_LIBASAN} ${EVO_LIBSTDCXX}" ASAN_OPTIONS=detect_leaks=0)
endif()

file(GLOB EVO_SCHEME_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test-*.scm)
foreach(test ${EVO_SCHEME_TESTS})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME "scheme: ${name}"
           COMMAND ${GUILE_EXECUTABLE} -L ${CMAKE_BINARY_DIR}/scheme -L ${CMAKE_CURRENT_SOURCE_DIR} ${test}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties("scheme: ${name}" PROPERTIES ENVIRONMENT "${EVO_SCHEME_TEST_ENV}")
endforeach()

add_test(NAME "scheme: test-genomes (in evomotion)"
         COMMAND $<TARGET_FILE:evomotion> ${CMAKE_CURRENT_SOURCE_DIR}/test-genomes.scm
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties("scheme: test-genomes (in evomotion)" PROPERTIES
  ENVIRONMENT "${EVO_SCHEME_TEST_ENV};GUILE_LOAD_PATH=${CMAKE_CURRENT_SOURCE_DIR}")
