# GL engine tests: their own executable, which exits 77 (skipped) when no OpenGL context can be made.
file(GLOB FLUOROSIM_GL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(fluorosim_gl_tests main.cpp ${FLUOROSIM_GL_TEST_SOURCES})
target_link_libraries(fluorosim_gl_tests PRIVATE fluorosim_render Catch2::Catch2)
target_include_directories(fluorosim_gl_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_test(NAME fluorosim_gl_tests COMMAND fluorosim_gl_tests)
set_tests_properties(fluorosim_gl_tests PROPERTIES SKIP_RETURN_CODE 77 LABELS gl
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
