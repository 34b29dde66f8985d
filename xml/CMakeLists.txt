# xml: the thesis's XML formats (appendix B controllers, appendix D configuration) on
# tinyxml2 (target evo_xml). Links evo_interp and evo_sim (for the creature and world types),
# never Guile, so it is tested (test-xml, tests/xml/) and fuzzed on its own; only the scheme
# layer links it. See docs/xml.md.
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)

add_library(evo_xml STATIC document.cpp config.cpp controller.cpp)
target_include_directories(evo_xml PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(evo_xml PUBLIC evo_interp evo_sim PRIVATE PkgConfig::TINYXML2)
set_target_properties(evo_xml PROPERTIES POSITION_INDEPENDENT_CODE ON)
