# Lancer's BVH against Embree 3 on the same spheres and primary rays. Built only when Embree 3
# is installed (Debian: libembree-dev); include with add_subdirectory(embree) from
# bench/CMakeLists.txt. Needs lancer_accel, lancer_render and lancer_lang (the OBJ reader), not lancer_cli.
find_package(embree 3 QUIET)
if(embree_FOUND)
  add_executable(embree_compare embree_compare.cpp)
  target_link_libraries(embree_compare PRIVATE lancer_render lancer_accel lancer_lang embree
                                               Threads::Threads)
  target_include_directories(embree_compare PRIVATE ${CMAKE_SOURCE_DIR}/bench)
  set_target_properties(embree_compare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
else()
  message(STATUS "Embree 3 not found: bench/embree/embree_compare is not built")
endif()
