# interp: the genome language. Links only the standard library.
file(GLOB EVO_INTERP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(evo_interp STATIC ${EVO_INTERP_SOURCES})
target_include_directories(evo_interp PUBLIC ${CMAKE_SOURCE_DIR})
set_target_properties(evo_interp PROPERTIES POSITION_INDEPENDENT_CODE ON)
