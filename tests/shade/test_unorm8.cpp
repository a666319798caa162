// The fragment program's output rounding (fxr/common/unorm8.hpp): unorm8() against an exact
// oracle (the float's value as a rational, in integers), and the four-lane form against
// unorm8() on every channel.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "fxr/common/unorm8.hpp"

namespace fxr {
namespace {

// Round half to even of clamp(c, 0, 1) * 255 of the float c * 255 as FP32 rounds it, by exact
// integer arithmetic: c = m * 2^e (m < 2^24); the product x = fl(c * 255) is taken from the
// hardware (one correctly rounded multiply), its value exactly as q + r / 2^sh.
int oracle(float c) {
  if (!(c > 0)) return 0;
  if (c >= 1) return 255;
  const float x = c * 255.0f;
  int e = 0;
  const double f = std::frexp(double(x), &e);              // x = f * 2^e, exact (x is a float)
  const std::int64_t m = std::int64_t(std::ldexp(f, 24));  // x = m * 2^(e - 24)
  const int sh = 24 - e;                                   // x = m / 2^sh, sh >= 16 for x < 255
  if (sh >= 62) return 0;                                  // x < 2^-38: far below one half
  const std::int64_t q = m >> sh;
  const std::int64_t r2 = 2 * (m - (q << sh)), half = std::int64_t(1) << sh;  // 2 rem vs 1
  if (r2 > half || (r2 == half && (q & 1))) return int(q + 1);
  return int(q);
}

TEST(Unorm8, ScalarEqualsTheExactRounding) {
  std::vector<float> vals;
  for (int k = 0; k <= 255; ++k)
    for (const double t : {double(k) / 255.0, (k + 0.5) / 255.0}) {
      const float f = float(t);
      std::uint32_t b = std::bit_cast<std::uint32_t>(f);
      for (int d = -40; d <= 40; ++d)
        vals.push_back(std::bit_cast<float>(b + std::uint32_t(d)));
    }
  for (std::uint32_t b = 0; b < 0x3F900000u; b += 997)  // [0, 1.125) sampled
    vals.push_back(std::bit_cast<float>(b));
  int ties = 0;
  for (const float c : vals) {
    ASSERT_EQ(int(unorm8(c)), oracle(c)) << c;
    const float x = c * 255.0f;
    ties += c > 0 && c < 1 && x - std::floor(x) == 0.5f;
  }
  EXPECT_GT(ties, 100);  // the exact halves of 255 c are there (k + 1/2 is a float)
}

TEST(Unorm8, FourLanesEqualTheScalarForm) {
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> vals = {0.0f,  -0.0f, 1.0f, -1.0f, 2.0f,
                             inf,   -inf,  nan,  -nan,  std::numeric_limits<float>::denorm_min(),
                             1e30f, -1e30f};
  for (int k = 0; k <= 255; ++k) {
    const std::uint32_t b = std::bit_cast<std::uint32_t>(float((k + 0.5) / 255.0));
    for (int d = -40; d <= 40; ++d)
      vals.push_back(std::bit_cast<float>(b + std::uint32_t(d)));
  }
  for (std::uint32_t b = 0; b < 0xFFFFFFFFu - 65599u; b += 65599)  // every sign and exponent
    vals.push_back(std::bit_cast<float>(b));
  for (std::size_t i = 0; i < vals.size(); ++i) {
    const std::array<float, 4> c{vals[i], vals[(i * 7 + 1) % vals.size()],
                                 vals[(i * 13 + 2) % vals.size()],
                                 vals[(i * 31 + 3) % vals.size()]};
    const std::array<std::uint8_t, 4> v = unorm8_x4(c);
    for (int ch = 0; ch < 4; ++ch)
      ASSERT_EQ(v[std::size_t(ch)], unorm8(c[std::size_t(ch)]))
          << "channel " << ch << " of " << c[std::size_t(ch)];
  }
}

}  // namespace
}  // namespace fxr
