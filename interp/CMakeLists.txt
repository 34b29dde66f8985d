# interp: the genome language. Links only the standard library.
file(GLOB EVO_INTERP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(evo_interp STATIC ${EVO_INTERP_SOURCES})
target_include_directories(evo_interp PUBLIC ${CMAKE_SOURCE_DIR})
set_target_properties(evo_interp PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Program::eval_rows' AVX kernel (used only where the processor has AVX: Program::avx_rows).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/program_avx.cpp PROPERTIES COMPILE_OPTIONS "-mavx")
endif()
