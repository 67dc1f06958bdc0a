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
option(LANCER_MPI "Distribute renders over MPI ranks when Open MPI is found" ON)
set(LANCER_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined or thread")

add_compile_options(-Wall -Wextra)
# No maths function reports through errno here (nothing reads it after one): a square root
# is then one instruction, without the branch to the library call that would set errno for a
# negative argument. Every result is the same IEEE value.
add_compile_options(-fno-math-errno)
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
find_package(ZLIB REQUIRED)  # the PNG writer sets its compression strategy
find_package(nlohmann_json 3 REQUIRED)
# Debian's libtinyobjloader-dev ships a CMake config (and a pkg-config file); float build.
find_package(tinyobjloader CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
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

lancer_library(base Threads::Threads ${CMAKE_DL_LIBS})
lancer_library(geometry)
lancer_library(scene lancer_shapes lancer_geometry)
lancer_library(lang lancer_base lancer_scene PNG::PNG tinyobjloader::tinyobjloader)
# The standard library of scenes (include "colors.scn"): found next to an installed binary,
# else in the source tree (a binary of the build tree).
include(GNUInstallDirs)
file(RELATIVE_PATH lancer_stdlib_from_binary "${CMAKE_INSTALL_FULL_BINDIR}"
     "${CMAKE_INSTALL_FULL_DATADIR}/lancer/stdlib")
target_compile_definitions(lancer_lang PRIVATE
  LANCER_STDLIB_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/stdlib"
  LANCER_STDLIB_FROM_BINARY="${lancer_stdlib_from_binary}")
lancer_library(shapes lancer_geometry lancer_base)
lancer_library(accel lancer_shapes lancer_base)
# AVX-512 brings FMA: no multiply-add may be fused in its walk, which must round as the others.
set_source_files_properties(src/accel/packet_avx512.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
lancer_library(render lancer_accel lancer_scene lancer_base PNG::PNG ZLIB::ZLIB)
lancer_library(serve lancer_lang lancer_render nlohmann_json::nlohmann_json)
# The sanitizer presets compile at -O1, which halves their build; the ray-tracing kernels and
# their brute-force tests, where the suites spend their time, stay at -O2.
if(LANCER_SANITIZE)
  foreach(hot lancer_shapes lancer_accel lancer_render accel_test shapes_test render_test)
    if(TARGET ${hot})
      target_compile_options(${hot} PRIVATE -O2)
    endif()
  endforeach()
endif()
# Modules: what needs heavy libraries, loaded when first used (src/base/modules.h). Next to
# the binary in the build tree, in <libdir>/lancer when installed.
file(RELATIVE_PATH lancer_modules_from_binary "${CMAKE_INSTALL_FULL_BINDIR}"
     "${CMAKE_INSTALL_FULL_LIBDIR}/lancer")
target_compile_definitions(lancer_base PRIVATE
  LANCER_MODULES_FROM_BINARY="${lancer_modules_from_binary}")
# lancer-http.so: the HTTP server of `lancer watch`, on cpp-httplib (and so OpenSSL and brotli).
add_library(lancer-http MODULE src/modules/http_module.cpp)
target_include_directories(lancer-http PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(lancer-http PRIVATE PkgConfig::HTTPLIB)
set_target_properties(lancer-http PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      CXX_VISIBILITY_PRESET hidden)
install(TARGETS lancer-http LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/lancer)
# dist/: animations and MPI distribution; with MPI when LANCER_MPI is on and MPI is found.
if(LANCER_MPI)
  # The C API from C++, without the deprecated C++ bindings.
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND AND BUILD_TESTING)
    message(FATAL_ERROR "the test suite needs Open MPI (scripts/install-deps.sh --test installs "
                        "it); or configure with -DLANCER_MPI=OFF")
  endif()
endif()
lancer_library(dist lancer_lang lancer_render)
if(MPI_CXX_FOUND)
  target_compile_definitions(lancer_dist PRIVATE LANCER_HAVE_MPI=1)
  # lancer-mpi.so: the ranks' side of dist/, on MPI; it calls back into the binary, which
  # exports its symbols for it (ENABLE_EXPORTS below).
  add_library(lancer-mpi MODULE src/modules/mpi_module.cpp)
  target_include_directories(lancer-mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(lancer-mpi PRIVATE MPI::MPI_CXX)
  set_target_properties(lancer-mpi PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                        CXX_VISIBILITY_PRESET hidden)
  install(TARGETS lancer-mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/lancer)
else()
  target_compile_definitions(lancer_dist PRIVATE LANCER_HAVE_MPI=0)
  message(STATUS "Open MPI not found or LANCER_MPI off: lancer renders on one process")
endif()
lancer_library(cli lancer_lang lancer_render lancer_serve lancer_dist)

add_executable(lancer src/cli/main.cpp)
target_link_libraries(lancer PRIVATE lancer_cli)
add_dependencies(lancer lancer-http)
set_target_properties(lancer PROPERTIES ENABLE_EXPORTS ON)  # for lancer-mpi.so
if(TARGET lancer-mpi)
  add_dependencies(lancer lancer-mpi)
endif()
set_target_properties(lancer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS lancer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY stdlib/ DESTINATION ${CMAKE_INSTALL_DATADIR}/lancer/stdlib FILES_MATCHING PATTERN "*.scn")

# The same binary built without MPI, for the tests of what it does under mpirun.
if(BUILD_TESTING AND MPI_CXX_FOUND)
  file(GLOB without_mpi_sources CONFIGURE_DEPENDS src/cli/*.cpp src/dist/*.cpp)
  list(FILTER without_mpi_sources EXCLUDE REGEX "_test\\.cpp$")
  add_executable(lancer_without_mpi ${without_mpi_sources})
  target_include_directories(lancer_without_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_definitions(lancer_without_mpi PRIVATE LANCER_HAVE_MPI=0)
  target_link_libraries(lancer_without_mpi PRIVATE lancer_lang lancer_render lancer_serve)
  set_target_properties(lancer_without_mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  add_dependencies(lancer_without_mpi lancer-http)
endif()
if(TARGET serve_test)
  add_dependencies(serve_test lancer-http)  # it starts watch servers: the module beside it
endif()

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(LANCER_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(LANCER_FUZZ)
  add_subdirectory(fuzz)
endif()
