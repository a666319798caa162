#include "fxr/common/version.hpp"

// FXR_GIT_VERSION and FXR_MODEL_VERSION, written at build time by cmake/fxr_version.cmake.
#include "fxr_version.h"

namespace fxr {
const char* version() {
  return FXR_GIT_VERSION;
}
const char* model_version() {
  return FXR_MODEL_VERSION;
}
}  // namespace fxr
