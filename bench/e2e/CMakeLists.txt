# End-to-end comparison with POV-Ray 3.7 (scripts/bench.sh runs them): grid_scene writes the
# same sphere-grid scene as .scn and .pov, image_compare compares two images pixel by pixel,
# run_timed times a command to the microsecond and reports its peak RSS.
# Include with add_subdirectory(e2e) from bench/CMakeLists.txt.
add_executable(grid_scene grid_scene.cpp)
target_link_libraries(grid_scene PRIVATE lancer_geometry)
# bench/ for the layout it shares with render_bench (e2e/grid_layout.h).
target_include_directories(grid_scene PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_executable(image_compare image_compare.cpp)
target_link_libraries(image_compare PRIVATE lancer_render)
add_executable(run_timed run_timed.cpp)
set_target_properties(grid_scene image_compare run_timed PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                                    ${CMAKE_BINARY_DIR}/bench)
