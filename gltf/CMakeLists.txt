# gltf: glTF 2.0 export of runs (target evo_gltf). Links sim and Debian's TinyGLTF (a shared
# library there, with its JSON writer inside); nothing else links TinyGLTF. docs/gltf.md.
pkg_check_modules(TINYGLTF REQUIRED IMPORTED_TARGET GLOBAL tinygltf)
add_library(evo_gltf STATIC gltf_writer.cpp)
target_include_directories(evo_gltf PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(evo_gltf PUBLIC evo_sim PRIVATE PkgConfig::TINYGLTF)
set_target_properties(evo_gltf PROPERTIES POSITION_INDEPENDENT_CODE ON)
