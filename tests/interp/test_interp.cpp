// Interpolators (docs/interp.md): perspective-correct barycentrics and attributes against a
// float64 reference computed from the same snapped integer vertices and q, within the proven
// bound; exact sums; extreme w ratios; affine mode; samples outside; the product width at its
// limit; pack_rgba8 exhaustively.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <tuple>

#include "common/blocks.hpp"
#include "fxr/common/host_cpu.hpp"
#include "fxr/interp/interp.hpp"
#include "interp/recip_bound.hpp"
#include "interp/tri_builder.hpp"

namespace fxr::test {
namespace {

using Rng = std::mt19937_64;
using i128 = __int128;

std::int64_t uniform(Rng& rng, std::int64_t lo, std::int64_t hi) {
  return std::uniform_int_distribution<std::int64_t>(lo, hi)(rng);
}

struct InterpCase {
  const char* name;
  int S, g, QF, BF, M, T, k, R;
  PrecisionConfig precision() const {
    PrecisionConfig p;
    p.subpixel_bits = S;
    p.guard_band_bits = g;
    p.max_viewport_bits = std::min(12, g);
    p.inv_w_bits = QF;
    p.bary_frac_bits = BF;
    p.recip_input_bits = M;
    p.recip_table_bits = T;
    p.recip_iterations = k;
    p.recip_output_bits = R;
    return p;
  }
  double bound() const { return bary_bound_lsb(BF, M, T, k, R); }
};

const InterpCase kCases[] = {
    {"default BF16 M24 T8 k1 R24", 8, 13, 30, 16, 24, 8, 1, 24},
    {"BF16 M16 T4 k1 R16", 8, 13, 30, 16, 16, 4, 1, 16},
    {"BF20 M32 T8 k2 R30", 8, 13, 30, 20, 32, 8, 2, 30},
    {"coarse BF12 M8 T2 k0 R8", 8, 13, 30, 12, 8, 2, 0, 8},
    {"BF24 M24 T6 k2 R28 S4", 4, 12, 24, 24, 24, 6, 2, 28},
    {"fine BF30 M40 T16 k2 R40 QF36", 8, 13, 36, 30, 40, 16, 2, 40},
    // The widest input the vector lanes' reciprocal takes with 64-bit products (M + 1 > 32).
    {"BF16 M32 T8 k1 R26", 8, 13, 30, 16, 32, 8, 1, 26},
};

// Random q: log-uniform over 2^20 (a w ratio up to ~1e6) below 2^QF.
std::int64_t random_q(Rng& rng, int QF) {
  const int e = int(uniform(rng, QF - 20, QF));
  const std::int64_t hi = (std::int64_t(1) << e) - 1;
  return std::max<std::int64_t>(1, uniform(rng, hi / 2, hi));
}

// Float64 reference barycentrics: E_i q_i / sum_j E_j q_j.
std::array<double, 3> reference(const std::array<i128, 3>& e,
                                const std::array<std::int64_t, 3>& q) {
  std::array<double, 3> n{};
  double s = 0;
  for (int i = 0; i < 3; ++i) {
    n[i] = double(e[i]) * double(q[i]);
    s += n[i];
  }
  for (auto& v : n)
    v /= s;
  return n;
}

std::array<i128, 3> edge_values(const SetupTriangle& t, int px, int py, int S) {
  const i128 xs = sample_coord(px, S), ys = sample_coord(py, S);
  std::array<i128, 3> e{};
  for (int i = 0; i < 3; ++i)
    e[i] = i128(t.edge[i].a) * xs + i128(t.edge[i].b) * ys + t.edge[i].c;
  return e;
}

struct Worst {
  double bary = 0, attr = 0;  // measured / bound
  std::uint64_t samples = 0;
};

// Checks one sample; returns false when a bound is violated.
bool check(const InterpCase& c, const Interpolator& ip, const SetupTriangle& t, int px, int py,
           Worst& w, InterpStats& st) {
  const auto e = edge_values(t, px, py, c.S);
  const auto l = ip.barycentrics(t, px, py, st);
  const auto ref = reference(e, t.q);
  const double one = std::ldexp(1.0, c.BF);
  const double eps = c.bound();
  const double slack = 1e-9 * one + 1e-9;  // the float64 reference's own rounding
  bool ok = l[0] + l[1] + l[2] == (std::int64_t(1) << c.BF);
  EXPECT_TRUE(ok) << c.name;
  for (int i = 0; i < 3; ++i) {
    const double err = std::fabs(double(l[i]) - ref[i] * one);
    const double lim = (i == 0 ? 2 * eps : eps);
    ok = ok && l[i] >= 0 && l[i] <= (std::int64_t(1) << c.BF) && err <= lim + slack;
    EXPECT_LE(err, lim + slack) << c.name << " lambda_" << i << " at (" << px << ", " << py << ")";
    w.bary = std::max(w.bary, err / lim);
  }
  std::array<std::int32_t, kMaxAttributes> out{};
  ip.attributes(t, l, out);
  for (int ch = 0; ch < t.num_attributes; ++ch) {
    const std::int32_t a0 = t.attr[0][ch], a1 = t.attr[1][ch], a2 = t.attr[2][ch];
    const double lo = std::min({a0, a1, a2}), hi = std::max({a0, a1, a2});
    const double want = ref[0] * a0 + ref[1] * a1 + ref[2] * a2;
    const double lim = 2 * eps * (hi - lo) / one + 0.5;
    const double err = std::fabs(double(out[ch]) - want);
    const bool in_range = out[ch] >= lo && out[ch] <= hi;
    EXPECT_TRUE(in_range) << c.name << " channel " << ch;
    EXPECT_LE(err, lim + 1e-6 * (hi - lo + 1)) << c.name << " channel " << ch;
    ok = ok && in_range && err <= lim + 1e-6 * (hi - lo + 1);
    w.attr = std::max(w.attr, err / lim);
  }
  ++w.samples;
  return ok;
}

std::int32_t random_attr(Rng& rng) {
  switch (uniform(rng, 0, 3)) {
    case 0:
      return std::int32_t(uniform(rng, INT32_MIN, INT32_MAX));
    case 1:
      return uniform(rng, 0, 1) ? INT32_MAX : INT32_MIN;
    default:
      return std::int32_t(uniform(rng, 0, 1 << 16));  // a colour in [0, 1]
  }
}

TriInput random_input(Rng& rng, const InterpCase& c) {
  const std::int64_t lim = std::int64_t(1) << (c.S + std::min(c.g, 12) + 1);
  const std::int64_t size = std::int64_t(1) << uniform(rng, c.S + 3, c.S + std::min(c.g, 12));
  const std::int64_t cx = uniform(rng, -lim / 2, lim / 2), cy = uniform(rng, -lim / 2, lim / 2);
  TriInput in;
  for (int i = 0; i < 3; ++i) {
    in.x[i] = 2 * ((cx + uniform(rng, -size, size)) / 2);
    in.y[i] = 2 * ((cy + uniform(rng, -size, size)) / 2);
    in.q[i] = random_q(rng, c.QF);
  }
  in.num_attributes = 4;
  for (int i = 0; i < 3; ++i)
    for (int ch = 0; ch < 4; ++ch)
      in.attr[i][ch] = random_attr(rng);
  return in;
}

// A random pixel inside the triangle (rejection sampling in the bounding box), if one is found.
std::optional<std::pair<int, int>> inside_pixel(Rng& rng, const SetupTriangle& t, int S) {
  if (t.bbox.empty()) return std::nullopt;
  for (int tries = 0; tries < 64; ++tries) {
    const int px = int(uniform(rng, t.bbox.x0, t.bbox.x1 - 1));
    const int py = int(uniform(rng, t.bbox.y0, t.bbox.y1 - 1));
    const auto e = edge_values(t, px, py, S);
    if (e[0] >= 0 && e[1] >= 0 && e[2] >= 0) return std::pair{px, py};
  }
  return std::nullopt;
}

TEST(Interp, PerspectiveMatchesFloat64WithinTheBound) {
  const std::uint64_t seed = test_seed("Interp.PerspectiveMatchesFloat64WithinTheBound", 424242);
  for (const InterpCase& c : kCases) {
    SCOPED_TRACE(c.name);
    Rng rng(seed);
    const Interpolator ip = make_interpolator(c.precision());
    InterpStats st;
    Worst w;
    int failures = 0;
    for (int n = 0; n < 4000 && failures < 5; ++n) {
      const auto t = build_triangle(random_input(rng, c), c.S);
      if (!t) continue;
      for (int s = 0; s < 3; ++s) {
        const auto p = inside_pixel(rng, *t, c.S);
        if (p && !check(c, ip, *t, p->first, p->second, w, st)) ++failures;
      }
    }
    std::cout << "[interp] " << c.name << ": " << w.samples << " samples, bound " << c.bound()
              << " LSB of u1." << c.BF << "; worst lambda error / bound = " << w.bary
              << ", worst attribute error / bound = " << w.attr << "\n";
    EXPECT_GT(w.samples, 5000u);
    EXPECT_EQ(st.fragments, w.samples);
    EXPECT_EQ(st.reciprocals, w.samples);
    EXPECT_EQ(st.clamped_outside, 0u);
  }
}

// A w ratio of 1e6 between vertices (q = 2^QF - 1 and (2^QF - 1) / 1e6): attributes stay within
// the vertex range and within the bound, barycentrics sum to 2^BF.
TEST(Interp, ExtremeWRatioStaysInRange) {
  const std::uint64_t seed = test_seed("Interp.ExtremeWRatioStaysInRange", 99);
  Rng rng(seed);
  for (const InterpCase& c : kCases) {
    const Interpolator ip = make_interpolator(c.precision());
    const std::int64_t qmax = (std::int64_t(1) << c.QF) - 1;
    const std::int64_t qmin = std::max<std::int64_t>(1, std::llround(double(qmax) / 1e6));
    InterpStats st;
    Worst w;
    for (int n = 0; n < 1500; ++n) {
      TriInput in = random_input(rng, c);
      const int far = int(uniform(rng, 0, 2));
      for (int i = 0; i < 3; ++i)
        in.q[i] = (i == far) != (n % 2 == 0) ? qmin : qmax;
      const auto t = build_triangle(in, c.S);
      if (!t) continue;
      for (int s = 0; s < 3; ++s) {
        const auto p = inside_pixel(rng, *t, c.S);
        if (p) {
          ASSERT_TRUE(check(c, ip, *t, p->first, p->second, w, st)) << c.name;
        }
      }
    }
    std::cout << "[interp] w ratio 1e6, " << c.name << ": " << w.samples
              << " samples, worst lambda error / bound = " << w.bary
              << ", worst attribute error / bound = " << w.attr << "\n";
  }
}

TEST(Interp, AffineEqualsScreenSpaceBarycentrics) {
  const std::uint64_t seed = test_seed("Interp.AffineEqualsScreenSpaceBarycentrics", 31337);
  for (const InterpCase& c : kCases) {
    Rng rng(seed);
    PrecisionConfig pa = c.precision(), pp = c.precision();
    pa.interpolation = InterpMode::Affine;
    const Interpolator affine = make_interpolator(pa), persp = make_interpolator(pp);
    InterpStats st;
    double worst = 0;
    int samples = 0;
    for (int n = 0; n < 2000; ++n) {
      TriInput in = random_input(rng, c);  // random q: ignored in affine mode
      auto t = build_triangle(in, c.S);
      if (!t) continue;
      const auto p = inside_pixel(rng, *t, c.S);
      if (!p) continue;
      const auto l = affine.barycentrics(*t, p->first, p->second, st);
      const auto e = edge_values(*t, p->first, p->second, c.S);
      for (int i = 0; i < 3; ++i) {
        // Exact screen-space barycentric E_i / area2, compared in rationals scaled by area2.
        const double err =
            std::fabs(double(i128(l[i]) * t->area2 - (e[i] << c.BF))) / double(t->area2);
        const double lim = (i == 0 ? 2 : 1) * c.bound();
        ASSERT_LE(err, lim) << c.name << " lambda_" << i;
        worst = std::max(worst, err / lim);
      }
      // Setup's affine convention q = 2^(QF-1) in perspective mode gives the same bits.
      t->q = {std::int64_t(1) << (c.QF - 1), std::int64_t(1) << (c.QF - 1),
              std::int64_t(1) << (c.QF - 1)};
      ASSERT_EQ(persp.barycentrics(*t, p->first, p->second, st), l) << c.name;
      ++samples;
    }
    std::cout << "[interp] affine, " << c.name << ": " << samples
              << " samples, worst error / bound = " << worst << "\n";
  }
}

TEST(Interp, SamplesOutsideTheTriangle) {
  const Interpolator ip = make_interpolator(PrecisionConfig{});
  InterpStats st;
  const std::int64_t one = std::int64_t(1) << 16;
  // Extrapolated sum(E q) <= 0: negative edge values clamp to 0, lambda = (0, 5/11, 6/11).
  auto l = ip.barycentrics_from_edges({-10, 5, 6}, {std::int64_t(1) << 29, 1, 1}, st);
  EXPECT_EQ(st.clamped_outside, 1u);
  EXPECT_EQ(l[0], 0);
  EXPECT_NEAR(double(l[1]), 5.0 / 11 * double(one), 1.0);
  EXPECT_EQ(l[0] + l[1] + l[2], one);
  // Every q zero: affine weights of the clamped edges.
  l = ip.barycentrics_from_edges({-10, 5, 6}, {0, 0, 0}, st);
  EXPECT_EQ(st.clamped_outside, 2u);
  EXPECT_NEAR(double(l[2]), 6.0 / 11 * double(one), 1.0);
  // A positive sum with a negative term: lambda_0 < 0 clamps to 0 through the l2 adjustment.
  l = ip.barycentrics_from_edges({-1, 100, 100}, {1, 1, 1}, st);
  EXPECT_EQ(l[0], 0);
  EXPECT_EQ(l[1] + l[2], one);
  EXPECT_EQ(st.clamped_outside, 2u);
  // No positive edge value (not a triangle's): vertex 0's weights.
  l = ip.barycentrics_from_edges({-1, 0, -2}, {5, 5, 5}, st);
  EXPECT_EQ(l, (std::array<std::int64_t, 3>{one, 0, 0}));
  EXPECT_EQ(st.clamped_outside, 3u);
  // Far beyond an edge: lambda_1 > 1 clamps to 1.
  l = ip.barycentrics_from_edges({-1000, 1001, 0}, {1, 1, 1}, st);
  EXPECT_EQ(l[1], one);
  EXPECT_EQ(l[0], 0);
  EXPECT_EQ(l[2], 0);
}

// The widest product E * q * r that the constructor accepts is 128 bits: edge values at the
// edge budget's limit (S = 16, g = 12), QF = 40 and R chosen to make the product 128 bits.
TEST(Interp, ProductWidthAtItsLimit) {
  PrecisionConfig p;
  p.subpixel_bits = 16;
  p.guard_band_bits = 12;
  p.inv_w_bits = 40;
  p.recip_input_bits = 30;
  p.bary_frac_bits = 20;
  const Budgets b = derive_budgets(p);
  p.recip_output_bits = 128 - b.edge_value_bits - p.inv_w_bits;
  ASSERT_GE(p.recip_output_bits, 16);
  const Interpolator ip = make_interpolator(p);
  EXPECT_EQ(ip.product_bits(), 128);
  const i128 emax = (i128(1) << (b.edge_value_bits - 1)) - 1;
  const std::int64_t qmax = (std::int64_t(1) << 40) - 1;
  InterpStats st;
  Rng rng(test_seed("Interp.ProductWidthAtItsLimit", 7));
  const double eps = bary_bound_lsb(20, 30, 8, 1, p.recip_output_bits);
  for (int n = 0; n < 20000; ++n) {
    std::array<i128, 3> e{emax, emax - (i128(uniform(rng, 0, INT64_MAX)) >> 2),
                          emax >> int(uniform(rng, 0, 62))};
    std::array<std::int64_t, 3> q{qmax, uniform(rng, 1, qmax), uniform(rng, 1, qmax)};
    if (n % 2) std::swap(e[0], e[2]);
    const auto l = ip.barycentrics_from_edges(e, q, st);
    const auto ref = reference(e, q);
    ASSERT_EQ(l[0] + l[1] + l[2], std::int64_t(1) << 20);
    for (int i = 1; i < 3; ++i) {
      ASSERT_LE(std::fabs(double(l[i]) - ref[i] * 1048576.0), eps + 1e-3)
          << "n " << n << " lambda_" << i << " l " << l[0] << " " << l[1] << " " << l[2];
    }
  }
  p.recip_output_bits += 1;  // 129 bits: refused
  try {
    make_interp_config(p, derive_budgets(p));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.path(), "precision.recip_output_bits");
  }
  const PrecisionConfig d;
  EXPECT_EQ(make_interpolator(d).product_bits(),
            derive_budgets(d).edge_value_bits + d.inv_w_bits + d.recip_output_bits);
}

// pack_rgba8 is the fragment path's int64 form of converting c * 255 to Unorm8 (u8.0, round half
// to even, saturating): equal for every s15.AF value from below 0 to above 1, at every AF.
TEST(Interp, PackRgba8EqualsTheUnorm8Conversion) {
  long checked = 0;
  for (int af = 4; af <= 16; ++af) {
    const std::int32_t one = std::int32_t(1) << af;
    for (std::int32_t c = -one / 4 - 3; c <= one + one / 4 + 3; ++c) {
      std::array<std::int32_t, kMaxAttributes> a{};
      a[0] = c;
      a[1] = std::numeric_limits<std::int32_t>::max() >> (16 - af);  // s15.AF extremes
      a[2] = std::numeric_limits<std::int32_t>::min() >> (16 - af);
      a[3] = one - c;
      const auto px = pack_rgba8(a, af);
      for (int k = 0; k < 4; ++k) {
        const auto want = Unorm8::from_scaled(i128(a[std::size_t(k)]) * 255, af).raw();
        ASSERT_EQ(px[std::size_t(k)], want) << "AF " << af << " c " << a[std::size_t(k)];
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 100000);
}

TEST(Interp, AttributesRoundHalfEvenAndUnusedChannelsZero) {
  const Interpolator ip = make_interpolator(PrecisionConfig{});
  SetupTriangle t;
  t.num_attributes = 2;
  t.attr[0][0] = 1;
  t.attr[1][0] = 2;
  t.attr[2][0] = 0;
  t.attr[0][1] = 3;
  t.attr[1][1] = 4;
  t.attr[2][1] = 3;
  t.attr[0][5] = 77;  // beyond num_attributes: ignored
  std::array<std::int32_t, kMaxAttributes> out{};
  out.fill(-1);
  // Half of 1 and half of 2: 1.5 -> even 2; half of 3 and half of 4: 3.5 -> even 4.
  ip.attributes(t, {1 << 15, 1 << 15, 0}, out);
  EXPECT_EQ(out[0], 2);
  EXPECT_EQ(out[1], 4);
  // A quarter: 0.25 * 2 + 0.75 * 1 = 1.25 -> 1.
  ip.attributes(t, {3 << 14, 1 << 14, 0}, out);
  EXPECT_EQ(out[0], 1);
  for (int c = 2; c < kMaxAttributes; ++c)
    EXPECT_EQ(out[c], 0);
}

TEST(Interp, StatsAccumulate) {
  InterpStats a{1, 2, 3}, b{10, 20, 30};
  a += b;
  EXPECT_EQ(a.fragments, 11u);
  EXPECT_EQ(a.reciprocals, 22u);
  EXPECT_EQ(a.clamped_outside, 33u);
}

// The loops over kCases in both modes: a case's name and its interpolator in `mode`.
std::string case_name(const InterpCase& c, InterpMode mode) {
  return std::string(c.name) + (mode == InterpMode::Affine ? " affine" : "");
}
Interpolator case_interpolator(const InterpCase& c, InterpMode mode) {
  PrecisionConfig pc = c.precision();
  pc.interpolation = mode;
  return make_interpolator(pc);
}

// BaryPlanes (Interpolator::planes_into) against the exact 128-bit forms computed here: n_i =
// E_i q_i has coefficients a_i q_i, b_i q_i, c_i q_i and steps a_i q_i 2^(S+1), b_i q_i 2^(S+1);
// the narrow form is taken iff n_i lies within +-2^61 at the four corner pixels of the box
// widened to whole quads, and then n_org is n_i at (x0, y0). Triangles from a few pixels to the
// whole guard band, q up to 2^QF, so that the values meet every width an int64 evaluation of them
// would have to tell apart: a coefficient beyond int64, a corner's product or sum beyond it with
// the coefficients inside, every corner in int64 but one beyond 2^61, and the narrow form.
TEST(Interp, PlanesIntoEqualsTheExactCornerValues) {
  const std::uint64_t seed = test_seed("Interp.PlanesIntoEqualsTheExactCornerValues", 61);
  std::uint64_t coeff_wide = 0, corner_wide = 0, beyond_61 = 0, narrow = 0;
  const i128 i64_max = std::numeric_limits<std::int64_t>::max();
  const i128 i64_min = std::numeric_limits<std::int64_t>::min();
  auto in_i64 = [&](i128 v) { return v >= i64_min && v <= i64_max; };
  for (const InterpCase& c : kCases) {
    for (const InterpMode mode : {InterpMode::Perspective, InterpMode::Affine}) {
      SCOPED_TRACE(case_name(c, mode));
      const Interpolator ip = case_interpolator(c, mode);
      Rng rng(seed);
      BaryPlanes p;
      const std::int64_t lim = std::int64_t(1) << (c.S + c.g + 1);
      for (int n = 0; n < 1500; ++n) {
        // Vertices anywhere in the guard band, their spread log-uniform up to all of it.
        const std::int64_t size = std::int64_t(1) << uniform(rng, c.S + 2, c.S + c.g + 1);
        const std::int64_t cx = uniform(rng, -lim, lim), cy = uniform(rng, -lim, lim);
        TriInput in;
        for (int v = 0; v < 3; ++v) {
          in.x[v] = std::clamp<std::int64_t>(cx + uniform(rng, -size, size), -lim, lim);
          in.y[v] = std::clamp<std::int64_t>(cy + uniform(rng, -size, size), -lim, lim);
          in.q[v] = n % 4 == 0 ? (std::int64_t(1) << c.QF) - 1 : random_q(rng, c.QF);
        }
        const auto t = build_triangle(in, c.S);
        if (!t || t->bbox.empty()) continue;
        ip.planes_into(*t, p);
        // The exact forms.
        std::array<i128, 3> A{}, B{}, C{};
        bool coeffs64 = true;
        for (int i = 0; i < 3; ++i) {
          const i128 q = mode == InterpMode::Affine ? 1 : t->q[std::size_t(i)];
          A[i] = i128(t->edge[i].a) * q;
          B[i] = i128(t->edge[i].b) * q;
          C[i] = i128(t->edge[i].c) * q;
          coeffs64 = coeffs64 && in_i64(A[i]) && in_i64(B[i]) && in_i64(C[i]);
          ASSERT_TRUE(p.a[i] == A[i] && p.b[i] == B[i] && p.c[i] == C[i]) << "triangle " << n;
          ASSERT_TRUE(p.dx[i] == A[i] * (i128(1) << (c.S + 1)) &&
                      p.dy[i] == B[i] * (i128(1) << (c.S + 1)))
              << "triangle " << n;
        }
        const Rect& bb = t->bbox;
        const int x0 = bb.x0 & ~1, y0 = bb.y0 & ~1, x1 = (bb.x1 - 1) | 1, y1 = (bb.y1 - 1) | 1;
        bool fits = true, products64 = true;
        for (int i = 0; i < 3; ++i)
          for (const int px : {x0, x1})
            for (const int py : {y0, y1}) {
              const i128 u = A[i] * sample_coord(px, c.S), w = B[i] * sample_coord(py, c.S);
              const i128 v = u + w + C[i];
              products64 = products64 && in_i64(u) && in_i64(w) && in_i64(u + w) && in_i64(v);
              fits = fits && v <= (i128(1) << 61) && v >= -(i128(1) << 61);
            }
        coeff_wide += !coeffs64;
        corner_wide += coeffs64 && !products64;
        beyond_61 += coeffs64 && products64 && !fits;
        narrow += fits;
        ASSERT_EQ(p.narrow, fits) << "triangle " << n;
        if (!fits) {
          ASSERT_TRUE(p.x0 == 0 && p.y0 == 0 && p.x1 == -1 && p.y1 == -1) << "triangle " << n;
          for (int i = 0; i < 3; ++i)
            ASSERT_TRUE(p.n_org[i] == 0 && p.dx64[i] == 0 && p.dy64[i] == 0) << "triangle " << n;
          continue;
        }
        ASSERT_TRUE(p.x0 == x0 && p.y0 == y0 && p.x1 == x1 && p.y1 == y1) << "triangle " << n;
        for (int i = 0; i < 3; ++i) {
          const i128 org = A[i] * sample_coord(x0, c.S) + B[i] * sample_coord(y0, c.S) + C[i];
          ASSERT_TRUE(p.n_org[i] == org && p.dx64[i] == p.dx[i] && p.dy64[i] == p.dy[i])
              << "triangle " << n << " plane " << i;
        }
      }
    }
  }
  std::cout << "[interp] planes: " << coeff_wide << " with a coefficient beyond int64, "
            << corner_wide << " with a corner beyond it, " << beyond_61 << " in int64 beyond 2^61, "
            << narrow << " narrow\n";
  EXPECT_GT(coeff_wide, 1000u);
  EXPECT_GT(corner_wide, 100u);
  EXPECT_GT(beyond_61, 30u);
  EXPECT_GT(narrow, 5000u);
}

// The stepped forms of the fragment back end against the per-sample datapath they replace: for
// every configuration of kCases, perspective and affine, random triangles of every size (so that
// the perspective sum takes both the normalized 64-bit path, sum < 2^63, and the 128-bit one),
// w ratios up to 1e6, and random quads over the bounding box grown by two pixels (helper pixels
// outside the triangle, with negative edge values and, at extreme w ratios, a sum <= 0 that takes
// the clamped fallback), quad_barycentrics() equals barycentrics() pixel by pixel, with the same
// counts, and blend() equals attributes() channel by channel.
TEST(Interp, SteppedFormsEqualThePerSampleDatapath) {
  const std::uint64_t seed = test_seed("Interp.SteppedFormsEqualThePerSampleDatapath", 2026);
  std::uint64_t narrow = 0, wide = 0, outside = 0;
  // Quads through BaryPlanes' 64-bit form and through its 128-bit one; the largest |n_i| the
  // 64-bit form met (its bound is 2^61).
  std::uint64_t form64 = 0, form128 = 0;
  i128 max_n64 = 0;
  int vector_lanes = 0;  // cases whose batched form took the vector lanes
  for (const InterpCase& c : kCases) {
    for (const InterpMode mode : {InterpMode::Perspective, InterpMode::Affine}) {
      SCOPED_TRACE(case_name(c, mode));
      const Interpolator ip = case_interpolator(c, mode);
      Rng rng(seed);
      InterpStats per_sample, stepped, batched, lanes;
      // The in-place forms into one object reused from triangle to triangle (the back end's):
      // every member as a new one's, whatever the triangle before (narrow or wide form, more
      // channels or fewer).
      BaryPlanes reused;
      AttrBlend reused_ab;
      int reuses = 0;
      for (int n = 0; n < 600; ++n) {
        TriInput in = random_input(rng, c);
        in.num_attributes = int(uniform(rng, 1, kMaxAttributes));
        for (int v = 0; v < 3; ++v)
          for (int ch = 0; ch < in.num_attributes; ++ch)
            in.attr[v][ch] = random_attr(rng);
        if (n % 3 == 0) {  // a w ratio of about 1e6
          const std::int64_t qmax = (std::int64_t(1) << c.QF) - 1;
          for (int v = 0; v < 3; ++v)
            in.q[v] = v == n % 2 ? std::max<std::int64_t>(1, qmax / 1000000) : qmax;
        }
        const auto t = build_triangle(in, c.S);
        if (!t || t->bbox.empty()) continue;
        const BaryPlanes planes = ip.planes(*t);
        const AttrBlend ab = ip.attr_blend(*t);
        ip.planes_into(*t, reused);
        ip.attr_blend_into(*t, reused_ab);
        // Every member, as one tuple each (BaryPlanes and AttrBlend have no operator==).
        auto members = [](const BaryPlanes& q) {
          return std::tie(q.a, q.b, q.c, q.dx, q.dy, q.narrow, q.x0, q.y0, q.x1, q.y1, q.n_org,
                          q.dx64, q.dy64);
        };
        auto channels = [](const AttrBlend& q) { return std::tie(q.count, q.base, q.d1, q.d2); };
        ASSERT_TRUE(members(reused) == members(planes)) << "triangle " << n;
        ASSERT_TRUE(channels(reused_ab) == channels(ab)) << "triangle " << n;
        ++reuses;
        // The same quads through the batched form too, in chunks of 16 and 8 (a mask of 0
        // included): the same barycentrics of every masked pixel, the same counts.
        constexpr int kQuads = 24;
        struct QuadPos {
          int x, y;
        };
        QuadPos pos[kQuads];
        std::uint8_t masks[kQuads];
        Interpolator::QuadBary one_by_one[kQuads], batched_out[kQuads];
        for (int k = 0; k < kQuads; ++k) {
          const int qx = int(uniform(rng, t->bbox.x0 - 2, t->bbox.x1 + 1)) & ~1;
          const int qy = int(uniform(rng, t->bbox.y0 - 2, t->bbox.y1 + 1)) & ~1;
          const unsigned mask = k == 5 ? 0u : unsigned(uniform(rng, 1, 15));
          pos[k] = {qx, qy};
          masks[k] = std::uint8_t(mask);
          std::array<std::array<std::int64_t, 3>, 4>& got = one_by_one[k];
          ip.quad_barycentrics(*t, planes, qx, qy, mask, got, stepped);
          const bool form_64 = planes.narrow && qx >= planes.x0 && qx + 1 <= planes.x1 &&
                               qy >= planes.y0 && qy + 1 <= planes.y1;
          ++(form_64 ? form64 : form128);
          for (int bit = 0; bit < 4; ++bit) {
            if (!(mask & (1u << bit))) continue;
            const int px = qx + (bit & 1), py = qy + (bit >> 1);
            const auto e = edge_values(*t, px, py, c.S);
            i128 sum = 0;
            for (int i = 0; i < 3; ++i) {
              const i128 n = e[i] * (mode == InterpMode::Affine ? i128(1) : i128(t->q[i]));
              sum += n;
              if (form_64) max_n64 = std::max(max_n64, n < 0 ? -n : n);
            }
            (sum <= 0 ? outside : sum < (i128(1) << 63) ? narrow : wide) += 1;
            const auto want = ip.barycentrics(*t, px, py, per_sample);
            ASSERT_EQ(got[bit], want) << "pixel (" << px << ", " << py << ")";
            std::array<std::int32_t, kMaxAttributes> a{}, b{};
            ip.attributes(*t, want, a);
            ip.blend(ab, want, b);
            ASSERT_EQ(a, b) << "pixel (" << px << ", " << py << ")";
            std::array<std::int32_t, 4> b4{};
            ip.blend<4>(ab, want, b4);
            for (int ch = 0; ch < std::min(4, in.num_attributes); ++ch)
              ASSERT_EQ(b4[ch], a[ch]) << "channel " << ch;
          }
        }
        ip.quads_barycentrics(*t, planes, pos, masks, Interpolator::kBatchQuads, batched_out,
                              batched);
        ip.quads_barycentrics(*t, planes, pos + Interpolator::kBatchQuads, masks + 16,
                              kQuads - Interpolator::kBatchQuads,
                              batched_out + Interpolator::kBatchQuads, batched);
        for (int k = 0; k < kQuads; ++k) {
          for (int bit = 0; bit < 4; ++bit) {
            if (!(masks[k] & (1u << bit))) continue;
            ASSERT_EQ(batched_out[k][bit], one_by_one[k][bit])
                << "quad (" << pos[k].x << ", " << pos[k].y << ") pixel " << bit;
          }
        }
        // ... and as the colour kernel's lanes (the arrays filled with a marker first: every lane
        // up to the next multiple of 8 is written, 0 where no pixel is).
        for (const int first : {0, Interpolator::kBatchQuads}) {
          const int nq = first == 0 ? Interpolator::kBatchQuads : kQuads - first;
          std::int64_t l1[4 * Interpolator::kBatchQuads], l2[4 * Interpolator::kBatchQuads];
          std::fill(std::begin(l1), std::end(l1), std::int64_t(-7));
          std::fill(std::begin(l2), std::end(l2), std::int64_t(-7));
          ip.quads_lambda_lanes(*t, planes, pos + first, masks + first, nq, l1, l2, lanes);
          for (int j = 0; j < (4 * nq + 7) / 8 * 8; ++j) {
            const int k = first + j / 4, bit = j % 4;
            const bool on = j < 4 * nq && (masks[k] & (1u << bit));
            ASSERT_EQ(l1[j], on ? one_by_one[k][bit][1] : 0) << "lane " << j;
            ASSERT_EQ(l2[j], on ? one_by_one[k][bit][2] : 0) << "lane " << j;
          }
          for (int j = (4 * nq + 7) / 8 * 8; j < 4 * Interpolator::kBatchQuads; ++j)
            ASSERT_EQ(l1[j], -7) << "lane " << j << " beyond the padding";
        }
      }
      EXPECT_EQ(batched.fragments, stepped.fragments);
      EXPECT_EQ(batched.reciprocals, stepped.reciprocals);
      EXPECT_EQ(batched.clamped_outside, stepped.clamped_outside);
      EXPECT_EQ(lanes.fragments, stepped.fragments);
      EXPECT_EQ(lanes.reciprocals, stepped.reciprocals);
      EXPECT_EQ(lanes.clamped_outside, stepped.clamped_outside);
      vector_lanes += ip.vector_barycentrics() ? 1 : 0;
      EXPECT_EQ(stepped.fragments, per_sample.fragments);
      EXPECT_EQ(stepped.reciprocals, per_sample.reciprocals);
      EXPECT_EQ(stepped.clamped_outside, per_sample.clamped_outside);
      EXPECT_GT(reuses, 300);
    }
  }
  std::cout << "[interp] stepped vs per-sample: " << narrow << " samples with sum < 2^63, " << wide
            << " wider, " << outside << " with sum <= 0\n";
  std::cout << "[interp] quads through the 64-bit plane form " << form64 << ", the 128-bit one "
            << form128 << "; largest |n_i| in the 64-bit form 2^"
            << fxp::bit_length(fxp::u128(max_n64)) - 1 << "\n";
  std::cout << "[interp] batched form: vector lanes in " << vector_lanes << " of "
            << 2 * std::size(kCases) << " cases ("
            << (!interp_detail::simd_bary_cpu() ? "not on this CPU"
                : scalar_only()                 ? "FXR_SCALAR set"
                                                : "this CPU has them")
            << ")\n";
  // Where the CPU has them, the default widths and every other case within the kernel's widths
  // (proven64: M + R + 4 <= 62, R <= 28) take them: 5 of the 7 cases, in both modes.
  if (interp_detail::simd_bary_cpu() && !scalar_only()) {
    EXPECT_EQ(vector_lanes, 10);
  }
  EXPECT_GT(narrow, 10000u);
  EXPECT_GT(wide, 10000u);
  EXPECT_GT(outside, 100u);
  EXPECT_GT(form64, 10000u);
  EXPECT_GT(form128, 10000u);
  EXPECT_GE(max_n64, i128(1) << 59);  // the 64-bit form used close to its bound
  EXPECT_LE(max_n64, i128(1) << 61);
}

// pack_rgba8 over every raw value in [-2^AF - 300, 2^AF + 300] for each AF, and the int32
// extremes, against the FPU: c / 2^AF * 255 is exact in float64 and nearbyint rounds half-even.
TEST(PackRgba8, ExhaustiveAgainstExactOracle) {
  for (int AF = 4; AF <= 16; ++AF) {
    const std::int64_t one = std::int64_t(1) << AF;
    auto oracle = [&](std::int64_t raw) {
      const double v = std::clamp(std::ldexp(double(raw), -AF), 0.0, 1.0) * 255.0;
      return std::uint8_t(std::nearbyint(v));
    };
    std::vector<std::int64_t> raws;
    for (std::int64_t r = -one - 300; r <= one + 300; ++r)
      raws.push_back(r);
    raws.push_back(INT32_MIN);
    raws.push_back(INT32_MAX);
    for (std::size_t i = 0; i + 4 <= raws.size(); i += 4) {
      std::array<std::int32_t, kMaxAttributes> a{};
      for (int c = 0; c < 4; ++c)
        a[c] = std::int32_t(raws[i + c]);
      const auto px = pack_rgba8(a, AF);
      for (int c = 0; c < 4; ++c)
        ASSERT_EQ(px[c], oracle(raws[i + c])) << "AF " << AF << " raw " << raws[i + c];
      // The four-channel form of the fixed colour path.
      const std::array<std::int32_t, 4> c4{a[0], a[1], a[2], a[3]};
      ASSERT_EQ(pack_rgba8(c4, AF), px) << "AF " << AF;
    }
  }
  // Hand-derived ties (AF = 16): 0.5 * 255 = 127.5 -> 128; 1/510 of full scale * 255 = 0.5 -> 0.
  std::array<std::int32_t, kMaxAttributes> a{};
  a[0] = 1 << 15;
  EXPECT_EQ(pack_rgba8(a, 16)[0], 128);
}

}  // namespace
}  // namespace fxr::test
