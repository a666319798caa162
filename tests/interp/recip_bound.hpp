// tests/interp/recip_bound.hpp — the proven error bounds of the reciprocal unit and of the
// barycentrics (docs/interp.md, "Error bound"), evaluated in float64 for the tests.
#pragma once

#include <cmath>

namespace fxr::test {

// Relative error bound B_k of the k-th Newton-Raphson iterate before the output rounding:
// B_0 = 2^-(T+1) + 2^-W, B_{j+1} = B_j^2 + (3 + B_j) * 2^-(W+1), with W = R + 2.
inline double recip_relative_bound(int T, int k, int R) {
  const int W = R + 2;
  double b = std::ldexp(1.0, -(T + 1)) + std::ldexp(1.0, -W);
  for (int j = 0; j < k; ++j)
    b = b * b + (3.0 + b) * std::ldexp(1.0, -(W + 1));
  return b;
}

// |r - 2^R / m| <= B_k * 2^R + 1/2 output ulps, for every m in [1, 2).
inline double recip_bound_ulps(int T, int k, int R) {
  return recip_relative_bound(T, k, R) * std::ldexp(1.0, R) + 0.5;
}

// Error bound of lambda_1 and lambda_2 in u1.BF LSB: (nu + eta + nu * eta) * 2^BF + 1/2 with
// nu = 2^-(M+1) (normalization) and eta = B_k + 2^-R (reciprocal, relative); lambda_0 = 1 -
// lambda_1 - lambda_2 is within twice that.
inline double bary_bound_lsb(int BF, int M, int T, int k, int R) {
  const double nu = std::ldexp(1.0, -(M + 1));
  const double eta = recip_relative_bound(T, k, R) + std::ldexp(1.0, -R);
  return (nu + eta + nu * eta) * std::ldexp(1.0, BF) + 0.5;
}

}  // namespace fxr::test
