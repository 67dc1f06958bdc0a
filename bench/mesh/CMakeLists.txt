# The mesh benchmarks' input: icosphere_obj writes a geodesic sphere as an OBJ file (for
# scripts/bench.sh); bench/mesh/icosphere.h is shared with embree_compare and povray_compare.
add_executable(icosphere_obj icosphere_obj.cpp)
target_include_directories(icosphere_obj PRIVATE ${CMAKE_SOURCE_DIR}/bench)
set_target_properties(icosphere_obj PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
