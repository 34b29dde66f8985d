# Example programs in C++. The Scheme examples (walk.scm, ...) arrive with the scheme layer.
add_executable(evo-demo genome_demo.cpp)
target_link_libraries(evo-demo PRIVATE evo_interp)
