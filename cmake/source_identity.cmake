# cmake -DSOURCE_DIR=... -DOUT=... -P cmake/source_identity.cmake: writes OUT, the header that
# gives the MPI build identity its source state (cluster/job.cpp), at every build, rewriting it
# only when the text changes (so an unchanged tree recompiles nothing):
#   EVO_SOURCE_COMMIT  the commit checked out (12 hex digits), or "unknown" outside git
#   EVO_SOURCE_STATE   "clean", or "dirty-" and the first 12 hex digits of the SHA-256 of
#                      `git diff HEAD` (tracked files' uncommitted changes) and of the list of
#                      untracked files, so two builds of one commit with different local
#                      changes state different identities; "unknown" outside git
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT commit)
  set(commit "unknown")
  set(state "unknown")
else()
  execute_process(COMMAND git diff HEAD --no-ext-diff --binary WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE diff ERROR_QUIET)
  execute_process(COMMAND git ls-files --others --exclude-standard WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE untracked ERROR_QUIET)
  if(diff STREQUAL "" AND untracked STREQUAL "")
    set(state "clean")
  else()
    string(SHA256 digest "${diff}\n--untracked--\n${untracked}")
    string(SUBSTRING "${digest}" 0 12 digest)
    set(state "dirty-${digest}")
  endif()
endif()
set(text "// Written by cmake/source_identity.cmake at each build; do not edit.\n#define EVO_SOURCE_COMMIT \"${commit}\"\n#define EVO_SOURCE_STATE \"${state}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
