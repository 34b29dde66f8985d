# scheme: the Guile module (evomotion), its extension libguile-evomotion and the evomotion
# executable. Links everything below it plus Guile. See docs/scheme.md.
#
# The C++ glue is compiled once (evo_scheme_glue) and used twice:
#   - libguile-evomotion.so, a Guile extension that (evomotion primitives) loads with
#     load-extension when the module is used from a plain `guile`;
#   - build/bin/evomotion, which links the glue statically and registers it with
#     scm_c_register_extension under the name (evomotion builtin) gives (evomotion config), so the
#     load-extension call finds it without dlopen.
pkg_check_modules(GUILE REQUIRED IMPORTED_TARGET guile-3.0)
set(GUILE_EFFECTIVE_VERSION 3.0)  # the guile-3.0 package; its .pc file has no effective_version
include(GNUInstallDirs)

# Install locations, relative to the install prefix (cmake --install --prefix P puts
# everything under P, and the installed executable finds its modules relative to itself).
# An absolute path is used as it is.
set(EVO_INSTALL_SITE_DIR "${CMAKE_INSTALL_DATADIR}/guile/site/${GUILE_EFFECTIVE_VERSION}" CACHE PATH
    "Where cmake --install puts the (evomotion) Scheme modules (relative: to the prefix)")
set(EVO_INSTALL_EXTENSION_DIR "lib/guile/${GUILE_EFFECTIVE_VERSION}/extensions" CACHE PATH
    "Where cmake --install puts libguile-evomotion (relative: to the prefix)")
# Absolute forms for the configured prefix (the fallback when the executable is not where it
# was installed), and the paths from the bin directory and from the site directory, which the
# executable and (evomotion config) use to find the modules and the extension wherever the
# prefix was moved to.
foreach(dir SITE EXTENSION)
  if(IS_ABSOLUTE "${EVO_INSTALL_${dir}_DIR}")
    set(EVO_ABS_${dir}_DIR "${EVO_INSTALL_${dir}_DIR}")
  else()
    set(EVO_ABS_${dir}_DIR "${CMAKE_INSTALL_PREFIX}/${EVO_INSTALL_${dir}_DIR}")
  endif()
endforeach()
file(RELATIVE_PATH EVO_BIN_TO_SITE "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}" "${EVO_ABS_SITE_DIR}")
file(RELATIVE_PATH EVO_SITE_TO_EXTENSION "${EVO_ABS_SITE_DIR}" "${EVO_ABS_EXTENSION_DIR}")

# The glue: boundary, foreign-object wrappers, registries. Position independent: it also goes
# into the shared extension.
file(GLOB EVO_SCHEME_GLUE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_glue.cpp)
add_library(evo_scheme_glue OBJECT
  boundary.cpp
  arguments.cpp
  creature_inputs.cpp
  extension.cpp
  ${EVO_SCHEME_GLUE})
set_target_properties(evo_scheme_glue PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(evo_scheme_glue PUBLIC evo_interp evo_sim evo_gltf evo_xml evo_opt PkgConfig::GUILE)
# The run report inlines three.js (build/three.min.js, examples/js/loaders/GLTFLoader.js,
# examples/js/controls/OrbitControls.js) from Debian's libjs-three; $EVOMOTION_THREE_DIR
# overrides the directory at run time (gltf_glue.cpp, docs/scheme.md).
set(EVO_THREE_DIR "/usr/share/javascript/three" CACHE PATH "three.js r111 tree the run report inlines")
target_compile_definitions(evo_scheme_glue PRIVATE EVO_THREE_DIR="${EVO_THREE_DIR}")
target_compile_definitions(evo_scheme_glue PRIVATE EVO_VERSION="${PROJECT_VERSION}")
# The viewer's primitives (viewer_glue.cpp): viewer/ is configured after scheme/, so the
# guards are generator expressions; without evo_viewer or evo_plot the primitives say so.
target_link_libraries(evo_scheme_glue PUBLIC $<TARGET_NAME_IF_EXISTS:evo_plot> $<TARGET_NAME_IF_EXISTS:evo_viewer>)
target_compile_definitions(evo_scheme_glue PRIVATE $<$<TARGET_EXISTS:evo_plot>:EVO_WITH_PLOT>
                                                   $<$<TARGET_EXISTS:evo_viewer>:EVO_WITH_VIEWER>)

# The extension, for plain guile.
add_library(guile-evomotion MODULE $<TARGET_OBJECTS:evo_scheme_glue>)
target_link_libraries(guile-evomotion PRIVATE evo_scheme_glue)
set_target_properties(guile-evomotion PROPERTIES PREFIX "lib" OUTPUT_NAME guile-evomotion)

set(EVO_EXTENSION_NAME "libguile-evomotion${CMAKE_SHARED_MODULE_SUFFIX}")
set(EVO_INSTALLED_EXTENSION "${EVO_ABS_EXTENSION_DIR}/${EVO_EXTENSION_NAME}")

# The executable: the same glue, linked in.
add_executable(evomotion main.cpp cluster_main.cpp $<TARGET_OBJECTS:evo_scheme_glue>)
target_link_libraries(evomotion PRIVATE evo_scheme_glue evo_cluster)
target_compile_definitions(evomotion PRIVATE
  EVO_VERSION="${PROJECT_VERSION}"
  EVO_BIN_TO_BUILD_SCHEME="../scheme"
  EVO_BIN_TO_INSTALLED_SCHEME="${EVO_BIN_TO_SITE}"
  EVO_INSTALLED_SCHEME_DIR="${EVO_ABS_SITE_DIR}")
# The build-tree module names the build-tree extension, so build it with the executable.
add_dependencies(evomotion guile-evomotion)

# Scheme sources: copied into build/scheme/ (re-copied when they change), plus
# (evomotion config), generated twice: finding the extension at ../lib from build/scheme/, and
# at the installed extension directory from the installed site directory (each relative to
# where the module itself was found, so a copied tree or a moved prefix loads its own).
set(EVO_SCHEME_SOURCES
  evomotion.scm
  evomotion/primitives.scm
  evomotion/errors.scm
  evomotion/markup.scm
  evomotion/operators.scm
  evomotion/genomes.scm
  evomotion/metadata.scm
  evomotion/controllers.scm
  evomotion/runs.scm
  evomotion/fitness.scm
  evomotion/creatures.scm
  evomotion/scenes.scm
  evomotion/breeding.scm
  evomotion/task-record.scm
  evomotion/tasks.scm
  evomotion/task-run.scm
  evomotion/checkpoints.scm
  evomotion/statistics.scm
  evomotion/scoring.scm
  evomotion/plots.scm
  evomotion/compare.scm
  evomotion/progress.scm
  evomotion/provenance.scm
  evomotion/result.scm
  evomotion/tune.scm
  evomotion/run-state.scm
  evomotion/observers.scm
  evomotion/tune-between.scm
  evomotion/mirror.scm
  evomotion/steady-state.scm
  evomotion/generations.scm
  evomotion/run-arguments.scm
  evomotion/resume.scm
  evomotion/evolve.scm
  evomotion/experiment.scm
  evomotion/viewer.scm
  evomotion/codegen.scm
  evomotion/ablation.scm
  evomotion/report.scm
  evomotion/report.js
  evomotion/report.css
  evomotion/edits.scm
  evomotion/live.scm
  evomotion/lineage.scm
  evomotion/descriptors.scm
  evomotion/archive.scm
  evomotion/archive-report.scm
  evomotion/archive-files.scm
  evomotion/map-elites.scm
  evomotion/humanoid.scm
  evomotion/script.scm
  evomotion/evaluation.scm
  evomotion/repl.scm
  evomotion/archive.js
  evomotion/main.scm)
foreach(src ${EVO_SCHEME_SOURCES})
  configure_file(${src} ${CMAKE_BINARY_DIR}/scheme/${src} COPYONLY)
endforeach()
file(RELATIVE_PATH EVO_EXTENSION_RELATIVE "${CMAKE_BINARY_DIR}/scheme" "${CMAKE_LIBRARY_OUTPUT_DIRECTORY}/${EVO_EXTENSION_NAME}")
set(EVO_EXTENSION_FILE "${CMAKE_LIBRARY_OUTPUT_DIRECTORY}/${EVO_EXTENSION_NAME}")
file(RELATIVE_PATH EVO_DOC_RELATIVE "${CMAKE_BINARY_DIR}/scheme" "${CMAKE_SOURCE_DIR}/docs")
file(RELATIVE_PATH EVO_EXAMPLES_RELATIVE "${CMAKE_BINARY_DIR}/scheme" "${CMAKE_SOURCE_DIR}/examples")
file(RELATIVE_PATH EVO_DATA_RELATIVE "${CMAKE_BINARY_DIR}/scheme" "${CMAKE_SOURCE_DIR}/data")
set(EVO_DOC_DIR "${CMAKE_SOURCE_DIR}/docs")
set(EVO_EXAMPLES_DIR "${CMAKE_SOURCE_DIR}/examples")
set(EVO_DATA_DIR "${CMAKE_SOURCE_DIR}/data")
configure_file(evomotion/config.scm.in ${CMAKE_BINARY_DIR}/scheme/evomotion/config.scm @ONLY)
set(EVO_EXTENSION_RELATIVE "${EVO_SITE_TO_EXTENSION}/${EVO_EXTENSION_NAME}")
set(EVO_EXTENSION_FILE "${EVO_INSTALLED_EXTENSION}")
file(RELATIVE_PATH EVO_DOC_RELATIVE "${EVO_ABS_SITE_DIR}" "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DOCDIR}")
set(EVO_EXAMPLES_RELATIVE "${EVO_DOC_RELATIVE}/examples")
file(RELATIVE_PATH EVO_DATA_RELATIVE "${EVO_ABS_SITE_DIR}" "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/evomotion")
set(EVO_DOC_DIR "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DOCDIR}")
set(EVO_EXAMPLES_DIR "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DOCDIR}/examples")
set(EVO_DATA_DIR "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/evomotion")
configure_file(evomotion/config.scm.in ${CMAKE_CURRENT_BINARY_DIR}/install/evomotion/config.scm @ONLY)

# Compiled modules (docs/scheme.md, "Compiled modules"): every module but (evomotion config)
# (generated twice, and kept interpreted so that no compiled module can carry one tree's
# paths into another) compiled to bytecode by the executable itself, into build/scheme-ccache/
# (found beside build/scheme/) and installed into lib/guile/3.0/site-ccache/. One command
# compiles them all when any module changes: a module's macros may come from another one.
# Not in the sanitizer and fuzzer builds, which run the modules interpreted.
set(EVO_COMPILE_SCHEME_DEFAULT ON)
if(EVO_SANITIZE OR EVO_FUZZ)
  set(EVO_COMPILE_SCHEME_DEFAULT OFF)
endif()
option(EVO_COMPILE_SCHEME "Compile the (evomotion) Scheme modules to bytecode at build time" ${EVO_COMPILE_SCHEME_DEFAULT})
set(EVO_INSTALL_CCACHE_DIR "lib/guile/${GUILE_EFFECTIVE_VERSION}/site-ccache" CACHE PATH
    "Where cmake --install puts the compiled (evomotion) modules (relative: to the prefix)")
if(IS_ABSOLUTE "${EVO_INSTALL_CCACHE_DIR}")
  set(EVO_ABS_CCACHE_DIR "${EVO_INSTALL_CCACHE_DIR}")
else()
  set(EVO_ABS_CCACHE_DIR "${CMAKE_INSTALL_PREFIX}/${EVO_INSTALL_CCACHE_DIR}")
endif()
file(RELATIVE_PATH EVO_BIN_TO_CCACHE "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}" "${EVO_ABS_CCACHE_DIR}")
target_compile_definitions(evomotion PRIVATE
  EVO_BIN_TO_BUILD_CCACHE="../scheme-ccache"
  EVO_BIN_TO_INSTALLED_CCACHE="${EVO_BIN_TO_CCACHE}")
if(EVO_COMPILE_SCHEME)
  set(EVO_COMPILED_MODULES)
  set(EVO_COMPILED_OUTPUTS)
  set(EVO_COMPILED_INPUTS)
  foreach(src ${EVO_SCHEME_SOURCES})
    if(src MATCHES "[.]scm$")
      string(REGEX REPLACE "[.]scm$" ".go" go "${src}")
      list(APPEND EVO_COMPILED_MODULES "${src}")
      list(APPEND EVO_COMPILED_OUTPUTS "${CMAKE_BINARY_DIR}/scheme-ccache/${go}")
      list(APPEND EVO_COMPILED_INPUTS "${CMAKE_BINARY_DIR}/scheme/${src}")
    endif()
  endforeach()
  add_custom_command(
    OUTPUT ${EVO_COMPILED_OUTPUTS}
    COMMAND ${CMAKE_COMMAND} -E env GUILE_AUTO_COMPILE=0 $<TARGET_FILE:evomotion>
            ${CMAKE_SOURCE_DIR}/tools/compile-modules.scm ${CMAKE_BINARY_DIR}/scheme
            ${CMAKE_BINARY_DIR}/scheme-ccache ${EVO_COMPILED_MODULES}
    DEPENDS ${EVO_COMPILED_INPUTS} ${CMAKE_BINARY_DIR}/scheme/evomotion/config.scm
            ${CMAKE_SOURCE_DIR}/tools/compile-modules.scm
    COMMENT "Compiling the (evomotion) Scheme modules"
    VERBATIM)
  # The executable runs the compiler, so it is built first; its own changes do not recompile
  # the modules (they name the primitives, which are looked up when they run).
  add_custom_target(evomotion-modules ALL DEPENDS ${EVO_COMPILED_OUTPUTS})
  add_dependencies(evomotion-modules evomotion)
  foreach(src ${EVO_COMPILED_MODULES})
    string(REGEX REPLACE "[.]scm$" ".go" go "${src}")
    get_filename_component(godir "${go}" DIRECTORY)
    install(FILES ${CMAKE_BINARY_DIR}/scheme-ccache/${go} DESTINATION ${EVO_INSTALL_CCACHE_DIR}/${godir})
  endforeach()
endif()

install(TARGETS evomotion RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS guile-evomotion LIBRARY DESTINATION ${EVO_INSTALL_EXTENSION_DIR})
install(FILES evomotion.scm DESTINATION ${EVO_INSTALL_SITE_DIR})
foreach(src ${EVO_SCHEME_SOURCES})
  if(src MATCHES "^evomotion/")
    install(FILES ${src} DESTINATION ${EVO_INSTALL_SITE_DIR}/evomotion)
  endif()
endforeach()
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/install/evomotion/config.scm
        DESTINATION ${EVO_INSTALL_SITE_DIR}/evomotion)

# The documentation, the examples and the man page, so that --help, the REPL's greeting and
# `man evomotion` point at files that exist once installed.
install(DIRECTORY ${CMAKE_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}
        PATTERN "evomotion.1" EXCLUDE)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/examples/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples
        PATTERN "CMakeLists.txt" EXCLUDE PATTERN "*.cpp" EXCLUDE)
install(FILES ${CMAKE_SOURCE_DIR}/docs/evomotion.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
# The data users' scripts and the examples read (figures, clips, their licences): data/.
install(DIRECTORY ${CMAKE_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/evomotion)
