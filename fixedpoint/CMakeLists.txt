# Header-only bit-accurate fixed-point library.
add_library(fixedpoint INTERFACE)
target_include_directories(fixedpoint INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
