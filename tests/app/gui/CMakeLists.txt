# App tests: the window-less state classes (Catch2), and the real UI under Xvfb.
if(TARGET fluorosim)
  add_executable(fluorosim_appstate_tests ${PROJECT_SOURCE_DIR}/tests/main.cpp test_appstate.cpp test_scene_write.cpp
                 test_view_state.cpp test_depth_toggle.cpp test_hypotheses.cpp test_autosave.cpp
                 test_pending_action.cpp test_lesson_text.cpp test_contrast.cpp
                 test_colormaps.cpp test_settings.cpp test_figure.cpp test_desktop.cpp
                 test_primer_numbers.cpp test_lesson_progress.cpp test_tooltips.cpp)
  target_link_libraries(fluorosim_appstate_tests PRIVATE fluorosim_app_state Catch2::Catch2)
  target_include_directories(fluorosim_appstate_tests PRIVATE ${PROJECT_SOURCE_DIR} ${STB_INCLUDE_DIR})
  target_compile_definitions(fluorosim_appstate_tests PRIVATE FLUOROSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(fluorosim_appstate_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} EXTRA_ARGS --warn NoTests)

  # A checker program and the script that runs the real app under Xvfb and then the checker on what it saved
  # against the CLI's rendering of the same scene: ctest NAME, skipped (77) without X or OpenGL.
  function(fluorosim_gui_check_test name script checker)
    add_executable(${checker} ${ARGN})
    target_link_libraries(${checker} PRIVATE fluorosim_app_state)
    target_include_directories(${checker} PRIVATE ${PROJECT_SOURCE_DIR} ${STB_INCLUDE_DIR})
    add_test(NAME ${name}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:fluorosim> $<TARGET_FILE:fluorosim-cli>
                     $<TARGET_FILE:${checker}> ${CMAKE_CURRENT_SOURCE_DIR}/screenshot_scene.json
                     ${CMAKE_CURRENT_BINARY_DIR}/${name})
    set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS gui)
  endfunction()
  # The screenshot: both views drawn, the image view showing the CLI's rendering.
  fluorosim_gui_check_test(gui_screenshot screenshot_test.sh fluorosim_screenshot_check screenshot_check.cpp)
  # File > Save figure from the command line: size, colours and the scale bar.
  fluorosim_gui_check_test(gui_save_figure figure_test.sh fluorosim_figure_check figure_check.cpp)

  # The desktop's file dialog with a fake zenity: a path, cancel, failure, absent, disabled.
  add_test(NAME gui_native_dialog
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/native_dialog_test.sh $<TARGET_FILE:fluorosim>
                   ${CMAKE_CURRENT_SOURCE_DIR}/screenshot_scene.json ${CMAKE_CURRENT_BINARY_DIR}/native_dialog)
  set_tests_properties(gui_native_dialog PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS gui)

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
