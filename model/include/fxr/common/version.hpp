// fxr/common/version.hpp — the model's revision (`git describe` at build time: cmake/
// fxr_version.cmake), stamped into stats.json, vector sidecars and sweep.json, and its version
// (the CMake project version).
#pragma once

namespace fxr {
const char* version();        // e.g. "2bf1937a1b2c-dirty"; "unknown" without git
const char* model_version();  // e.g. "0.1.0"
}  // namespace fxr
