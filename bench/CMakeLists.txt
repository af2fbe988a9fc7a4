# Benchmarks: built always, run by bench/run.sh (never by the tests).
# fluorosim_bench is built from several files (bench_common.h); every other .cpp here is a program of its own.
set(FLUOROSIM_BENCH_PARTS
    ${CMAKE_CURRENT_SOURCE_DIR}/fluorosim_bench.cpp ${CMAKE_CURRENT_SOURCE_DIR}/bench_common.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/bench_reference.cpp ${CMAKE_CURRENT_SOURCE_DIR}/bench_table1.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/bench_tradeoff.cpp ${CMAKE_CURRENT_SOURCE_DIR}/bench_latency.cpp)
add_executable(fluorosim_bench ${FLUOROSIM_BENCH_PARTS})
# The latency suite drives the app's render worker (app/gui: fluorosim_app_state, no window).
target_link_libraries(fluorosim_bench PRIVATE fluorosim_render fluorosim_app_state)
file(GLOB FLUOROSIM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM FLUOROSIM_BENCH_SOURCES ${FLUOROSIM_BENCH_PARTS})
foreach(src ${FLUOROSIM_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE fluorosim_render)
endforeach()
# CI: the benchmark builds and a tiny smoke run finishes (seconds; no timing checks).
add_test(NAME bench_smoke COMMAND fluorosim_bench --smoke)
