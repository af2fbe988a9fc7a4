# CUDA engines (gather, splat, fourier, fourier-paper). The only target that includes CUDA headers;
# fluorosim_render links it and registers it with the engine factory (FLUOROSIM_WITH_CUDA).
file(GLOB FLUOROSIM_RENDER_CUDA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cu
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# CUDA-GL interop (CudaGlTexture) needs OpenGL; without it the class is not built.
if(NOT FLUOROSIM_HAVE_GL)
  list(FILTER FLUOROSIM_RENDER_CUDA_SOURCES EXCLUDE REGEX "cuda_gl_texture\\.cu$")
endif()
add_library(fluorosim_render_cuda STATIC ${FLUOROSIM_RENDER_CUDA_SOURCES})
target_include_directories(fluorosim_render_cuda PUBLIC ${PROJECT_SOURCE_DIR})
set_target_properties(fluorosim_render_cuda PROPERTIES CUDA_STANDARD 17 CUDA_STANDARD_REQUIRED ON
                      POSITION_INDEPENDENT_CODE ON CUDA_RESOLVE_DEVICE_SYMBOLS ON)
# No fast math: the accuracy contract (1e-5 relative L2) relies on IEEE float and Kahan sums.
target_compile_options(fluorosim_render_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -lineinfo>)
# The camera kernel must round like the host (render/camera_kernel.h): no FMA contraction there.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cuda_camera.cu PROPERTIES COMPILE_OPTIONS "--fmad=false")
target_link_libraries(fluorosim_render_cuda PUBLIC fluorosim_scene CUDA::cudart_static CUDA::cufft)
if(FLUOROSIM_HAVE_GL)
  target_link_libraries(fluorosim_render_cuda PUBLIC OpenGL::OpenGL)
  target_compile_definitions(fluorosim_render_cuda PUBLIC FLUOROSIM_CUDA_GL_TEXTURE)
endif()

# The CUDA benchmark (bench/cuda/): it needs this target, so it is defined here, not by bench/'s glob.
if(EXISTS ${PROJECT_SOURCE_DIR}/bench/cuda/bench_cuda.cpp)
  add_executable(bench_cuda ${PROJECT_SOURCE_DIR}/bench/cuda/bench_cuda.cpp)
  target_link_libraries(bench_cuda PRIVATE fluorosim_render fluorosim_render_cuda Threads::Threads)
  set_target_properties(bench_cuda PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()
