# viewer: draws what sim emits. Links evo_sim, GLFW and OpenGL; never Guile.
#   evo_plot   - fitness-history SVG and text sparklines: no GL, so the scheme layer can
#                always link it (plot.hpp)
#   evo_viewer - renderer, offscreen files (PNG, ffmpeg clips), the GL thread and the live
#                window (viewer.hpp)
# See docs/viewer.md.
add_library(evo_plot STATIC plot.cpp)
target_include_directories(evo_plot PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(evo_plot PUBLIC evo_interp)
set_target_properties(evo_plot PROPERTIES POSITION_INDEPENDENT_CODE ON)

pkg_check_modules(GLFW3 IMPORTED_TARGET glfw3)
pkg_check_modules(STB IMPORTED_TARGET GLOBAL stb)
find_package(OpenGL)
if(NOT GLFW3_FOUND OR NOT STB_FOUND OR NOT OPENGL_FOUND OR NOT TARGET evo_sim)
  message(WARNING "viewer: evo_viewer not built (needs evo_sim, glfw3, stb and OpenGL: tools/install-deps)")
  return()
endif()

add_library(evo_viewer STATIC
  recording.cpp
  camera.cpp
  renderer.cpp
  offscreen.cpp
  live_window.cpp
  gl_thread.cpp)
target_include_directories(evo_viewer PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(evo_viewer PUBLIC evo_sim PRIVATE PkgConfig::GLFW3 PkgConfig::STB OpenGL::GL Threads::Threads)
set_target_properties(evo_viewer PROPERTIES POSITION_INDEPENDENT_CODE ON)
