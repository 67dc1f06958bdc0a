# Renders one scene with Lancer and with POV-Ray 3.7 and compares the pixels. Include with
# add_subdirectory(povray) from bench/CMakeLists.txt; needs lancer_render, and lancer_lang for
# the OBJ reader. The tool runs the povray executable it finds on PATH at run time.
add_executable(povray_compare povray_compare.cpp)
target_link_libraries(povray_compare PRIVATE lancer_render lancer_lang)
target_include_directories(povray_compare PRIVATE ${CMAKE_SOURCE_DIR}/bench)
set_target_properties(povray_compare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
