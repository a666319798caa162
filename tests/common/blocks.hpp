// Blocks built the way the model builds them, for tests: each block's configuration from a
// precision block and its derived budgets (make_*_config), never assembled by hand.
#pragma once

#include "fxr/common/precision.hpp"
#include "fxr/interp/interp.hpp"

namespace fxr::test {

inline Interpolator make_interpolator(const PrecisionConfig& p) {
  return Interpolator(make_interp_config(p, derive_budgets(p)));
}

}  // namespace fxr::test
