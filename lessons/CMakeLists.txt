# fluorosim_lessons: the lesson files' parser, runner and measure registry, beside the lesson files.
file(GLOB FLUOROSIM_LESSONS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fluorosim_lessons STATIC ${FLUOROSIM_LESSONS_SOURCES})
target_link_libraries(fluorosim_lessons PUBLIC fluorosim_render)
