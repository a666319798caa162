// fxr/common/host_cpu.hpp — the switch every block with vector lanes reads (the interpolators,
// the fragment back end, the texture unit): FXR_SCALAR in the environment.
#pragma once

#include <cstdlib>
#include <string_view>

namespace fxr {

// True where FXR_SCALAR is set to anything but "" or "0": the scalar datapaths alone (the same
// integers either way; for comparing the two and their speed, docs/cli.md). Read when a block's
// object is built, never per sample.
inline bool scalar_only() {
  const char* v = std::getenv("FXR_SCALAR");
  return v && *v && std::string_view(v) != "0";
}

}  // namespace fxr
