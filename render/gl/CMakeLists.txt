# OpenGL engines (gather and splat in GLSL) and their headless EGL context.
file(GLOB FLUOROSIM_GL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB FLUOROSIM_GL_SHADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
set(FLUOROSIM_GL_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/gl_shaders_embedded.cpp)
add_custom_command(
  OUTPUT ${FLUOROSIM_GL_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DOUT=${FLUOROSIM_GL_EMBEDDED} -DSHADER_DIR=${PROJECT_SOURCE_DIR}/shaders
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${FLUOROSIM_GL_SHADERS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding shaders/*.glsl"
  VERBATIM)
add_library(fluorosim_render_gl STATIC ${FLUOROSIM_GL_SOURCES} ${FLUOROSIM_GL_EMBEDDED})
target_include_directories(fluorosim_render_gl PUBLIC ${PROJECT_SOURCE_DIR})
# fluorosim_render links this library and this one uses render/engine.h: a static cycle.
target_link_libraries(fluorosim_render_gl PUBLIC OpenGL::OpenGL OpenGL::EGL GLEW::GLEW fluorosim_scene)
