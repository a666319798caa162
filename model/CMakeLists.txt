# One static library per pipeline block (model/src/<block>/), linked in pipeline order, so that
# each block builds and is tested on its own. fxr_model links them all.
function(fxr_block name)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp)
  if(NOT srcs)  # a block with no sources yet is headers only
    add_library(fxr_${name} INTERFACE)
    target_include_directories(fxr_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(fxr_${name} INTERFACE ${ARGN})
    return()
  endif()
  add_library(fxr_${name} STATIC ${srcs})
  target_include_directories(fxr_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(fxr_${name} PUBLIC ${ARGN})
endfunction()

# The blocks, their order and their link dependencies are declared once, in layers.txt
# ("BLOCK: BLOCKS | LIBRARIES"); tests/layering checks every #include against the same file.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/layers.txt fxr_layer_lines REGEX "^[a-z_]+:")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/layers.txt)
foreach(line IN LISTS fxr_layer_lines)
  string(REGEX REPLACE "^([a-z_]+):.*$" "\\1" block "${line}")
  string(REGEX REPLACE "^[a-z_]+:([^|]*).*$" "\\1" uses "${line}")
  set(libs "")
  if(line MATCHES "\\|(.*)$")
    set(libs "${CMAKE_MATCH_1}")
  endif()
  separate_arguments(uses UNIX_COMMAND "${uses}")
  separate_arguments(libs UNIX_COMMAND "${libs}")
  list(TRANSFORM uses PREPEND fxr_)
  fxr_block(${block} ${uses} ${libs})
endforeach()
add_dependencies(fxr_common fxr_version)  # the revision stamp (CMakeLists.txt)
target_include_directories(fxr_common PRIVATE ${CMAKE_BINARY_DIR}/generated)

add_library(fxr_model INTERFACE)
target_link_libraries(fxr_model INTERFACE fxr_vectors fxr_shade fxr_study fxr_io fxr_reference fxr_shadow fxr_displace fxr_pipeline
                                            fxr_scene)

file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(fxraster ${cli_srcs})
target_link_libraries(fxraster PRIVATE fxr_model CLI11::CLI11)
