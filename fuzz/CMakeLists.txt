# libFuzzer targets for the model's input-facing code (docs/fuzzing.md). Built only with
# -DFXR_FUZZ=ON and clang. The model libraries the targets reach are instrumented for coverage
# (-fsanitize=fuzzer-no-link) and built with ASan+UBSan, so that a bug inside the model, not
# just in the harness, is found; UBSan does not recover, so undefined behaviour is a crash.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FXR_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

set(FXR_FUZZ_SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined
                 -fno-omit-frame-pointer -g)
foreach(lib fxr_common fxr_json fxr_depth fxr_setup fxr_raster fxr_interp fxr_scene fxr_vertex
            fxr_clip fxr_timing fxr_pipeline fxr_reference fxr_io fxr_vectors)
  get_target_property(_type ${lib} TYPE)
  if(NOT _type STREQUAL "INTERFACE_LIBRARY")
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${FXR_FUZZ_SAN})
  endif()
endforeach()

function(fxr_fuzz name)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${FXR_FUZZ_SAN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
endfunction()

fxr_fuzz(scene fxr_scene)
fxr_fuzz(triangles fxr_io)
fxr_fuzz(raster fxr_pipeline)
fxr_fuzz(obj fxr_scene)
fxr_fuzz(vectors fxr_vectors)
