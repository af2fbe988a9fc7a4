# The interactive app. fluorosim_app_state: window-less state (document, undo, pipeline,
# analysis), testable without a display. fluorosim: the GLFW + ImGui executable.
# Help > Primer shows docs/primer.md, embedded at build time (one source of truth).
set(FLUOROSIM_PRIMER_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/primer_embedded.cpp)
add_custom_command(
  OUTPUT ${FLUOROSIM_PRIMER_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DIN=${PROJECT_SOURCE_DIR}/docs/primer.md -DOUT=${FLUOROSIM_PRIMER_EMBEDDED}
          -DNAME=docs/primer.md -DFUNC=embeddedPrimer -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/docs/primer.md ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  COMMENT "Embedding docs/primer.md"
  VERBATIM)
add_library(fluorosim_app_state STATIC scene_document.cpp render_worker.cpp analysis.cpp schema_controls.cpp colormap.cpp colormap_tables.cpp
            analysis_jobs.cpp state/focal_plane.cpp state/render_controls.cpp state/mesh_cache.cpp
            state/profile_state.cpp state/experiment_state.cpp state/lesson_session.cpp state/hypothesis_state.cpp
            state/pending_action.cpp state/settings.cpp
            figure.cpp native_dialog.cpp state/mesh_dialog.cpp state/help.cpp ${FLUOROSIM_PRIMER_EMBEDDED})
target_include_directories(fluorosim_app_state PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(fluorosim_app_state PUBLIC fluorosim_lessons Threads::Threads)

set(IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui REQUIRED)
find_library(IMGUI_LIBRARY imgui REQUIRED)
find_library(STB_LIBRARY stb)

# The window: the coordinator (app*.cpp), the panels (panels/), the drawn views (views/), the widgets.
file(GLOB FLUOROSIM_GUI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/gui_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/panels/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/views/*.cpp)
add_executable(fluorosim main.cpp ${FLUOROSIM_GUI_SOURCES}
               ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp ${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
# Debian's imgui OpenGL3 loader indexes one past its proc table (imgui_impl_opengl3_loader.h:751),
# which UBSan reports: it is third-party code, so the two backends are compiled without UBSan.
if(FLUOROSIM_SANITIZE)
  set_source_files_properties(${IMGUI_BACKENDS}/imgui_impl_glfw.cpp ${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp
                              PROPERTIES COMPILE_OPTIONS "-fno-sanitize=undefined")
endif()
target_include_directories(fluorosim PRIVATE ${IMGUI_INCLUDE_DIR} ${IMGUI_INCLUDE_DIR}/backends
                           ${CMAKE_CURRENT_BINARY_DIR} ${STB_INCLUDE_DIR})
target_link_libraries(fluorosim PRIVATE fluorosim_app_state fluorosim_render_gl glfw GLEW::GLEW OpenGL::GL glm::glm ${IMGUI_LIBRARY})
if(STB_LIBRARY)
  target_link_libraries(fluorosim PRIVATE ${STB_LIBRARY})
endif()
