# render/: the data flow by stage (docs/architecture.md). Library targets, each linking only those
# before it (no cycles):
#   fluorosim_base (base/) < fluorosim_sampling (sampling/)
#   < fluorosim_scene (scene/ psf/ camera/ io/ engine/ interface, analysis/ image measures)
#   < fluorosim_render_cuda (cuda/), fluorosim_render_gl (gl/): the GPU engines
#   < fluorosim_engines (cpu/ engines, engine/factory.cpp: the one place that decides where work runs)
#   < fluorosim_render (pipeline/: the stages, batch; analysis/sampling_noise)
#   < fluorosim_lessons (lessons/) < app/
set(R ${CMAKE_CURRENT_SOURCE_DIR})
file(GLOB FLUOROSIM_SCENE_SOURCES CONFIGURE_DEPENDS ${R}/scene/*.cpp ${R}/psf/*.cpp ${R}/camera/*.cpp ${R}/io/*.cpp
     ${R}/engine/engine.cpp ${R}/engine/engine_types.cpp ${R}/analysis/analysis.cpp ${R}/analysis/accuracy_metric.cpp
     ${R}/analysis/camera_likelihood.cpp ${R}/analysis/evidence.cpp)
add_library(fluorosim_scene STATIC ${FLUOROSIM_SCENE_SOURCES})
target_include_directories(fluorosim_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(fluorosim_scene PRIVATE ${STB_INCLUDE_DIR} ${FFTW3_INCLUDE_DIR} ${OPENBLAS_INCLUDE_DIR})
target_link_libraries(fluorosim_scene PUBLIC fluorosim_sampling PRIVATE TIFF::TIFF ${FFTW3_LIBRARY} ${OPENBLAS_LIBRARY})
# The CPU camera must round every multiply and add on its own, as the CUDA (--fmad=false) and GL
# (precise) ports do, also where the compiler would fuse them by default (aarch64).
set_source_files_properties(${R}/camera/camera.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# The GPU engines: built when their toolkit is found; each links fluorosim_scene only.
if(FLUOROSIM_HAVE_CUDA AND EXISTS ${R}/cuda/CMakeLists.txt)
  add_subdirectory(cuda)
endif()
if(FLUOROSIM_HAVE_GL AND EXISTS ${R}/gl/CMakeLists.txt)
  add_subdirectory(gl)
endif()

file(GLOB FLUOROSIM_ENGINES_SOURCES CONFIGURE_DEPENDS ${R}/cpu/*.cpp ${R}/engine/factory.cpp)
add_library(fluorosim_engines STATIC ${FLUOROSIM_ENGINES_SOURCES})
target_include_directories(fluorosim_engines PRIVATE ${FFTW3_INCLUDE_DIR})
target_link_libraries(fluorosim_engines PUBLIC fluorosim_scene PRIVATE ${FFTW3F_THREADS_LIBRARY} ${FFTW3F_LIBRARY})
# Backends register themselves with the engine factory through these definitions.
if(TARGET fluorosim_render_cuda)
  target_link_libraries(fluorosim_engines PUBLIC fluorosim_render_cuda)
  target_compile_definitions(fluorosim_engines PUBLIC FLUOROSIM_WITH_CUDA)
endif()
if(TARGET fluorosim_render_gl)
  target_link_libraries(fluorosim_engines PUBLIC fluorosim_render_gl)
  target_compile_definitions(fluorosim_engines PUBLIC FLUOROSIM_WITH_GL)
endif()

file(GLOB FLUOROSIM_PIPELINE_SOURCES CONFIGURE_DEPENDS ${R}/pipeline/*.cpp ${R}/analysis/sampling_noise.cpp
     ${R}/analysis/plan*.cpp ${R}/analysis/fit*.cpp)
add_library(fluorosim_render STATIC ${FLUOROSIM_PIPELINE_SOURCES})
target_link_libraries(fluorosim_render PUBLIC fluorosim_engines PRIVATE ${NLOPT_LIBRARY})
