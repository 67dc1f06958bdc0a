# File tests: every scene under tests/scenes carries its expectations inline
# (see tests/scene_files_test.cpp); golden images live in tests/golden.
file(GLOB file_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(file_tests)
  add_executable(file_tests ${file_tests})
  target_link_libraries(file_tests PRIVATE lancer_cli GTest::gtest_main util)
  target_compile_definitions(file_tests PRIVATE LANCER_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                LANCER_BINARY="$<TARGET_FILE:lancer>"
                                                LANCER_BUILD_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(file_tests lancer)
  gtest_discover_tests(file_tests DISCOVERY_TIMEOUT 60)
endif()
