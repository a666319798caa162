cmake_minimum_required(VERSION 3.20)
project(fxraster VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS ON)  # __int128 in the fixed-point core
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FXR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FXR_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(FXR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

add_compile_options(-Wall -Wextra)
# sqrt and friends as instructions rather than library calls that may set errno: the results are
# the same IEEE values (nothing here reads errno after a math function), and the FP32 fragment
# programs call sqrt per fragment.
add_compile_options(-fno-math-errno)
# Every function on a 64-byte boundary: without it a change in one function shifts the code
# after it, and the hot loops' placement against the fetch blocks moved host figures by up to 15 %
# with no change to them (docs/performance.md, "Build flags"). Layout only: the same arithmetic.
add_compile_options(-falign-functions=64)
if(FXR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm REQUIRED)
find_package(OpenImageIO REQUIRED)
# Debian's OpenImageIO config lists /usr/include/opencv4 even where OpenCV is not installed, and
# CMake refuses to generate targets that link it; drop that directory when it does not exist.
if(NOT EXISTS /usr/include/opencv4)
  foreach(_prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
    get_target_property(_dirs OpenImageIO::OpenImageIO ${_prop})
    if(_dirs)
      list(FILTER _dirs EXCLUDE REGEX "^/usr/include/opencv4$")
      set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${_prop} "${_dirs}")
    endif()
  endforeach()
endif()
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tinyobjloader REQUIRED)

# The model's revision (git describe when available) and version, stamped into stats, vector
# sidecars and sweep.json: regenerated at every build by cmake/fxr_version.cmake, which rewrites
# the header only when the text changes (so the build stays incremental and the stamp is the
# revision of the build, not of the last configure).
set(FXR_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/fxr_version.h)
add_custom_target(fxr_version
                  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${FXR_VERSION_HEADER}
                          -DMODEL_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/fxr_version.cmake
                  BYPRODUCTS ${FXR_VERSION_HEADER}
                  COMMENT "fxraster revision stamp"
                  VERBATIM)

add_subdirectory(fixedpoint)
add_subdirectory(model)
add_subdirectory(rtl_ref)

if(FXR_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FXR_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# libFuzzer targets (fuzz/, docs/fuzzing.md): needs clang; configure with
# -DCMAKE_CXX_COMPILER=clang++ -DFXR_FUZZ=ON -DFXR_BUILD_TESTS=OFF -DFXR_BUILD_BENCH=OFF.
option(FXR_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(FXR_FUZZ)
  add_subdirectory(fuzz)
endif()
