// fxr/common/version.hpp — the model's version (git hash at configure time), stamped into
// stats.json and vector sidecars.
#pragma once

namespace fxr {
const char* version();
}
