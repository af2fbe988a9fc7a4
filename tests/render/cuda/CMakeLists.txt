# CUDA engine tests: their own executable, reported as skipped (exit 77) when no CUDA device is present.
if(TARGET fluorosim_render_cuda)
  add_executable(fluorosim_cuda_tests main.cpp test_cuda_engines.cpp test_cuda_pixel.cpp)
  target_link_libraries(fluorosim_cuda_tests PRIVATE fluorosim_render fluorosim_render_cuda Catch2::Catch2)
  target_include_directories(fluorosim_cuda_tests PRIVATE ${PROJECT_SOURCE_DIR})
  add_test(NAME fluorosim_cuda_tests COMMAND fluorosim_cuda_tests)
  set_tests_properties(fluorosim_cuda_tests PROPERTIES SKIP_RETURN_CODE 77 LABELS cuda)
endif()

# CUDA-GL interop: needs a CUDA device and a GL context (skipped, 77, without either).
if(TARGET fluorosim_render_cuda AND TARGET fluorosim_render_gl)
  add_executable(fluorosim_cuda_gl_tests test_cuda_gl_texture.cpp)
  target_link_libraries(fluorosim_cuda_gl_tests PRIVATE fluorosim_render fluorosim_render_gl fluorosim_render_cuda
                        Catch2::Catch2)
  target_include_directories(fluorosim_cuda_gl_tests PRIVATE ${PROJECT_SOURCE_DIR})
  add_test(NAME fluorosim_cuda_gl_tests COMMAND fluorosim_cuda_gl_tests)
  set_tests_properties(fluorosim_cuda_gl_tests PROPERTIES SKIP_RETURN_CODE 77 LABELS cuda)
endif()
