# PSF, images, convolution engines, camera and file export. CPU engines always.
file(GLOB FLUOROSIM_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fluorosim_render STATIC ${FLUOROSIM_RENDER_SOURCES})
target_include_directories(fluorosim_render PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(fluorosim_render PRIVATE ${FFTW3_INCLUDE_DIR} ${STB_INCLUDE_DIR})
target_link_libraries(fluorosim_render PUBLIC fluorosim_sampling
                      PRIVATE TIFF::TIFF ${FFTW3F_THREADS_LIBRARY} ${FFTW3F_LIBRARY})
# The CPU camera must round every multiply and add on its own, as the CUDA (--fmad=false) and GL
# (precise) ports do, also where the compiler would fuse them by default (aarch64).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/camera.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# Backends register themselves with the engine factory through these definitions.
if(FLUOROSIM_HAVE_CUDA AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cuda/CMakeLists.txt)
  add_subdirectory(cuda)
endif()
if(FLUOROSIM_HAVE_GL AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gl/CMakeLists.txt)
  add_subdirectory(gl)
endif()
if(TARGET fluorosim_render_cuda)
  target_link_libraries(fluorosim_render PUBLIC fluorosim_render_cuda)
  target_compile_definitions(fluorosim_render PUBLIC FLUOROSIM_WITH_CUDA)
endif()
if(TARGET fluorosim_render_gl)
  target_link_libraries(fluorosim_render PUBLIC fluorosim_render_gl)
  target_compile_definitions(fluorosim_render PUBLIC FLUOROSIM_WITH_GL)
endif()
