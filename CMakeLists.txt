cmake_minimum_required(VERSION 3.25)
project(lancer VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(LANCER_WERROR "Treat warnings as errors" ON)
option(LANCER_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(LANCER_FUZZ "Build the libFuzzer targets (clang only)" OFF)
set(LANCER_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined or thread")

add_compile_options(-Wall -Wextra)
# GCC 12 at -O3 reports false -Wrestrict positives inside std::string (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()
if(LANCER_WERROR)
  add_compile_options(-Werror)
endif()
if(LANCER_SANITIZE)
  add_compile_options(-fsanitize=${LANCER_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${LANCER_SANITIZE})
endif()

if(LANCER_FUZZ)
  # Coverage instrumentation for every library; the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Threads REQUIRED)
find_package(PNG REQUIRED)
include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# lancer_library(NAME DEPS...): src/NAME/*.cpp (minus tests) as lancer_NAME, and its
# src/NAME/*_test.cpp as the test binary NAME_test.
function(lancer_library name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*_test.cpp)
  list(REMOVE_ITEM sources ${tests} ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/main.cpp)
  add_library(lancer_${name} STATIC ${sources})
  target_include_directories(lancer_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(lancer_${name} PUBLIC ${ARGN})
  if(tests AND BUILD_TESTING)
    add_executable(${name}_test ${tests})
    target_link_libraries(${name}_test PRIVATE lancer_${name} GTest::gtest_main)
    target_compile_definitions(${name}_test PRIVATE LANCER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

lancer_library(base Threads::Threads)
lancer_library(geometry)
lancer_library(scene lancer_geometry)
lancer_library(lang lancer_base lancer_scene PNG::PNG)
# The standard library of scenes (include "colors.scn"): found next to an installed binary,
# else in the source tree (a binary of the build tree).
include(GNUInstallDirs)
file(RELATIVE_PATH lancer_stdlib_from_binary "${CMAKE_INSTALL_FULL_BINDIR}"
     "${CMAKE_INSTALL_FULL_DATADIR}/lancer/stdlib")
target_compile_definitions(lancer_lang PRIVATE
  LANCER_STDLIB_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/stdlib"
  LANCER_STDLIB_FROM_BINARY="${lancer_stdlib_from_binary}")
lancer_library(shapes lancer_geometry)
lancer_library(accel lancer_shapes lancer_base)
lancer_library(render lancer_accel lancer_scene lancer_base PNG::PNG)
lancer_library(cli lancer_lang lancer_render)

add_executable(lancer src/cli/main.cpp)
target_link_libraries(lancer PRIVATE lancer_cli)
set_target_properties(lancer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS lancer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY stdlib/ DESTINATION ${CMAKE_INSTALL_DATADIR}/lancer/stdlib FILES_MATCHING PATTERN "*.scn")

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(LANCER_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(LANCER_FUZZ)
  add_subdirectory(fuzz)
endif()
