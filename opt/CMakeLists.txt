# opt: numerical optimisation (CMA-ES, docs/tuning-constants.md). Links Eigen (header only,
# kept out of the contract header opt/opt.hpp) and the standard library, nothing else.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
file(GLOB EVO_OPT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(evo_opt STATIC ${EVO_OPT_SOURCES})
target_include_directories(evo_opt PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(evo_opt PRIVATE Eigen3::Eigen)
set_target_properties(evo_opt PROPERTIES POSITION_INDEPENDENT_CODE ON)
