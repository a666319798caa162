file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(bench_srcs)
  add_executable(fxr_bench ${bench_srcs})
  target_link_libraries(fxr_bench PRIVATE fxr_model benchmark::benchmark)
endif()

# The long stability run (docs/hard-cases.md): not a test, run by hand.
add_executable(fxr_long_run ${CMAKE_CURRENT_SOURCE_DIR}/long_run/long_run.cpp)
target_link_libraries(fxr_long_run PRIVATE fxr_setup fxr_raster fxr_depth)
