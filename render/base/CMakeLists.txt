# fluorosim_base: what every stage uses (errors with file and key path, the JSON reader, resource
# limits, the counter-based RNG, the parallel loop, the image type). Depends on nothing of ours.
file(GLOB FLUOROSIM_BASE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fluorosim_base STATIC ${FLUOROSIM_BASE_SOURCES})
target_include_directories(fluorosim_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fluorosim_base PUBLIC nlohmann_json::nlohmann_json Threads::Threads)
