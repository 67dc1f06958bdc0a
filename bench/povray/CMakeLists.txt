# Renders one scene with Lancer and with POV-Ray 3.7 and compares the pixels. Include with
# add_subdirectory(povray) from bench/CMakeLists.txt; needs only lancer_render. The tool runs
# the povray executable it finds on PATH at run time.
add_executable(povray_compare povray_compare.cpp)
target_link_libraries(povray_compare PRIVATE lancer_render)
set_target_properties(povray_compare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
