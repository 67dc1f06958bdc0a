find_package(benchmark REQUIRED)
# Each bench/*_bench.cpp is one Google Benchmark binary linked against every library.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE lancer_cli benchmark::benchmark)
  # bench/ for the shared scene makers (mesh/icosphere.h).
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE LANCER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()

# Peers, each built only when it can be: Embree 3 (libembree-dev) and POV-Ray (run at run time).
add_subdirectory(embree)
add_subdirectory(povray)
add_subdirectory(e2e)
add_subdirectory(mesh)
