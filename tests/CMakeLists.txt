include(Catch)
# CPU tests: everything that needs neither a GPU nor a GL context.
# The folders mirror the source tree; render/cuda, render/gl and app/gui are executables of their own.
file(GLOB_RECURSE FLUOROSIM_TEST_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/sampling/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/lessons/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/app/cli/*.cpp)
list(FILTER FLUOROSIM_TEST_SOURCES EXCLUDE REGEX "/tests/render/(cuda|gl)/")
add_executable(fluorosim_tests main.cpp ${FLUOROSIM_TEST_SOURCES})
target_link_libraries(fluorosim_tests PRIVATE fluorosim_lessons Catch2::Catch2 TIFF::TIFF)
target_include_directories(fluorosim_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(fluorosim_tests PRIVATE
  FLUOROSIM_CLI="$<TARGET_FILE:fluorosim-cli>"
  FLUOROSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FLUOROSIM_TEST_VERSION="${PROJECT_VERSION}")
add_dependencies(fluorosim_tests fluorosim-cli)
# --warn NoTests: a registered name that matches no test case (ctest splits names at ";") fails
# instead of passing with nothing run.
# Under the sanitizers the statistical studies tagged [slow] (many fits or Monte Carlo draws of code the other
# tests run too) are left out, so CI's sanitizer pass stays within its time.
if(FLUOROSIM_SANITIZE)
  catch_discover_tests(fluorosim_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} TEST_SPEC "~[slow]"
                       EXTRA_ARGS --warn NoTests)
else()
  catch_discover_tests(fluorosim_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} EXTRA_ARGS --warn NoTests)
endif()

# Backend test executables exist only when their backend was built.
if(TARGET fluorosim_render_cuda AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/cuda/CMakeLists.txt)
  add_subdirectory(render/cuda)
endif()
if(TARGET fluorosim_render_gl AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/gl/CMakeLists.txt)
  add_subdirectory(render/gl)
endif()
if(TARGET fluorosim AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/gui/CMakeLists.txt)
  add_subdirectory(app/gui)
endif()

# The golden check of the one-pipeline redesign (scripts/golden.sh): sample and every CPU engine's
# render, bit for bit as on the commit the redesign started from. Not under the sanitizers (slow).
if(NOT FLUOROSIM_SANITIZE AND TARGET fluorosim-cli)
  add_test(NAME golden_hashes
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/golden.sh --check ${PROJECT_SOURCE_DIR}/tests/golden/hashes.txt
                   ${CMAKE_BINARY_DIR})
  set_tests_properties(golden_hashes PROPERTIES PROCESSORS 2 TIMEOUT 1200)
endif()

# The house rules of docs/architecture.md: no source file over 600 lines, no function over 120.
find_program(FLUOROSIM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(FLUOROSIM_PYTHON3)
  add_test(NAME house_rules_sizes COMMAND ${FLUOROSIM_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check_sizes.py
                                          ${PROJECT_SOURCE_DIR})
  # Every control of app/gui/panels and app/gui/views has a tooltip (issue 23), with a self-test of the checker.
  add_test(NAME house_rules_tooltips COMMAND ${FLUOROSIM_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check_tooltips.py
                                             ${PROJECT_SOURCE_DIR})
  # Every scene file of the repository against docs/scene.schema.json, with python3-jsonschema (77: not installed).
  if(TARGET fluorosim-cli)
    add_test(NAME scene_schema_validates_scenes
             COMMAND ${FLUOROSIM_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/validate_scenes.py ${PROJECT_SOURCE_DIR}
                     $<TARGET_FILE:fluorosim-cli> $<$<TARGET_EXISTS:fluorosim_bench>:$<TARGET_FILE:fluorosim_bench>>)
    set_tests_properties(scene_schema_validates_scenes PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endif()
