# evo_xml: the thesis's XML formats (appendix B controllers, appendix D configuration) on
# tinyxml2. Part of the scheme layer's C++ side but free of Guile, so it can be tested and
# fuzzed on its own. Included from scheme/CMakeLists.txt. See docs/xml.md.
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)

add_library(evo_xml STATIC
  ${CMAKE_CURRENT_LIST_DIR}/xml_document.cpp
  ${CMAKE_CURRENT_LIST_DIR}/xml_config.cpp
  ${CMAKE_CURRENT_LIST_DIR}/xml_controller.cpp)
target_include_directories(evo_xml PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(evo_xml PUBLIC evo_interp evo_sim PRIVATE PkgConfig::TINYXML2)
set_target_properties(evo_xml PROPERTIES POSITION_INDEPENDENT_CODE ON)

# test-xml: Catch2 v2 tests in tests/xml/. evo_test_main is defined later (tests/ is added
# after scheme/); target_link_libraries resolves target names at generate time, so naming it
# here is fine. enable_testing() here too: the top level enables testing only after adding
# scheme/, and without it this directory gets no CTestTestfile for ctest to find test-xml in.
if(EVO_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 REQUIRED)
  include(Catch)
  file(GLOB EVO_TEST_XML CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/xml/test_*.cpp)
  add_executable(test-xml ${EVO_TEST_XML})
  target_link_libraries(test-xml PRIVATE evo_xml evo_sim evo_test_main)
  catch_discover_tests(test-xml DISCOVERY_MODE PRE_TEST TEST_PREFIX "xml: ")
endif()
