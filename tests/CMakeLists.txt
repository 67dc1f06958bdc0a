# File tests: every scene under tests/scenes carries its expectations inline.
add_test(NAME scene_files
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_scene_tests.py
          --lancer $<TARGET_FILE:lancer> --root ${CMAKE_CURRENT_SOURCE_DIR}/scenes
          --catalogue ${CMAKE_SOURCE_DIR}/docs/language.md)
