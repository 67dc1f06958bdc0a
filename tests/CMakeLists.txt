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
  # Animations and MPI (tests/animation_test.cpp): mpirun, and lancer built without MPI.
  if(TARGET lancer_without_mpi)
    target_compile_definitions(file_tests PRIVATE LANCER_MPIRUN="${MPIEXEC_EXECUTABLE}"
                               LANCER_WITHOUT_MPI="$<TARGET_FILE:lancer_without_mpi>")
    add_dependencies(file_tests lancer_without_mpi)
  endif()
  gtest_discover_tests(file_tests DISCOVERY_TIMEOUT 60)
endif()

# The editors and the browser preview, driven by real clients; scripts/install-deps.sh --test
# installs them (and runs `npm ci` in tests/node), so a missing one fails here, never skips.
find_program(LANCER_NODE node REQUIRED)
find_program(LANCER_NVIM nvim REQUIRED)
find_program(LANCER_CHROMIUM chromium REQUIRED)
add_test(NAME editors.neovim_lsp
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/editors/neovim_test.sh $<TARGET_FILE:lancer>)
add_test(NAME editors.vscode_grammar
         COMMAND ${LANCER_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/node/grammar_test.js ${CMAKE_SOURCE_DIR})
add_test(NAME watch.browser
         COMMAND ${LANCER_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/node/browser_test.js $<TARGET_FILE:lancer>)
set_tests_properties(watch.browser PROPERTIES TIMEOUT 240 ENVIRONMENT LANCER_CHROMIUM=${LANCER_CHROMIUM})
set_tests_properties(editors.neovim_lsp editors.vscode_grammar PROPERTIES TIMEOUT 120)
add_test(NAME watch.cancel
         COMMAND ${LANCER_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/node/watch_cancel_test.js $<TARGET_FILE:lancer> ${CMAKE_SOURCE_DIR})
set_tests_properties(watch.cancel PROPERTIES TIMEOUT 240)
add_test(NAME watch.include
         COMMAND ${LANCER_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/node/watch_include_test.js $<TARGET_FILE:lancer>)
set_tests_properties(watch.include PROPERTIES TIMEOUT 180)
# The baseline binary holds AVX instructions only in the AVX2 walks (src/accel/wide_avx2.cpp).
add_test(NAME simd.baseline_has_no_avx
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/simd/baseline_has_no_avx_test.sh $<TARGET_FILE:lancer>)
