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

fxr_block(common fixedpoint)
# The strict JSON configuration reader (fxr/json/reader.hpp) of the scene loader and the timing
# configuration.
fxr_block(json fxr_common nlohmann_json::nlohmann_json)
fxr_block(depth fxr_common)
fxr_block(setup fxr_common fxr_depth)
fxr_block(raster fxr_setup)
fxr_block(interp fxr_setup)
fxr_block(scene fxr_common fxr_json fxr_texture glm::glm nlohmann_json::nlohmann_json
          tinyobjloader::tinyobjloader)
fxr_block(vertex fxr_scene glm::glm)  # + fxr/shade/lighting.hpp, effects.hpp (header-only)
fxr_block(clip fxr_common)
fxr_block(texture fxr_common OpenImageIO::OpenImageIO)
# The timing model (docs/timing.md): its work trace is what the pipeline records when asked. It
# reads its configuration with the strict JSON reader the scene loader uses (fxr_json).
fxr_block(timing fxr_common fxr_json nlohmann_json::nlohmann_json)
fxr_block(pipeline fxr_vertex fxr_clip fxr_setup fxr_raster fxr_interp fxr_depth fxr_texture
          fxr_timing nlohmann_json::nlohmann_json)
fxr_block(shadow fxr_pipeline fxr_vertex fxr_clip fxr_depth fxr_scene glm::glm)
fxr_block(displace fxr_scene fxr_texture glm::glm)
fxr_block(shade fxr_pipeline fxr_shadow fxr_displace fxr_texture fxr_scene glm::glm
          nlohmann_json::nlohmann_json)
fxr_block(reference fxr_shade fxr_scene fxr_pipeline glm::glm nlohmann_json::nlohmann_json)
fxr_block(io fxr_pipeline fxr_reference OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
fxr_block(vectors fxr_setup fxr_raster fxr_depth fxr_interp fxr_scene fxr_pipeline fxr_io
          nlohmann_json::nlohmann_json)
fxr_block(study fxr_io fxr_pipeline fxr_clip nlohmann_json::nlohmann_json)
target_compile_definitions(fxr_common PRIVATE FXR_GIT_VERSION="${FXR_GIT_VERSION}")

add_library(fxr_model INTERFACE)
target_link_libraries(fxr_model INTERFACE fxr_vectors fxr_shade fxr_study fxr_io fxr_reference fxr_shadow fxr_displace fxr_pipeline
                                            fxr_scene)

file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(fxraster ${cli_srcs})
target_link_libraries(fxraster PRIVATE fxr_model CLI11::CLI11)
