# App tests: the window-less state classes (Catch2), and the real UI under Xvfb.
if(TARGET fluorosim)
  add_executable(fluorosim_appstate_tests ${PROJECT_SOURCE_DIR}/tests/main.cpp test_appstate.cpp test_scene_write.cpp
                 test_view_state.cpp test_depth_toggle.cpp test_hypotheses.cpp test_autosave.cpp
                 test_pending_action.cpp test_lesson_text.cpp test_contrast.cpp
                 test_colormaps.cpp test_settings.cpp test_lesson_progress.cpp)
  target_link_libraries(fluorosim_appstate_tests PRIVATE fluorosim_app_state Catch2::Catch2)
  target_include_directories(fluorosim_appstate_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(fluorosim_appstate_tests PRIVATE FLUOROSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(fluorosim_appstate_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} EXTRA_ARGS --warn NoTests)

  # Screenshot checker: compares the window's panels against the CLI's rendering.
  add_executable(fluorosim_screenshot_check screenshot_check.cpp)
  target_link_libraries(fluorosim_screenshot_check PRIVATE fluorosim_app_state)
  target_include_directories(fluorosim_screenshot_check PRIVATE ${PROJECT_SOURCE_DIR} ${STB_INCLUDE_DIR})
  add_test(NAME gui_screenshot
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/screenshot_test.sh $<TARGET_FILE:fluorosim> $<TARGET_FILE:fluorosim-cli>
                   $<TARGET_FILE:fluorosim_screenshot_check> ${CMAKE_CURRENT_SOURCE_DIR}/screenshot_scene.json
                   ${CMAKE_CURRENT_BINARY_DIR}/screenshot)
  set_tests_properties(gui_screenshot PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS gui)

  # The app killed (SIGKILL) after an edit, in a lesson and during a long render, then restored from its autosave.
  add_test(NAME gui_crash_recovery
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/crash_recovery_test.sh $<TARGET_FILE:fluorosim>
                   ${CMAKE_CURRENT_SOURCE_DIR}/screenshot_scene.json ${CMAKE_CURRENT_BINARY_DIR}/crash_recovery)
  set_tests_properties(gui_crash_recovery PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS gui
                       ENVIRONMENT "FLUOROSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

  # The lesson panel docked beside the views, and a lesson reopened at the step the settings kept (issue 23).
  add_test(NAME gui_lesson_progress
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lesson_progress_test.sh $<TARGET_FILE:fluorosim>
                   ${CMAKE_CURRENT_BINARY_DIR}/lesson_progress)
  set_tests_properties(gui_lesson_progress PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS gui
                       ENVIRONMENT "FLUOROSIM_LESSONS_DIR=${PROJECT_SOURCE_DIR}/lessons")
endif()
