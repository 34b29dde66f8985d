cmake_minimum_required(VERSION 3.22)
project(evomotion VERSION 0.1.0 LANGUAGES C CXX)

# Layers and what they may link (enforced by the targets below):
#   interp  - the standard library only
#   opt     - Eigen (CMA-ES) and the standard library only
#   sim     - interp + ODE
#   cluster - sim + MPI
#   gltf    - sim + TinyGLTF
#   scheme  - everything + Guile
#   viewer  - sim + GLFW/OpenGL

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Release or Debug" FORCE)
endif()
set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS Release Debug RelWithDebInfo)

option(EVO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EVO_BUILD_TESTS "Build the tests" ON)
option(EVO_BUILD_BENCH "Build the benchmarks" ON)
# A fuzzing tree (clang only): interp, sim, evo_xml and the libFuzzer targets of tests/fuzz/,
# nothing else. See docs/reliability.md and tools/fuzz.
option(EVO_FUZZ "Build only the libFuzzer targets, with clang, ASan and UBSan" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Determinism: no fused multiply-add contraction, same results on every build type.
add_compile_options(-Wall -Wextra -ffp-contract=off)
if(EVO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(EVO_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

add_subdirectory(interp)
if(EXISTS ${CMAKE_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)
endif()
# The thesis's XML formats (evo_xml: sim + tinyxml2), below the scheme layer that offers them.
add_subdirectory(xml)
if(EVO_FUZZ)
  set(EVO_BUILD_TESTS OFF)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(cluster)
# Numerical optimisation (evo_opt: CMA-ES over Eigen), below the scheme layer's tune.
add_subdirectory(opt)
# glTF export (evo_gltf: sim + TinyGLTF), below the scheme layer that offers it.
if(EXISTS ${CMAKE_SOURCE_DIR}/gltf/CMakeLists.txt)
  add_subdirectory(gltf)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/scheme/CMakeLists.txt)
  add_subdirectory(scheme)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/viewer/CMakeLists.txt)
  add_subdirectory(viewer)
endif()
add_subdirectory(examples)

if(EVO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EVO_BUILD_BENCH)
  add_subdirectory(bench)
endif()
