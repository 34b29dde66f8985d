# SRFI-64 tests of the (evomotion) module and the evomotion executable. Each test-*.scm runs in
# a plain guile that finds the module in build/scheme (and brings the extension in with
# load-extension); test-genomes.scm also runs inside the evomotion executable, where the
# extension is built in. A test file exits non-zero when any of its tests fails.
find_program(GUILE_EXECUTABLE NAMES guile-3.0 guile REQUIRED)

set(EVO_SCHEME_TEST_ENV
  GUILE_AUTO_COMPILE=0
  EVO_TEST_DATA=${CMAKE_SOURCE_DIR}/tests/data
  EVO_MOCAP_DATA=${EVO_MOCAP_DATA_DIR}
  EVOMOTION_BIN=$<TARGET_FILE:evomotion>
  EVO_CC=${CMAKE_C_COMPILER})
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

# With compiled modules (EVO_COMPILE_SCHEME) the plain guile loads them too (-C), as
# docs/scheme.md tells users; the sanitizer build runs them interpreted.
set(EVO_GUILE_COMPILED_ARGS)
if(EVO_COMPILE_SCHEME)
  set(EVO_GUILE_COMPILED_ARGS -C ${CMAKE_BINARY_DIR}/scheme-ccache)
  list(APPEND EVO_SCHEME_TEST_ENV EVO_COMPILED_MODULES=1)
else()
  list(APPEND EVO_SCHEME_TEST_ENV EVO_COMPILED_MODULES=0)
endif()

file(GLOB EVO_SCHEME_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test-*.scm)
foreach(test ${EVO_SCHEME_TESTS})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME "scheme: ${name}"
           COMMAND ${GUILE_EXECUTABLE} -L ${CMAKE_BINARY_DIR}/scheme ${EVO_GUILE_COMPILED_ARGS} -L ${CMAKE_CURRENT_SOURCE_DIR} ${test}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties("scheme: ${name}" PROPERTIES ENVIRONMENT "${EVO_SCHEME_TEST_ENV}")
endforeach()

add_test(NAME "scheme: test-genomes (in evomotion)"
         COMMAND $<TARGET_FILE:evomotion> ${CMAKE_CURRENT_SOURCE_DIR}/test-genomes.scm
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties("scheme: test-genomes (in evomotion)" PROPERTIES
  ENVIRONMENT "${EVO_SCHEME_TEST_ENV};GUILE_LOAD_PATH=${CMAKE_CURRENT_SOURCE_DIR}")

# The REPL on a pseudo-terminal: Tab completes keywords and names (tests/scheme/repl-complete.py).
find_program(EVO_PYTHON3 python3 REQUIRED)
add_test(NAME "scheme: the REPL's Tab completes keywords (#:tournam) and names, on a pseudo-terminal"
         COMMAND ${EVO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/repl-complete.py $<TARGET_FILE:evomotion>)
set_tests_properties("scheme: the REPL's Tab completes keywords (#:tournam) and names, on a pseudo-terminal"
                     PROPERTIES TIMEOUT 300 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")

# docs/experiments.md's thesis tables against the run data committed in docs/data/thesis: the
# report makes every marked block again from that data alone (each best.gp replayed and checked
# against its recorded fitness) and fails naming any block that differs. Not under the
# sanitizers: it replays every run of the section.
if(NOT EVO_SANITIZE)
  add_test(NAME "docs: experiments.md's thesis tables are the ones docs/data/thesis gives"
           COMMAND $<TARGET_FILE:evomotion> ${CMAKE_SOURCE_DIR}/examples/experiments/thesis.scm
                   --data ${CMAKE_SOURCE_DIR}/docs/data/thesis --report
                   --doc ${CMAKE_SOURCE_DIR}/docs/experiments.md --check
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties("docs: experiments.md's thesis tables are the ones docs/data/thesis gives"
                       PROPERTIES TIMEOUT 600)
endif()

# The kill test (tools/kill-test, docs/reliability.md): the evomotion executable SIGKILLed at 5
# seeded moments of a checkpointed run (one in the middle of a checkpoint write) and resumed
# after each; best.gp, best.bvh, stats.tsv and the last checkpoint must equal the uninterrupted
# run's byte for byte. About 15 s (20 s under ASan).
add_test(NAME "kill test: 5 SIGKILLs and resumes end exactly as the uninterrupted run"
         COMMAND bash ${CMAKE_SOURCE_DIR}/tools/kill-test $<TARGET_FILE:evomotion>)
set_tests_properties("kill test: 5 SIGKILLs and resumes end exactly as the uninterrupted run"
                     PROPERTIES TIMEOUT 600 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
# The same for MAP-Elites (tools/archive-kill-test, docs/archive.md): evolve-archive SIGKILLed
# after two checkpoints and resumed each time ends with the uninterrupted run's archive.scm.
add_test(NAME "archive kill test: 2 SIGKILLs and resumes end with the uninterrupted archive"
         COMMAND bash ${CMAKE_SOURCE_DIR}/tools/archive-kill-test $<TARGET_FILE:evomotion>)
set_tests_properties("archive kill test: 2 SIGKILLs and resumes end with the uninterrupted archive"
                     PROPERTIES TIMEOUT 300 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
# The same with constant tuning between generations (evolve #:tune-every 2, 60 evaluations a
# tune; docs/tuning-constants.md): kills land in the tunes too. About 20 s.
add_test(NAME "kill test: with #:tune-every, 5 SIGKILLs and resumes end exactly as the uninterrupted run"
         COMMAND bash ${CMAKE_SOURCE_DIR}/tools/kill-test $<TARGET_FILE:evomotion> 7)
set_tests_properties("kill test: with #:tune-every, 5 SIGKILLs and resumes end exactly as the uninterrupted run"
                     PROPERTIES TIMEOUT 600 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0;KILL_TUNE_EVERY=2")
# The same for the island model (evolve #:islands 4, migration every 2 generations along a
# random ring; docs/evolution.md, "Islands"): every island is in the checkpoints, kills land
# around migrations. About 15 s.
add_test(NAME "kill test: with #:islands 4, 5 SIGKILLs and resumes end exactly as the uninterrupted run"
         COMMAND bash ${CMAKE_SOURCE_DIR}/tools/kill-test $<TARGET_FILE:evomotion> 9)
set_tests_properties("kill test: with #:islands 4, 5 SIGKILLs and resumes end exactly as the uninterrupted run"
                     PROPERTIES TIMEOUT 600 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0;KILL_ISLANDS=4")

# The same for the asynchronous steady state in its fixed order (evolve #:steady-state #t
# #:in-flight 6 #:arrival 'in-order; docs/evolution.md, "Asynchronous steady state"): kills land
# with children in flight, which resume sends again.
add_test(NAME "kill test: with #:steady-state in order, 5 SIGKILLs and resumes end exactly as the uninterrupted run"
         COMMAND bash ${CMAKE_SOURCE_DIR}/tools/kill-test $<TARGET_FILE:evomotion> 11)
set_tests_properties("kill test: with #:steady-state in order, 5 SIGKILLs and resumes end exactly as the uninterrupted run"
                     PROPERTIES TIMEOUT 600 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0;KILL_STEADY=6")

# The Scheme boundary leak check (tools/leak-check): 1,000 errors of each kind both ways under
# valgrind --leak-check=full, suppressions in tests/valgrind.supp. valgrind needs the
# uninstrumented executable, so the normal tree only. About 45 s.
find_program(VALGRIND_EXECUTABLE valgrind)
if(NOT EVO_SANITIZE AND VALGRIND_EXECUTABLE)
  add_test(NAME "leak check: 1000 errors each way through the Scheme boundary leak no C++ memory"
           COMMAND bash ${CMAKE_SOURCE_DIR}/tools/leak-check $<TARGET_FILE:evomotion> 1000)
  set_tests_properties("leak check: 1000 errors each way through the Scheme boundary leak no C++ memory"
                       PROPERTIES TIMEOUT 900)
elseif(NOT EVO_SANITIZE)
  message(STATUS "valgrind not found: the Scheme boundary leak check (tools/leak-check) is not registered")
endif()

# The relocatable build (tests/scheme/install-test.sh): cmake --install to a temporary prefix,
# the installed and the moved prefix, a copied build tree, and an executable without modules.
# Not under ASan: its plain-guile checks would need the sanitizer runtime preloaded.
if(NOT EVO_SANITIZE)
  add_test(NAME "install: an installed, moved or copied evomotion runs scripts from elsewhere with its own modules"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install-test.sh ${CMAKE_BINARY_DIR} ${GUILE_EXECUTABLE})
  set_tests_properties("install: an installed, moved or copied evomotion runs scripts from elsewhere with its own modules"
                       PROPERTIES TIMEOUT 300)
endif()

# evomotion's REPL in a pseudo-terminal (tests/scheme/repl-test.py; docs/scheme.md, "The REPL").
find_program(EVO_PYTHON3 python3)
if(EVO_PYTHON3)
  add_test(NAME "repl: evomotion errors at the prompt, error levels, ,q asking, ,evomotion, procedures with arguments"
           COMMAND ${EVO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/repl-test.py $<TARGET_FILE:evomotion>)
  set_tests_properties("repl: evomotion errors at the prompt, error levels, ,q asking, ,evomotion, procedures with arguments"
                       PROPERTIES TIMEOUT 300 ENVIRONMENT "GUILE_AUTO_COMPILE=0;ASAN_OPTIONS=detect_leaks=0")
endif()

# The viewer at exit, evomotion --view and record's progress (tests/scheme/view-exit.sh), under a virtual X server.
find_program(EVO_XVFB_RUN_SCHEME xvfb-run)
if(EVO_XVFB_RUN_SCHEME AND TARGET evo_viewer)
  add_test(NAME "viewer exit: scripts ending after view exit 0, view-wait, evomotion --view, Ctrl-C and record progress"
           COMMAND ${EVO_XVFB_RUN_SCHEME} -a bash ${CMAKE_CURRENT_SOURCE_DIR}/view-exit.sh $<TARGET_FILE:evomotion>)
  set_tests_properties("viewer exit: scripts ending after view exit 0, view-wait, evomotion --view, Ctrl-C and record progress"
                       PROPERTIES TIMEOUT 300 ENVIRONMENT "GUILE_AUTO_COMPILE=0;ASAN_OPTIONS=detect_leaks=0")
endif()

# docs/bvh.md's Blender recipe (tests/scheme/blender-bvh.sh), when Blender is installed.
find_program(EVO_BLENDER blender)
if(EVO_BLENDER)
  add_test(NAME "blender: export-bvh at 30 and 24 fps imports with the scene rate and one frame per BVH frame"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blender-bvh.sh $<TARGET_FILE:evomotion>)
  set_tests_properties("blender: export-bvh at 30 and 24 fps imports with the scene rate and one frame per BVH frame"
                       PROPERTIES TIMEOUT 300 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  # A BVH creature's export next to its source clip (tests/scheme/blender-bvh-source.sh).
  add_test(NAME "blender: a BVH creature's export-bvh imports next to its source clip with the source's bones and rest pose"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blender-bvh-source.sh $<TARGET_FILE:evomotion> ${EVO_MOCAP_DATA_DIR}
                   ${CMAKE_SOURCE_DIR}/tests/data)
  set_tests_properties("blender: a BVH creature's export-bvh imports next to its source clip with the source's bones and rest pose"
                       PROPERTIES TIMEOUT 300 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
# The run report in a real browser (docs/scheme.md, "The run report"): test-report.scm leaves
# report-run/report.html here; headless Chromium (Debian's chromium, driven by playwright-core
# from tests/js, installed by the js-tools fixture of tests/gltf) opens it from disk and checks
# it as a person would (tests/js/check-report.js). The two screenshots it compares are saved as
# report-run/screenshot-1.png and -2.png. A missing chromium or node fails the test.
set_tests_properties("scheme: test-report" PROPERTIES FIXTURES_SETUP report-files)
add_test(NAME "report browser: headless Chromium plays the report from disk: no console error, figure drawn, moving, pause and scrub"
         COMMAND bash -c "command -v node > /dev/null || { echo 'node not found' >&2; exit 1; }; exec node \"$0\" \"$1/report.html\" \"$1/screenshot\""
                 ${CMAKE_SOURCE_DIR}/tests/js/check-report.js ${CMAKE_CURRENT_BINARY_DIR}/report-run)
set_tests_properties("report browser: headless Chromium plays the report from disk: no console error, figure drawn, moving, pause and scrub"
                     PROPERTIES FIXTURES_REQUIRED "report-files;js-tools" TIMEOUT 180
                                ENVIRONMENT "NODE_PATH=${CMAKE_BINARY_DIR}/js/node_modules")
# The same for an archive report (docs/archive.md): test-archive.scm leaves archive-run/ here;
# a click on a heat map cell must play that cell's controller.
set_tests_properties("scheme: test-archive" PROPERTIES FIXTURES_SETUP archive-files)
add_test(NAME "archive report browser: a click on a heat map cell plays its controller"
         COMMAND bash -c "command -v node > /dev/null || { echo 'node not found' >&2; exit 1; }; exec node \"$0\" \"$1/report.html\" \"$1/screenshot\""
                 ${CMAKE_SOURCE_DIR}/tests/js/check-report.js ${CMAKE_CURRENT_BINARY_DIR}/archive-run)
set_tests_properties("archive report browser: a click on a heat map cell plays its controller"
                     PROPERTIES FIXTURES_REQUIRED "archive-files;js-tools" TIMEOUT 180
                                ENVIRONMENT "NODE_PATH=${CMAKE_BINARY_DIR}/js/node_modules")
# No injected script runs (issue 35, item 16; docs/reliability.md, "Injection"): test-markup.scm
# leaves markup-run/ here, the SVG and HTML outputs of hostile text; headless Chromium opens
# each from disk (tests/js/check-no-script.js) and checks that no script ran and the text shows.
set_tests_properties("scheme: test-markup" PROPERTIES FIXTURES_SETUP markup-files)
add_test(NAME "markup browser: headless Chromium runs no script of hostile text in any SVG or HTML output"
         COMMAND bash -c "command -v node > /dev/null || { echo 'node not found' >&2; exit 1; }; exec node \"$0\" \"$1\""
                 ${CMAKE_SOURCE_DIR}/tests/js/check-no-script.js ${CMAKE_CURRENT_BINARY_DIR}/markup-run)
set_tests_properties("markup browser: headless Chromium runs no script of hostile text in any SVG or HTML output"
                     PROPERTIES FIXTURES_REQUIRED "markup-files;js-tools" TIMEOUT 180
                                ENVIRONMENT "NODE_PATH=${CMAKE_BINARY_DIR}/js/node_modules")
