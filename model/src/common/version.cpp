#include "fxr/common/version.hpp"

#ifndef FXR_GIT_VERSION
#define FXR_GIT_VERSION "unknown"
#endif

namespace fxr {
const char* version() {
  return FXR_GIT_VERSION;
}
}  // namespace fxr
