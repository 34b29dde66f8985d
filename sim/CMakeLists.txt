# sim: the ODE simulator layer. Links interp and ODE only (never Guile or GL).
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
file(GLOB EVO_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(evo_sim STATIC ${EVO_SIM_SOURCES})
target_include_directories(evo_sim PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(evo_sim PUBLIC evo_interp PRIVATE PkgConfig::ODE Threads::Threads)
set_target_properties(evo_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
