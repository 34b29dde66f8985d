# scheme: the Guile module (evomotion), its extension libguile-evomotion and the evomotion
# executable. Links everything below it plus Guile. See docs/scheme.md.
#
# The C++ glue is compiled once (evo_scheme_glue) and used twice:
#   - libguile-evomotion.so, a Guile extension that (evomotion primitives) loads with
#     load-extension when the module is used from a plain `guile`;
#   - build/bin/evomotion, which links the glue statically and registers it with
#     scm_c_register_extension under the very path strings the module asks for, so the same
#     load-extension call finds it without dlopen.
include(${CMAKE_CURRENT_SOURCE_DIR}/xml.cmake)
pkg_check_modules(GUILE REQUIRED IMPORTED_TARGET guile-3.0)
pkg_get_variable(GUILE_PC_SITEDIR guile-3.0 sitedir)
pkg_get_variable(GUILE_PC_EXTENSIONDIR guile-3.0 extensiondir)

set(EVO_GUILE_SITE_DIR "${GUILE_PC_SITEDIR}" CACHE PATH
    "Where cmake --install puts the (evomotion) Scheme modules (default: Guile's sitedir)")
set(EVO_GUILE_EXTENSION_DIR "${GUILE_PC_EXTENSIONDIR}" CACHE PATH
    "Where cmake --install puts libguile-evomotion (default: Guile's extensiondir)")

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
target_link_libraries(evo_scheme_glue PUBLIC evo_interp evo_sim evo_xml PkgConfig::GUILE)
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

set(EVO_INSTALLED_EXTENSION "${EVO_GUILE_EXTENSION_DIR}/libguile-evomotion${CMAKE_SHARED_MODULE_SUFFIX}")

# The executable: the same glue, linked in.
add_executable(evomotion main.cpp $<TARGET_OBJECTS:evo_scheme_glue>)
target_link_libraries(evomotion PRIVATE evo_scheme_glue)
target_compile_definitions(evomotion PRIVATE
  EVO_VERSION="${PROJECT_VERSION}"
  EVO_BUILD_EXTENSION="$<TARGET_FILE:guile-evomotion>"
  EVO_INSTALLED_EXTENSION="${EVO_INSTALLED_EXTENSION}"
  EVO_BUILD_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  EVO_BUILD_SCHEME_DIR="${CMAKE_BINARY_DIR}/scheme"
  EVO_INSTALLED_SCHEME_DIR="${EVO_GUILE_SITE_DIR}")
# The build-tree module names the build-tree extension, so build it with the executable.
add_dependencies(evomotion guile-evomotion)

# Scheme sources: copied into build/scheme/ (re-copied when they change), plus
# (evomotion config), generated twice: naming the build-tree extension for build/scheme/ and
# the installed one for the installed module.
set(EVO_SCHEME_SOURCES
  evomotion.scm
  evomotion/primitives.scm
  evomotion/errors.scm
  evomotion/operators.scm
  evomotion/genomes.scm
  evomotion/controllers.scm
  evomotion/runs.scm
  evomotion/fitness.scm
  evomotion/tasks.scm
  evomotion/checkpoints.scm
  evomotion/evolve.scm
  evomotion/experiment.scm
  evomotion/viewer.scm
  evomotion/codegen.scm
  evomotion/ablation.scm
  evomotion/edits.scm
  evomotion/live.scm
  evomotion/lineage.scm
  evomotion/main.scm)
foreach(src ${EVO_SCHEME_SOURCES})
  configure_file(${src} ${CMAKE_BINARY_DIR}/scheme/${src} COPYONLY)
endforeach()
# configure_file fills @VARS@, file(GENERATE) then evaluates the generator expression.
set(EVO_EXTENSION_FILE "$<TARGET_FILE:guile-evomotion>")
configure_file(evomotion/config.scm.in ${CMAKE_CURRENT_BINARY_DIR}/build-config.scm.gen @ONLY)
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/scheme/evomotion/config.scm
     INPUT ${CMAKE_CURRENT_BINARY_DIR}/build-config.scm.gen)
set(EVO_EXTENSION_FILE "${EVO_INSTALLED_EXTENSION}")
configure_file(evomotion/config.scm.in ${CMAKE_CURRENT_BINARY_DIR}/install/evomotion/config.scm @ONLY)

install(TARGETS evomotion RUNTIME DESTINATION bin)
install(TARGETS guile-evomotion LIBRARY DESTINATION ${EVO_GUILE_EXTENSION_DIR})
install(FILES evomotion.scm DESTINATION ${EVO_GUILE_SITE_DIR})
foreach(src ${EVO_SCHEME_SOURCES})
  if(src MATCHES "^evomotion/")
    install(FILES ${src} DESTINATION ${EVO_GUILE_SITE_DIR}/evomotion)
  endif()
endforeach()
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/install/evomotion/config.scm
        DESTINATION ${EVO_GUILE_SITE_DIR}/evomotion)
