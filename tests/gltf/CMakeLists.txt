# glTF export tests (docs/gltf.md).
file(GLOB EVO_TEST_GLTF CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(test-gltf ${EVO_TEST_GLTF})
target_include_directories(test-gltf PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(test-gltf PRIVATE evo_gltf evo_test_main PkgConfig::TINYGLTF)
catch_discover_tests(test-gltf DISCOVERY_MODE PRE_TEST TEST_PREFIX "gltf: ")

add_executable(gltf-fixture gltf_fixture.cpp)
target_include_directories(gltf-fixture PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(gltf-fixture PRIVATE evo_gltf)
target_compile_definitions(gltf-fixture PRIVATE
  EVO_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data"
  EVO_DATA="${CMAKE_SOURCE_DIR}/data"
  EVO_MOCAP_DATA="${CMAKE_SOURCE_DIR}/data/mocap")

# The outside readers, on the files gltf-fixture writes into build/tests/gltf/files (fixture
# "gltf-files"): Blender's own importer (tests/gltf/blender_check.py) and the Khronos glTF
# validator from npm (tests/js/validate-gltf.js, installed by the "js-tools" fixture with
# npm ci into build/js). A missing blender, node or npm fails the test, never skips it:
# tools/install-deps installs them.
set(EVO_GLTF_FILES ${CMAKE_CURRENT_BINARY_DIR}/files)
add_test(NAME "gltf files: gltf-fixture writes the Sims, beam, mocap and DeepMimic humanoid runs"
         COMMAND gltf-fixture ${EVO_GLTF_FILES})
set_tests_properties("gltf files: gltf-fixture writes the Sims, beam, mocap and DeepMimic humanoid runs" PROPERTIES FIXTURES_SETUP gltf-files)

add_test(NAME "js tools: npm ci installs gltf-validator and playwright-core into the build tree"
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/js/install ${CMAKE_BINARY_DIR}/js)
set_tests_properties("js tools: npm ci installs gltf-validator and playwright-core into the build tree"
                     PROPERTIES FIXTURES_SETUP js-tools TIMEOUT 300 RESOURCE_LOCK js-tools)

add_test(NAME "gltf blender: Blender's importer reads every file; bones as named, body poses within 1e-4"
         COMMAND bash -c "command -v blender > /dev/null || { echo 'blender not found: tools/install-deps installs it' >&2; exit 1; }; exec blender -b --factory-startup -noaudio --python-exit-code 1 -P \"$0\" -- \"$1/sims.glb\" \"$1/sims\" \"$1/beam.gltf\" \"$1/beam\" \"$1/mocap.glb\" \"$1/mocap\" \"$1/mocap.gltf\" \"$1/mocap\" \"$1/humanoid.glb\" \"$1/humanoid\""
                 ${CMAKE_CURRENT_SOURCE_DIR}/blender_check.py ${EVO_GLTF_FILES})
set_tests_properties("gltf blender: Blender's importer reads every file; bones as named, body poses within 1e-4"
                     PROPERTIES FIXTURES_REQUIRED gltf-files TIMEOUT 120)

add_test(NAME "gltf validator: every file passes the Khronos glTF validator with no error or warning"
         COMMAND bash -c "command -v node > /dev/null || { echo 'node not found: tools/install-deps installs nodejs' >&2; exit 1; }; exec node \"$0\" \"$1\"/*.glb \"$1\"/*.gltf"
                 ${CMAKE_SOURCE_DIR}/tests/js/validate-gltf.js ${EVO_GLTF_FILES})
set_tests_properties("gltf validator: every file passes the Khronos glTF validator with no error or warning"
                     PROPERTIES FIXTURES_REQUIRED "gltf-files;js-tools" TIMEOUT 60
                                ENVIRONMENT "NODE_PATH=${CMAKE_BINARY_DIR}/js/node_modules")
add_test(NAME "gltf validator: rejects a truncated file (so the check above can fail)"
         COMMAND node ${CMAKE_SOURCE_DIR}/tests/js/validate-gltf.js ${EVO_GLTF_FILES}/broken/sims-truncated.glb)
set_tests_properties("gltf validator: rejects a truncated file (so the check above can fail)"
                     PROPERTIES FIXTURES_REQUIRED "gltf-files;js-tools" TIMEOUT 60
                                PASS_REGULAR_EXPRESSION "sims-truncated.glb: [1-9][0-9]* errors.*GLB_UNEXPECTED_END_OF_CHUNK_DATA"
                                ENVIRONMENT "NODE_PATH=${CMAKE_BINARY_DIR}/js/node_modules")
