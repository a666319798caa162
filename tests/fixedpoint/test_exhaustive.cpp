// Exhaustive tests of the fixed-point core against the exact oracle (oracle.hpp): every
// conversion into every format of 1..8 bits (signed and unsigned, fraction bits -3..11, i.e.
// negative and wider than the format) in every quantization and overflow mode, from every raw
// value of two wider source formats; round_shift and div_round over small operands. The
// number of cases is printed ("[ cases    ]") and quoted in docs/fixedpoint.md.
#include <gtest/gtest.h>

#include <cstdint>
#include <iostream>

#include "fixedpoint/core.hpp"
#include "fixedpoint/oracle.hpp"

namespace {

using fxp::i128;
using fxp::Overflow;
using fxp::Quant;

constexpr int kMinFrac = -3, kMaxFrac = 11;

// One source format relative to the target (W, F): width W + extra_width, F + extra_frac.
struct Source {
  int extra_width, extra_frac;
};
// 3 fraction bits below the target LSB (every rounding case: ties, just above and below) and
// one more integer bit (values up to twice the range: just outside each end, overflow caused by
// rounding up); and a coarser source (2 fraction bits fewer, 2 more bits: values up to 16
// times the range, wrapping several times), which the conversion scales up exactly before its
// overflow stage.
constexpr Source kSources[] = {{4, 3}, {2, -2}};

struct Tally {
  std::uint64_t cases = 0, throws = 0, failures = 0;
};

void report(Tally& t, const std::string& what) {
  if (t.failures < 10) ADD_FAILURE() << what;
  ++t.failures;
}

std::string text(const std::optional<i128>& v) {
  return v ? oracle::str(*v) : "OverflowError";
}

// The conversion, with Checked's OverflowError as nullopt. A small frame of its own: the cost of
// unwinding grows with the landing pads of the frame that catches.
std::optional<i128> try_convert(const fxp::Format& fmt, i128 raw, int from_frac) {
  try {
    return fmt.convert(raw, from_frac);
  } catch (const fxp::OverflowError&) {
    return std::nullopt;
  }
}

std::string describe(i128 raw, int from_frac, const fxp::Format& f) {
  return "convert(raw " + oracle::str(raw) + " * 2^-" + std::to_string(from_frac) + ") into " +
         f.str() + " (width " + std::to_string(f.width) + ")";
}

TEST(Exhaustive, EveryFormatUpTo8BitsEveryModeEverySourceValue) {
  Tally t;
  for (int w = 1; w <= 8; ++w) {
    for (bool s : {false, true}) {
      for (int f = kMinFrac; f <= kMaxFrac; ++f) {
        for (Quant q : oracle::kQuants) {
          for (const Source& src : kSources) {
            const int sw = w + src.extra_width, sf = f + src.extra_frac;
            const i128 lo = -oracle::pow2(sw - 1), hi = oracle::pow2(sw - 1) - 1;
            for (i128 raw = lo; raw <= hi; ++raw) {
              const i128 n = oracle::round_pow2(raw, sf - f, q);  // rounding is mode-O free
              for (Overflow o : oracle::kOverflows) {
                const fxp::Format fmt{w, f, s, q, o};
                const std::optional<i128> want = oracle::overflow(n, w, s, o);
                ++t.cases;
                const std::optional<i128> got = try_convert(fmt, raw, sf);
                if (!got) ++t.throws;
                if (got != want) {
                  report(t, describe(raw, sf, fmt) + ": got " + text(got) + ", want " + text(want));
                }
              }
            }
          }
        }
      }
    }
  }
  std::cout << "[ cases    ] exhaustive conversions: " << t.cases << " (" << t.throws
            << " OverflowError thrown by Checked)\n";
  EXPECT_EQ(t.failures, 0u);
}

TEST(Exhaustive, RoundShiftSmall) {
  Tally t;
  for (Quant q : oracle::kQuants) {
    for (int s = 0; s <= 14; ++s) {
      for (i128 v = -4096; v <= 4096; ++v) {
        ++t.cases;
        const i128 got = fxp::round_shift(v, s, q), want = oracle::round_pow2(v, s, q);
        if (got != want) {
          report(t, "round_shift(" + oracle::str(v) + ", " + std::to_string(s) + ", " +
                        fxp::name(q) + ") = " + oracle::str(got) + ", want " + oracle::str(want));
        }
      }
    }
  }
  std::cout << "[ cases    ] round_shift: " << t.cases << "\n";
  EXPECT_EQ(t.failures, 0u);
}

TEST(Exhaustive, DivRoundSmall) {
  Tally t;
  for (Quant q : oracle::kQuants) {
    for (i128 d = -40; d <= 40; ++d) {
      if (d == 0) continue;
      for (i128 n = -300; n <= 300; ++n) {
        ++t.cases;
        // The oracle takes d > 0: n / d = (-n) / (-d).
        const i128 want = d > 0 ? oracle::round_div(n, d, q) : oracle::round_div(-n, -d, q);
        const i128 got = fxp::div_round(n, d, q);
        if (got != want) {
          report(t, "div_round(" + oracle::str(n) + ", " + oracle::str(d) + ", " + fxp::name(q) +
                        ") = " + oracle::str(got) + ", want " + oracle::str(want));
        }
      }
    }
  }
  std::cout << "[ cases    ] div_round: " << t.cases << "\n";
  EXPECT_EQ(t.failures, 0u);
}

}  // namespace
