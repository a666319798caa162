// Depth plane accuracy against the rational oracle (docs/depth.md, "Accuracy"): random
// triangles and slivers in D16, D24 and D32F, the budget at its widest accepted configuration,
// monotonicity along a ramp, the clamps, and a float32 plane for comparison.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

#include "depth/depth_test_common.hpp"

namespace fxr::test {
namespace {

using Rng = std::mt19937_64;

std::int64_t uniform(Rng& rng, std::int64_t lo, std::int64_t hi) {
  return std::uniform_int_distribution<std::int64_t>(lo, hi)(rng);
}
double uniform01(Rng& rng) {
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng);
}
std::int64_t even(std::int64_t v, std::int64_t lim) {  // snapped coordinates are even
  v = std::clamp(v, -lim, lim);
  return v - (v & 1);
}

// Vertex depths: uniform, a narrow band (nearly parallel to the screen), or the extremes.
std::array<std::int64_t, 3> random_depths(Rng& rng, int zf) {
  const std::int64_t one = std::int64_t(1) << zf;
  std::array<std::int64_t, 3> z{};
  switch (uniform(rng, 0, 3)) {
    case 0:
      for (auto& v : z)
        v = uniform(rng, 0, one);
      break;
    case 1: {
      const std::int64_t base = uniform(rng, 0, one);
      const std::int64_t band = std::int64_t(1) << uniform(rng, 0, zf - 4);
      for (auto& v : z)
        v = std::clamp<std::int64_t>(base + uniform(rng, -band, band), 0, one);
      break;
    }
    case 2:
      for (auto& v : z)
        v = uniform(rng, 0, 1) ? one : 0;
      break;
    default:  // small depths: exercises the fine end of D32F
      for (auto& v : z)
        v = uniform(rng, 0, std::int64_t(1) << uniform(rng, 0, zf - 8));
      break;
  }
  return z;
}

TriInput random_triangle(Rng& rng, const DepthCase& c) {
  const std::int64_t lim = std::int64_t(1) << (c.g + c.S + 1);
  const int log_size = int(uniform(rng, c.S + 1, c.g + c.S));
  const std::int64_t size = std::int64_t(1) << log_size;
  const std::int64_t cx = uniform(rng, -lim / 2, lim / 2), cy = uniform(rng, -lim / 2, lim / 2);
  TriInput in;
  for (int i = 0; i < 3; ++i) {
    in.x[i] = even(cx + uniform(rng, -size, size), lim);
    in.y[i] = even(cy + uniform(rng, -size, size), lim);
  }
  in.zv = random_depths(rng, c.zf);
  return in;
}

// A long thin triangle around the centre of pixel (px, py): two vertices far apart on one side
// of a line through the sample, the third close to it on the other side.
TriInput random_sliver(Rng& rng, const DepthCase& c, int px, int py) {
  const std::int64_t lim = std::int64_t(1) << (c.g + c.S + 1);
  const double sx = double(sample_coord(px, c.S)), sy = double(sample_coord(py, c.S));
  const double ang = 2 * std::numbers::pi * uniform01(rng);
  const double ux = std::cos(ang), uy = std::sin(ang);
  const double len = std::ldexp(1.0, int(uniform(rng, c.S + 4, c.g + c.S)));
  const double h1 = double(uniform(rng, 1, 16)), h2 = double(uniform(rng, 1, 16));
  const double t[3] = {-len * (0.2 + 0.8 * uniform01(rng)), len * (0.2 + 0.8 * uniform01(rng)),
                       len * (uniform01(rng) - 0.5)};
  const double off[3] = {-h1, -h1, h2};
  TriInput in;
  for (int i = 0; i < 3; ++i) {
    in.x[i] = even(std::llround(sx + t[i] * ux - off[i] * uy), lim);
    in.y[i] = even(std::llround(sy + t[i] * uy + off[i] * ux), lim);
  }
  in.zv = random_depths(rng, c.zf);
  return in;
}

// The cases the accuracy tests run: the default and its formats, truncation, a plane with more
// fraction bits than the vertex depth (P > ZF), and the widest accepted budgets.
std::vector<DepthCase> accuracy_cases() {
  std::vector<DepthCase> v;
  v.push_back({"D24 default (S=8 g=13 ZF=32 k=4)"});
  v.push_back({"D16 default", 8, 13, 12, DepthFormat::D16});
  v.push_back({"D32F default (ZF=32)", 8, 13, 12, DepthFormat::D32F});
  v.push_back({"D24 trn", 8, 13, 12, DepthFormat::D24, 32, 4, fxp::Quant::Trn});
  v.push_back({"D24 S=12 g=13 ZF=24 (P > ZF)", 12, 13, 12, DepthFormat::D24, 24, 4});
  v.push_back({"D32F S=12 g=13 ZF=24", 12, 13, 12, DepthFormat::D32F, 24, 4});
  v.push_back({"D24 S=16 g=12 k=5 (eval 127 bits)", 16, 12, 12, DepthFormat::D24, 32, 5});
  v.push_back({"D24 S=16 g=13 k=2 (eval 127 bits)", 16, 13, 12, DepthFormat::D24, 32, 2});
  v.push_back({"D16 S=4 g=10 k=1", 4, 10, 10, DepthFormat::D16, 20, 1});
  return v;
}

TEST(DepthPlane, MatchesRationalOracleWithinOneLsb) {
  const std::uint64_t seed = test_seed("DepthPlane.MatchesRationalOracleWithinOneLsb", 20240601);
  for (const DepthCase& c : accuracy_cases()) {
    SCOPED_TRACE(c.name);
    Rng rng(seed);
    Budgets b;
    try {
      b = derive_budgets(c.precision());
    } catch (const ConfigError& e) {
      std::cout << "[depth] " << c.name << ": refused by derive_budgets (" << e.what() << ")\n";
      continue;
    }
    Tally all, slivers;
    int failures = 0;
    for (int n = 0; n < 1500 && failures < 5; ++n) {
      const auto t = make_depth_tri(c, b, random_triangle(rng, c));
      if (!t) continue;
      for (int s = 0; s < 4; ++s) {
        int px = t->bbox.x0, py = t->bbox.y0;
        if (!t->bbox.empty()) {
          px = int(uniform(rng, t->bbox.x0, t->bbox.x1 - 1));
          py = int(uniform(rng, t->bbox.y0, t->bbox.y1 - 1));
        } else {  // no centre inside the box: the pixel nearest vertex 0 (within 1/2 pixel)
          px = int(floor_div(t->x[0], std::int64_t(1) << (c.S + 1)));
          py = int(floor_div(t->y[0], std::int64_t(1) << (c.S + 1)));
        }
        if (!check_sample(c, *t, px, py, all)) ++failures;
      }
    }
    const int half_range = 1 << (c.g - 1);
    for (int n = 0; n < 1500 && failures < 5; ++n) {
      const int px = int(uniform(rng, -half_range, half_range));
      const int py = int(uniform(rng, -half_range, half_range));
      const auto t = make_depth_tri(c, b, random_sliver(rng, c, px, py));
      if (!t) continue;
      if (!check_sample(c, *t, px, py, slivers)) ++failures;
      // And pixels along the sliver (mostly outside it, where the clamp applies).
      for (int s = 0; s < 2 && !t->bbox.empty(); ++s) {
        const double f = uniform01(rng);
        const int qx = std::clamp(int(std::lround(t->bbox.x0 + f * (t->bbox.width() - 1))),
                                  t->bbox.x0, t->bbox.x1 - 1);
        const int qy = std::clamp(int(std::lround(t->bbox.y0 + f * (t->bbox.height() - 1))),
                                  t->bbox.y0, t->bbox.y1 - 1);
        if (!check_sample(c, *t, qx, qy, slivers)) ++failures;
      }
    }
    all.print(c.name + ", random triangles");
    slivers.print(c.name + ", slivers");
    EXPECT_GT(all.samples, 5000u);
    EXPECT_GT(slivers.samples, 3000u);
    // A mismatch needs a rounding boundary between the plane value and the exact one, which
    // are less than 2^-k LSB apart: over samples whose fractional parts spread evenly, the
    // mismatch rate is below 2^-k (UNORM; D32F below its threshold is not covered by this).
    if (c.format != DepthFormat::D32F) {
      const double rate =
          1.0 - double(all.exact + slivers.exact) / double(all.samples + slivers.samples);
      EXPECT_LE(rate, std::ldexp(1.0, -c.k)) << c.name;
    }
  }
}

// The widest accepted configurations for depth: at S = 16 (the largest subpixel precision) and
// g = 13 and 12, D24, ZF = 32, the largest guard-bit count k that derive_budgets accepts (one
// more is refused). A sliver along the diagonal of the guard band with area2 = 4 (the least for
// even coordinates) has the steepest slopes; every partial sum of its evaluation at extreme
// samples must stay below 2^(depth_eval_bits - 1), and the stored value within 1 LSB.
TEST(DepthPlane, BudgetAtTheWidestAcceptedConfig) {
  for (int g : {13, 12}) {
    DepthCase c{"widest", 16, g, 12, DepthFormat::D24, 32, 0};
    for (int k = 1; k <= 16; ++k) {
      DepthCase t = c;
      t.k = k;
      try {
        derive_budgets(t.precision());
        c.k = k;
      } catch (const ConfigError&) {
        break;
      }
    }
    if (c.k == 0) {
      std::cout << "[depth] S=16 g=" << g << " D24: refused for every k\n";
      continue;
    }
    DepthCase over = c;
    over.k = c.k + 1;
    EXPECT_THROW(derive_budgets(over.precision()), ConfigError);
    const Budgets b = derive_budgets(c.precision());
    ASSERT_LE(b.depth_eval_bits, 127);
    const i128 limit = i128(1) << (b.depth_eval_bits - 1);
    const std::int64_t X = std::int64_t(1) << (c.g + c.S + 1);
    const std::int64_t one = std::int64_t(1) << c.zf;
    int max_bits = 0;
    Tally tally;
    // Slivers v0 = (-X, -X), v1 = (X, X - 2), v2 = v0 + (2, 2): area2 = 4; the depth patterns put
    // the full depth range across the 2-unit width; the flips cover the signs of dzdx and dzdy.
    const std::array<std::array<std::int64_t, 3>, 4> depth_patterns{
        {{0, 0, one}, {one, one, 0}, {0, one, 0}, {one, 0, one}}};
    for (int flip = 0; flip < 4; ++flip) {
      for (const auto& zv : depth_patterns) {
        const std::int64_t sx = (flip & 1) ? -1 : 1, sy = (flip & 2) ? -1 : 1;
        TriInput in;
        in.x = {-X * sx, X * sx, (-X + 2) * sx};
        in.y = {-X * sy, (X - 2) * sy, (-X + 2) * sy};
        in.zv = zv;
        const auto t = make_depth_tri(c, b, in);
        ASSERT_TRUE(t.has_value());
        ASSERT_EQ(t->area2, 4);
        // Extreme pixels: the corners of the guard band and points along the sliver.
        const int P = 1 << c.g;
        std::vector<std::pair<int, int>> pixels{{-P, -P}, {P - 1, P - 1}, {-P, P - 1}, {P - 1, -P}};
        for (int i = 0; i <= 16; ++i) {
          const int p = -P + int((std::int64_t(2 * P - 1) * i) / 16);
          pixels.push_back({p * int(sx), p * int(sy)});
          pixels.push_back({p * int(sx), (p + 1) * int(sy)});
        }
        for (auto [px, py] : pixels) {
          DepthEvalTrace tr;
          depth_plane_value(t->plane, sample_coord(px, c.S), sample_coord(py, c.S), &tr);
          for (i128 v : {t->plane.dzdx, t->plane.dzdy, tr.term_x, tr.term_y, tr.sum_x, tr.sum}) {
            const fxp::u128 mag = fxp::u128(v < 0 ? -v : v);
            EXPECT_LT(mag, fxp::u128(limit));
            max_bits = std::max(max_bits, fxp::bit_length(mag));
          }
          check_sample(c, *t, px, py, tally);
        }
      }
    }
    std::cout << "[depth] widest accepted at S=16 g=" << g << " D24 ZF=32: k=" << c.k
              << ", widest partial sum " << max_bits
              << " bits + sign; budgets depth_eval_bits = " << b.depth_eval_bits
              << ", depth_coef_bits = " << b.depth_coef_bits << "\n";
    tally.print("S=16 g=" + std::to_string(g) + " k=" + std::to_string(c.k) + ", extreme slivers");
  }
  // A sample far outside the budgeted range overflows loudly instead of wrapping.
  DepthPlane steep;
  steep.dzdx = i128(1) << 100;
  EXPECT_THROW(depth_plane_value(steep, std::int64_t(1) << 40, 0), fxp::OverflowError);
}

TEST(DepthPlane, MonotonicAlongARamp) {
  for (DepthFormat f : {DepthFormat::D16, DepthFormat::D24, DepthFormat::D32F}) {
    DepthCase c{"ramp", 8, 13, 12, f};
    const Budgets b = derive_budgets(c.precision());
    const std::int64_t u = std::int64_t(1) << (c.S + 1);  // one pixel in internal units
    const std::int64_t one = std::int64_t(1) << c.zf;
    // A shallow ramp in x (a step below 1 LSB per pixel in D24) and a steep one.
    for (auto [z0, z1] : {std::pair{one / 3, one / 3 + (one >> 14)}, std::pair{0L, one}}) {
      TriInput in;
      in.x = {0, 4096 * u, 0};
      in.y = {0, 0, 4096 * u};
      in.zv = {z0, z1, z0};
      const auto t = make_depth_tri(c, b, in);
      ASSERT_TRUE(t);
      for (int py : {0, 100, 2000}) {
        std::uint32_t prev = 0;
        for (int px = 0; px + py < 4096; ++px) {
          const std::uint32_t d = depth_at(c.depth_config(), t->plane, px, py, c.S);
          if (px > 0) {
            ASSERT_GE(d, prev) << name(f) << " px " << px << " py " << py;
          }
          prev = d;
        }
      }
    }
  }
}

TEST(DepthPlane, ClampsToZeroOneAndTheVertexRange) {
  for (DepthFormat f : {DepthFormat::D16, DepthFormat::D24, DepthFormat::D32F}) {
    DepthCase c{"clamp", 8, 13, 12, f};
    const Budgets b = derive_budgets(c.precision());
    const DepthConfig dc = c.depth_config();
    const std::int64_t u = std::int64_t(1) << (c.S + 1);
    const std::int64_t one = std::int64_t(1) << c.zf;
    // Full range 0..1 across x over 64 pixels: the plane extrapolates below 0 and above 1.
    TriInput in;
    in.x = {0, 64 * u, 0};
    in.y = {0, 0, 64 * u};
    in.zv = {0, one, 0};
    auto t = make_depth_tri(c, b, in);
    ASSERT_TRUE(t);
    EXPECT_EQ(depth_at(dc, t->plane, -50, 10, c.S), 0u);
    EXPECT_EQ(depth_at(dc, t->plane, 200, 10, c.S), depth_max_value(f));
    // Vertex range [1/4, 1/2]: outside the triangle the plane reaches past 1/2 and below 1/4,
    // the stored value stops at the converted vertex depths.
    in.zv = {one / 4, one / 2, one / 4};
    t = make_depth_tri(c, b, in);
    ASSERT_TRUE(t);
    const ExactDepth quarter{1, 4}, half{1, 2};
    EXPECT_EQ(depth_at(dc, t->plane, -50, 10, c.S), std::uint32_t(oracle_value(c, quarter)));
    EXPECT_EQ(depth_at(dc, t->plane, 200, 10, c.S), std::uint32_t(oracle_value(c, half)));
    // UNORM 1/2 is (2^n - 1)/2 = 2^(n-1) - 1/2: a tie, rounded to the even 2^(n-1).
    if (f != DepthFormat::D32F) {
      const int n = f == DepthFormat::D16 ? 16 : 24;
      EXPECT_EQ(depth_at(dc, t->plane, 200, 10, c.S), 1u << (n - 1));
    } else {
      EXPECT_EQ(depth_at(dc, t->plane, 200, 10, c.S), 0x3f000000u);  // 0.5f
    }
  }
}

// Why the fixed-point plane exists: a float32 plane equation, as software rasterizers write it
// (z = c + dzdx * x + dzdy * y with c = z0 - dzdx * x0 - dzdy * y0, all in float), is many LSB
// off in D24 on long slivers far from the origin. The vertex-relative float form
// z0 + dzdx * (x - x0) + dzdy * (y - y0) is measured as well. Only the fixed-point bound is
// asserted.
TEST(DepthPlane, Float32PlaneComparison) {
  const std::uint64_t seed = test_seed("DepthPlane.Float32PlaneComparison", 77);
  const DepthCase c{"D24 default"};
  const Budgets b = derive_budgets(c.precision());
  const double scale = double((1 << 24) - 1);
  for (int kind = 0; kind < 2; ++kind) {
    Rng rng(seed);
    std::int64_t max_fixed = 0, max_float = 0, max_rel = 0;
    double sum_float = 0, sum_rel = 0;
    int n = 0;
    Tally tally;
    for (int it = 0; it < 3000; ++it) {
      const int half_range = 1 << (c.g - 1);
      const int px = int(uniform(rng, -half_range, half_range));
      const int py = int(uniform(rng, -half_range, half_range));
      const TriInput in = kind == 0 ? random_triangle(rng, c) : random_sliver(rng, c, px, py);
      const auto t = make_depth_tri(c, b, in);
      if (!t) continue;
      int qx = px, qy = py;
      if (kind == 0) {
        if (t->bbox.empty()) continue;
        qx = int(uniform(rng, t->bbox.x0, t->bbox.x1 - 1));
        qy = int(uniform(rng, t->bbox.y0, t->bbox.y1 - 1));
      }
      // Samples inside the triangle only: a software rasterizer clamps to [0, 1], not to the
      // vertex range, so outside samples would measure extrapolation rather than precision.
      if (!oracle_inside(t->x, t->y, sample_coord(qx, c.S), sample_coord(qy, c.S))) continue;
      const ExactDepth e =
          exact_depth(t->x, t->y, t->zv, sample_coord(qx, c.S), sample_coord(qy, c.S), c.zf);
      const std::int64_t want = oracle_unorm(e, 24, true);
      check_sample(c, *t, qx, qy, tally);
      max_fixed = std::max(
          max_fixed,
          std::abs(std::int64_t(depth_at(c.depth_config(), t->plane, qx, qy, c.S)) - want));
      // The float32 plane from the same snapped vertices (in pixels) and depths.
      const float inv = std::ldexp(1.0f, -(c.S + 1));
      float xf[3], yf[3], zf[3];
      for (int i = 0; i < 3; ++i) {
        xf[i] = float(t->x[i]) * inv;
        yf[i] = float(t->y[i]) * inv;
        zf[i] = float(std::ldexp(double(t->zv[i]), -c.zf));
      }
      const float x10 = xf[1] - xf[0], y10 = yf[1] - yf[0], x20 = xf[2] - xf[0],
                  y20 = yf[2] - yf[0], z10 = zf[1] - zf[0], z20 = zf[2] - zf[0];
      const float area = x10 * y20 - x20 * y10;
      if (area == 0.0f) continue;
      const float dzdx = (z10 * y20 - z20 * y10) / area;
      const float dzdy = (z20 * x10 - z10 * x20) / area;
      const float c0 = zf[0] - dzdx * xf[0] - dzdy * yf[0];
      const float z = c0 + dzdx * (float(qx) + 0.5f) + dzdy * (float(qy) + 0.5f);
      const float zrel =
          zf[0] + dzdx * (float(qx) + 0.5f - xf[0]) + dzdy * (float(qy) + 0.5f - yf[0]);
      auto to_d24 = [&](float v) {
        const double zc = std::isfinite(v) ? std::clamp(double(v), 0.0, 1.0) : 0.0;
        return std::llround(zc * scale);
      };
      const std::int64_t err = std::abs(to_d24(z) - want);
      const std::int64_t err_rel = std::abs(to_d24(zrel) - want);
      max_float = std::max(max_float, err);
      sum_float += double(err);
      max_rel = std::max(max_rel, err_rel);
      sum_rel += double(err_rel);
      ++n;
    }
    std::cout << "[depth] float32 plane vs fixed point, D24, "
              << (kind == 0 ? "random triangles" : "slivers") << " (" << n
              << " samples): fixed point max error " << max_fixed
              << " LSB; float32 c + dzdx*x + dzdy*y max " << max_float << " LSB (mean "
              << sum_float / std::max(n, 1) << "); float32 vertex-relative max " << max_rel
              << " LSB (mean " << sum_rel / std::max(n, 1) << ")\n";
    EXPECT_LE(max_fixed, 1);
  }
}

// The 64-bit form's condition by its definition (depth_unit.cpp, depth_quad_setup): the plane's
// range, the steps, and the plane at the pixels a quad of the box may reach (one before the
// first column and row to one past the last), within +-2^62; here at a grid of them that holds
// the four corners, the edges' neighbours and the origin.
bool narrow_by_definition(const DepthQuadEval& ev, const Rect& bb) {
  const i128 lim = i128(1) << 62;
  const i128 w = std::max(bb.width() - 1, 0), h = std::max(bb.height() - 1, 0);
  bool ok = true;
  for (const i128 v : {ev.zmin, ev.zmax, ev.step_x, ev.step_y})
    ok = ok && v > -lim && v < lim;
  for (const i128 i : {i128(-1), i128(0), i128(1), w / 2, w, w + 1}) {
    for (const i128 j : {i128(-1), i128(0), i128(1), h / 2, h, h + 1}) {
      const i128 v = ev.z_org + i * ev.step_x + j * ev.step_y;
      ok = ok && v > -lim && v < lim;
    }
  }
  return ok;
}

// The fragment path's quad evaluator (one evaluation, exact steps) gives the same stored value
// as the per-sample depth_at on every pixel of every quad, for every case; the 64-bit form is
// taken exactly where its condition holds.
TEST(DepthPlane, QuadStepperEqualsPerSampleEvaluation) {
  Rng rng(test_seed("DepthPlane.QuadStepperEqualsPerSampleEvaluation", 41));
  for (const DepthCase& c : accuracy_cases()) {
    const Budgets b = derive_budgets(c.precision());
    const DepthConfig dc = c.depth_config();
    int compared = 0, narrow = 0, wide = 0;
    for (int k = 0; k < 300; ++k) {
      const auto t = make_depth_tri(c, b, random_triangle(rng, c));
      if (!t) continue;
      // Quads anywhere in the viewport (the bounding box of the fragment path is the
      // triangle's, clamped to the viewport; a wider box only makes the 64-bit path rarer).
      const Rect box{0, 0, 1 << c.v, 1 << c.v};
      auto origin = [&](const std::array<std::int64_t, 3>& v) {
        const std::int64_t p = std::min({v[0], v[1], v[2]}) >> (c.S + 1);
        return int(std::clamp<std::int64_t>(p, 0, (1 << c.v) - 4));
      };
      const Rect tight{origin(t->x), origin(t->y), 1 << c.v, 1 << c.v};
      for (const Rect& bb : {box, tight}) {
        const DepthQuadEval ev = depth_quad_setup(t->plane, bb, c.S);
        (ev.narrow ? narrow : wide) += 1;
        ASSERT_EQ(ev.narrow, narrow_by_definition(ev, bb)) << c.name << " triangle " << k;
        for (int s = 0; s < 8; ++s) {
          const int qx = bb.x0 + 2 * int(uniform(rng, 0, (bb.width() - 2) / 2));
          const int qy = bb.y0 + 2 * int(uniform(rng, 0, (bb.height() - 2) / 2));
          std::array<std::uint32_t, 4> q{};
          depth_quad(dc, ev, qx, qy, q);
          for (int bit = 0; bit < 4; ++bit) {
            ASSERT_EQ(q[bit], depth_at(dc, t->plane, qx + (bit & 1), qy + (bit >> 1), c.S))
                << c.name << " triangle " << k << " quad " << qx << "," << qy << " bit " << bit
                << (ev.narrow ? " (64-bit path)" : " (128-bit path)");
            ++compared;
          }
        }
      }
    }
    std::cout << "[depth] " << c.name << ": quad stepper compared " << compared << " samples, "
              << narrow << " planes on the 64-bit path, " << wide << " on the 128-bit path\n";
    EXPECT_GT(compared, 1000) << c.name;
  }
}

// The 64-bit form's condition covers every pixel a quad of the box may reach, the corners
// (one past the last column, one before the first row) and (one before the first column, one
// past the last row) included. Hand-derived, on a one-pixel box (its quad's pixels reach i, j in
// -1..1), z_org = c, step_x = A, step_y = -A, A = 0.6 L, L = 2^62: the plane at (i, j) is
// c + (i - j) A; with c = 0.3 L it is within +-L everywhere but at (1, -1), c + 2A = 1.5 L; with
// c = -0.3 L everywhere but at (-1, 1), -1.5 L. Either takes the 128-bit form. (The condition
// before issue 13's twelfth round missed both corners and took the 64-bit form in each.)
// Without the cross slope every value is within |c| + A = 0.9 L: the 64-bit form.
TEST(DepthPlane, QuadSetupCoversEveryPixelAQuadReaches) {
  const int S = 8;
  const i128 unit = i128(1) << (S + 1);
  const i128 L = i128(1) << 62;
  const i128 slope = (L / 10 * 6) / unit;  // step = slope * unit, about 0.6 L
  for (const int sign : {1, -1}) {
    DepthPlane pl;
    pl.x_ref = sample_coord(10, S);
    pl.y_ref = sample_coord(20, S);
    pl.z0 = sign * (L / 10 * 3);
    pl.dzdx = slope;
    pl.dzdy = -slope;
    const Rect one{10, 20, 11, 21};
    const DepthQuadEval ev = depth_quad_setup(pl, one, S);
    ASSERT_EQ(ev.z_org, pl.z0);
    ASSERT_EQ(ev.step_x, slope * unit);
    EXPECT_FALSE(ev.narrow) << "c = " << sign << " * 0.3 L";
    pl.dzdy = 0;
    EXPECT_TRUE(depth_quad_setup(pl, one, S).narrow) << "c = " << sign << " * 0.3 L";
  }
}

// depth_at64 (the per-transaction 64-bit datapath of the depth unit's vectors and the RTL
// cosimulation, with its exact fallback) gives depth_at's value on every pixel, for every case
// (D32F and the wide planes of slivers take the fallback).
TEST(DepthPlane, PerPixel64BitPathEqualsDepthAt) {
  Rng rng(test_seed("DepthPlane.PerPixel64BitPathEqualsDepthAt", 43));
  for (const DepthCase& c : accuracy_cases()) {
    const Budgets b = derive_budgets(c.precision());
    const DepthConfig dc = c.depth_config();
    int compared = 0;
    for (int k = 0; k < 300; ++k) {
      const auto t = make_depth_tri(c, b, random_triangle(rng, c));
      if (!t) continue;
      for (int s = 0; s < 16; ++s) {
        const int px = int(uniform(rng, 0, (1 << c.v) - 1));
        const int py = int(uniform(rng, 0, (1 << c.v) - 1));
        ASSERT_EQ(depth_at64(dc, t->plane, px, py, c.S), depth_at(dc, t->plane, px, py, c.S))
            << c.name << " triangle " << k << " pixel " << px << "," << py;
        ++compared;
      }
    }
    EXPECT_GT(compared, 1000) << c.name;
  }
}

}  // namespace
}  // namespace fxr::test
