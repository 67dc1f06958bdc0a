# libFuzzer targets (clang only): configure with
#   cmake -S . -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DLANCER_FUZZ=ON \
#         -DLANCER_SANITIZE=address,undefined -DBUILD_TESTING=OFF -DLANCER_BENCHMARKS=OFF
# or run scripts/fuzz.sh, which does that and runs each target on the test scenes.
foreach(target front_end_fuzz render_fuzz)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE lancer_lang lancer_render)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
