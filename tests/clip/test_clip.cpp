// Tests of homogeneous clipping and the viewport transform: near-plane intersections against
// points derived by hand, a float64 Sutherland-Hodgman oracle written here for random
// triangles (seed printed, FXR_SEED overrides), w <= 0 never reaching the divide, non-finite
// rejection, the guard band bound, trivial accept outside the viewport, culling, shared-edge
// agreement, orientation, the viewport conventions and the counters.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <random>

#include "common/seed.hpp"
#include "fxr/clip/clip.hpp"

namespace fxr {
namespace {

ClipVertex cv(double x, double y, double z, double w, float a0 = 0) {
  ClipVertex v;
  v.pos = {float(x), float(y), float(z), float(w)};
  v.attr[0] = a0;
  return v;
}

ClipTriangle tri(ClipVertex a, ClipVertex b, ClipVertex c, int num_attributes = 0) {
  ClipTriangle t;
  t.v = {a, b, c};
  t.num_attributes = num_attributes;
  return t;
}

// ---- The float64 oracle: clip space -> window space, written independently of the model. ----

// A clip-space vertex with bounds on the FP32 error the model may have in it: e for the
// position (absolute, clip units), ea for attribute 0. Input vertices are exact (e = ea = 0).
struct D4 {
  double x, y, z, w, a;
  double e = 0, ea = 0;
};
constexpr double kU = 0x1p-24;  // FP32 unit roundoff
struct DWin {
  double x, y, z, a;
};

// The guard band in NDC, from x_w = (x_n + 1) W/2 + x0 (gl) or x_n W/2 + (W-1)/2 + x0 (seed)
// solved for x_n at x_w = +-(2^g - 1).
struct Oracle {
  ClipConfig cfg;
  double xlo, xhi, ylo, yhi;
  explicit Oracle(const ClipConfig& c) : cfg(c) {
    const double g = std::pow(2.0, c.guard_band_bits) - 1;
    const Rect& v = c.viewport;
    const bool gl = c.convention == ViewportConvention::GL;
    auto inv = [&](double xw, double x0, double W) {
      return gl ? 2 * (xw - x0) / W - 1 : 2 * (xw - x0 - (W - 1) / 2) / W;
    };
    xlo = inv(-g, v.x0, v.width());
    xhi = inv(g, v.x0, v.width());
    ylo = inv(-g, v.y0, v.height());
    yhi = inv(g, v.y0, v.height());
  }
  double dist(int p, const D4& v) const {
    switch (p) {
      case 0:
        return cfg.clip_depth == ClipDepth::ZeroToOne ? v.z : v.z + v.w;
      case 1:
        return v.w - v.z;
      case 2:
        return v.w - std::pow(2.0, -20);
      case 3:
        return v.x - xlo * v.w;
      case 4:
        return xhi * v.w - v.x;
      case 5:
        return v.y - ylo * v.w;
      default:
        return yhi * v.w - v.y;
    }
  }
  // Culled when all vertices lie outside one plane of the view volume (|x|, |y| <= w, near,
  // far, w >= 2^-20); else clipped against the clip planes (near, far, w, guard band).
  std::vector<D4> clip(std::vector<D4> poly) const {
    for (int p = 0; p < 7; ++p) {
      auto out = [&](const D4& v) {
        switch (p) {
          case 0:
            return v.x < -v.w;
          case 1:
            return v.x > v.w;
          case 2:
            return v.y < -v.w;
          case 3:
            return v.y > v.w;
          default:
            return dist(p - 4, v) < 0;  // near, far, w
        }
      };
      if (out(poly[0]) && out(poly[1]) && out(poly[2])) return {};
    }
    for (int p = 0; p < 7 && poly.size() >= 3; ++p) {
      std::vector<D4> out;
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const D4& a = poly[i];
        const D4& b = poly[(i + 1) % poly.size()];
        const double da = dist(p, a), db = dist(p, b);
        if (da >= 0) out.push_back(a);
        if ((da >= 0) != (db >= 0)) {
          const double t = da / (da - db);
          D4 r{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z),
               a.w + t * (b.w - a.w), a.a + t * (b.a - a.a)};
          // FP32 error budget: each plane function has coefficients of magnitude <= cp, so
          // its value errs by delta = cp (e + 4u |v|); t = da / (da - db) then errs by
          // dt = (delta_a + delta_b) / |da - db| + 4u, which moves the point by dt * span
          // along the edge; the snap onto the plane multiplies by cp once more.
          const double cp =
              1 + std::max({std::abs(xlo), std::abs(xhi), std::abs(ylo), std::abs(yhi)});
          auto mag = [](const D4& v) {
            return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z), std::abs(v.w)});
          };
          const double dt =
              cp * (a.e + b.e + 4 * kU * (mag(a) + mag(b))) / std::abs(da - db) + 4 * kU;
          const double span = std::max(
              {std::abs(b.x - a.x), std::abs(b.y - a.y), std::abs(b.z - a.z), std::abs(b.w - a.w)});
          r.e = cp * (std::max(a.e, b.e) + dt * span + 4 * kU * (mag(a) + mag(b)));
          r.ea = std::max(a.ea, b.ea) + dt * std::abs(b.a - a.a) +
                 4 * kU * (std::abs(a.a) + std::abs(b.a));
          out.push_back(r);
        }
      }
      poly = out;
    }
    return poly.size() >= 3 ? poly : std::vector<D4>{};
  }
  DWin window(const D4& v) const {
    const Rect& r = cfg.viewport;
    const double xn = v.x / v.w, yn = v.y / v.w, zn = v.z / v.w;
    const double W = r.width(), H = r.height();
    DWin o;
    if (cfg.convention == ViewportConvention::GL) {
      o.x = (xn + 1) * W / 2 + r.x0;
      o.y = (yn + 1) * H / 2 + r.y0;
    } else {
      o.x = xn * W / 2 + (W - 1) / 2 + r.x0;
      o.y = yn * H / 2 + (H - 1) / 2 + r.y0;
    }
    const double n = cfg.depth_near, f = cfg.depth_far;
    o.z = cfg.clip_depth == ClipDepth::NegOneToOne ? n + (f - n) * (zn + 1) / 2 : n + (f - n) * zn;
    o.a = v.a;
    return o;
  }
};

D4 d4(const ClipVertex& v) {
  return {v.pos[0], v.pos[1], v.pos[2], v.pos[3], v.attr[0], 0, 0};
}

// Window x and y agree to `tol` relative to the vertex's larger coordinate (FP32 clip
// arithmetic errs in proportion to the coordinates' magnitude), depth and attribute to 10 tol.
bool near_win(const WindowVertex& w, const DWin& d, double tol) {
  const double scale = 1 + std::max(std::abs(d.x), std::abs(d.y));
  return std::abs(w.x - d.x) <= tol * scale && std::abs(w.y - d.y) <= tol * scale &&
         std::abs(w.z - d.z) <= 10 * tol &&
         std::abs(w.attr[0] - d.a) <= 10 * tol * (1 + std::abs(d.a));
}

double area2(const WindowVertex& a, const WindowVertex& b, const WindowVertex& c) {
  return (double(b.x) - a.x) * (double(c.y) - a.y) - (double(c.x) - a.x) * (double(b.y) - a.y);
}

// ---- Tests ----

TEST(Clip, NearPlaneIntersectionsByHand) {
  // v0 = (0,0,-2,1) is in front of the near plane (z + w = -1); v1 = (1,0,0,2) and
  // v2 = (0,1,0.5,1.5) are inside. Edge v1-v0: d = 2 and -1, t = 2/3 from v1:
  // (1/3, 0, -4/3, 4/3). Edge v2-v0: d = 2 and -1, t = 2/3 from v2: (0, 1/3, -7/6, 7/6).
  // Attribute 0 is 0, 1, 2 at v0, v1, v2: 1/3 and 2/3 at the two intersections.
  const ClipConfig cfg;
  std::vector<WindowTriangle> out;
  ClipStats st;
  clip_triangle(cfg, tri(cv(0, 0, -2, 1, 0), cv(1, 0, 0, 2, 1), cv(0, 1, 0.5, 1.5, 2), 1), out, st);
  EXPECT_EQ(st.clipped, 1u);
  ASSERT_EQ(out.size(), 2u);  // a quadrilateral, fanned
  EXPECT_EQ(st.triangles_out, 2u);
  const Oracle o(cfg);
  const DWin want[4] = {o.window({1.0 / 3, 0, -4.0 / 3, 4.0 / 3, 1.0 / 3}),
                        o.window({1, 0, 0, 2, 1}), o.window({0, 1, 0.5, 1.5, 2}),
                        o.window({0, 1.0 / 3, -7.0 / 6, 7.0 / 6, 2.0 / 3})};
  // Sutherland-Hodgman from edge (v0, v1): I01, v1, v2, I20; fan from I01.
  const WindowVertex* got[4] = {&out[0].v[0], &out[0].v[1], &out[0].v[2], &out[1].v[2]};
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(near_win(*got[i], want[i], 1e-6))
        << i << ": " << got[i]->x << "," << got[i]->y << "," << got[i]->z << " vs " << want[i].x
        << "," << want[i].y << "," << want[i].z;
  }
  EXPECT_EQ(out[1].v[0].x, out[0].v[0].x);  // the fan's shared first vertex
  EXPECT_EQ(out[0].v[0].z, 0.0f);           // exactly on the near plane: z_n = -1 -> depth 0
  EXPECT_NEAR(out[0].v[0].inv_w, 0.75, 1e-7);
}

TEST(Clip, NearPlaneZeroToOne) {
  // Near plane z >= 0: edge (0,0,-1,1) - (0,0,1,1) meets it halfway, at window depth n.
  ClipConfig cfg;
  cfg.clip_depth = ClipDepth::ZeroToOne;
  cfg.depth_near = 0.25;
  cfg.depth_far = 0.75;
  std::vector<WindowTriangle> out;
  ClipStats st;
  clip_triangle(cfg, tri(cv(0, 0, -1, 1), cv(0.5, 0, 1, 1), cv(0, 0.5, 1, 1)), out, st);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].v[0].z, 0.25f);
  EXPECT_NEAR(out[0].v[1].z, 0.75f, 1e-7);  // z_n = 1 -> far end of the depth range
}

TEST(Clip, FarPlane) {
  // (0,0,3,1) is beyond the far plane (w - z = -2); edge to (0.5,0,0,1) (d = 1): t = 1/3 from
  // the inside vertex: (1/3, 0, 1, 1), window depth 1.
  const ClipConfig cfg;
  std::vector<WindowTriangle> out;
  ClipStats st;
  clip_triangle(cfg, tri(cv(0.5, 0, 0, 1), cv(0, 0, 3, 1), cv(0, 0.5, 0, 1)), out, st);
  ASSERT_EQ(out.size(), 2u);
  const Oracle o(cfg);
  const DWin i01 = o.window({1.0 / 3, 0, 1, 1, 0});
  bool found = false;
  for (const auto& t : out)
    for (const auto& v : t.v)
      found = found || near_win(v, i01, 1e-6);
  EXPECT_TRUE(found);
}

// A triangle inside every plane is accepted as it is, but its window depth is FP32 arithmetic
// (n + (f - n) * ((z/w + 1) / 2) or n + (f - n) * z/w) and can round an ulp past the depth range
// for a vertex on the near or far plane; the clamp holds it in [min(n, f), max(n, f)], as for
// clipped triangles. The test searches depth ranges for such a rounding (so that it can fail:
// it requires some) and checks that an accepted triangle with that vertex stays in range.
TEST(Clip, AcceptedTrianglesKeepTheDepthRange) {
  std::mt19937_64 rng(test::test_seed(0xDE97u));
  std::uniform_real_distribution<float> u(0.0f, 1.0f), uw(0.3f, 40.0f);
  int beyond = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    ClipConfig cfg;
    cfg.depth_near = double(u(rng));
    cfg.depth_far = double(u(rng));
    cfg.clip_depth = trial % 2 ? ClipDepth::ZeroToOne : ClipDepth::NegOneToOne;
    const float lo = float(std::min(cfg.depth_near, cfg.depth_far));
    const float hi = float(std::max(cfg.depth_near, cfg.depth_far));
    const float w = uw(rng);
    const float zn = trial % 4 < 2 ? 1.0f : (cfg.clip_depth == ClipDepth::ZeroToOne ? 0.0f : -1.0f);
    const ClipVertex on = cv(0.0, 0.0, double(zn * w), double(w));
    const float z = to_window(cfg, on, 0).z;
    if (z >= lo && z <= hi) continue;
    ++beyond;
    std::vector<WindowTriangle> out;
    ClipStats st;
    const ClipOutcome o = clip_triangle(
        cfg, tri(on, cv(0.5 * w, 0.0, 0.0, double(w)), cv(0.0, 0.5 * w, 0.0, double(w))), out, st);
    ASSERT_EQ(o, ClipOutcome::Accepted);
    ASSERT_EQ(out.size(), 1u);
    for (const WindowVertex& v : out[0].v) {
      ASSERT_GE(v.z, lo) << "depth range [" << cfg.depth_near << ", " << cfg.depth_far << "]";
      ASSERT_LE(v.z, hi) << "depth range [" << cfg.depth_near << ", " << cfg.depth_far << "]";
    }
  }
  std::cout << "[clip] window depths rounded beyond the depth range: " << beyond
            << " of 20000 vertices on the near or far plane\n";
  EXPECT_GT(beyond, 0);
}

TEST(Clip, RandomTrianglesAgainstTheFloat64Oracle) {
  const std::uint64_t seed = fxr::test::test_seed(20240917);
  std::printf("FXR_SEED=%llu\n", static_cast<unsigned long long>(seed));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(-3, 3), wd(-1.5, 3), at(-1, 1);
  ClipStats st;
  int compared = 0;
  double worst = 0;  // largest error / tolerance over all matched vertices (reported)
  for (int iter = 0; iter < 20000; ++iter) {
    ClipConfig cfg;
    cfg.guard_band_bits = iter % 3 == 0 ? 9 : 13;  // a band close to the viewport, and a wide one
    cfg.convention = iter % 2 ? ViewportConvention::GL : ViewportConvention::SeedMinus1;
    cfg.clip_depth = iter % 5 == 0 ? ClipDepth::ZeroToOne : ClipDepth::NegOneToOne;
    cfg.viewport = Rect{16, 8, 16 + 320, 8 + 240};
    ClipTriangle t;
    t.num_attributes = 1;
    for (auto& v : t.v)
      v = cv(pos(rng), pos(rng), pos(rng), wd(rng), float(at(rng)));
    std::vector<WindowTriangle> out;
    const ClipStats before = st;
    clip_triangle(cfg, t, out, st);
    // Never a vertex from w <= 0; always inside the band; depth inside the range.
    const float band = float(std::pow(2.0, cfg.guard_band_bits) - 1);
    for (const auto& wt : out) {
      for (const auto& v : wt.v) {
        ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z));
        ASSERT_TRUE(std::isfinite(v.inv_w) && v.inv_w > 0);
        ASSERT_LE(std::abs(v.x), band);
        ASSERT_LE(std::abs(v.y), band);
        ASSERT_GE(v.z, 0.0f);
        ASSERT_LE(v.z, 1.0f);
      }
    }
    // The oracle on the FP32 input values.
    const Oracle o(cfg);
    const std::vector<D4> poly = o.clip({d4(t.v[0]), d4(t.v[1]), d4(t.v[2])});
    const bool accepted = st.trivially_accepted > before.trivially_accepted;
    if (poly.empty()) {
      // Empty in double: the model may keep a sliver of FP32 rounding, never a real piece.
      for (const auto& wt : out)
        EXPECT_LT(std::abs(area2(wt.v[0], wt.v[1], wt.v[2])), 1e-3);
      continue;
    }
    ASSERT_FALSE(out.empty()) << "iteration " << iter;
    ASSERT_EQ(out.size(), accepted ? 1u : out.size());
    // Every model vertex is near an oracle vertex and vice versa, within twice the FP32 error
    // budget the oracle tracked (position e, attribute ea): x_w = (W/2) x/w turns an error e in
    // x and w into (W/2) (1 + |x_n|) e / w, plus the rounding of the divide and the transform.
    const double half = std::max(cfg.viewport.width(), cfg.viewport.height()) / 2.0;
    struct Want {
      DWin d;
      double txy, tz, ta;
    };
    std::vector<Want> want;
    for (const D4& v : poly) {
      const double iw = 1 / v.w, xn = std::max(std::abs(v.x), std::abs(v.y)) * iw;
      const DWin d = o.window(v);
      want.push_back(
          {d, 2 * (half * (1 + xn) * v.e * iw + 8 * kU * (std::abs(d.x) + std::abs(d.y) + half)),
           2 * (v.e * iw + 8 * kU), 2 * (v.ea + 8 * kU * (1 + std::abs(v.a)))});
    }
    // Error / tolerance of the worst component (<= 1 is a match).
    auto ratio = [](const WindowVertex& v, const Want& w) {
      return std::max({std::abs(v.x - w.d.x) / w.txy, std::abs(v.y - w.d.y) / w.txy,
                       std::abs(v.z - w.d.z) / w.tz, std::abs(v.attr[0] - w.d.a) / w.ta});
    };
    for (const auto& wt : out) {
      for (const auto& v : wt.v) {
        double best = 1e300;
        for (const Want& w : want)
          best = std::min(best, ratio(v, w));
        worst = std::max(worst, best);
        EXPECT_LE(best, 1.0) << "iteration " << iter << ": model vertex " << v.x << ", " << v.y;
      }
    }
    for (const Want& w : want) {
      double best = 1e300;
      for (const auto& wt : out)
        for (const auto& v : wt.v)
          best = std::min(best, ratio(v, w));
      worst = std::max(worst, best);
      EXPECT_LE(best, 1.0) << "iteration " << iter << ": oracle vertex " << w.d.x << ", " << w.d.y;
    }
    ++compared;
  }
  std::printf("compared %d clipped polygons; worst error / tolerance of a match %.3g\n", compared,
              worst);
  EXPECT_GT(compared, 2000);
  EXPECT_EQ(st.triangles_in, 20000u);
  EXPECT_EQ(st.triangles_in,
            st.trivially_accepted + st.clipped + st.culled + st.rejected_nonfinite);
  EXPECT_GT(st.clipped, 1000u);
  EXPECT_GT(st.culled, 1000u);
  EXPECT_GT(st.trivially_accepted, 100u);
}

TEST(Clip, VerticesBehindTheEyeNeverReachTheDivide) {
  // One vertex at w < 0 (z + w > 0, z < w: inside near and far), one at w = 0 exactly.
  const ClipConfig cfg;
  for (const ClipTriangle& t : {tri(cv(0, 0, 0.5, -0.5), cv(1, 0, 0, 1), cv(0, 1, 0, 1)),
                                tri(cv(0.2, 0.1, 0, 0), cv(1, 0, 0, 1), cv(0, 1, 0, 1)),
                                tri(cv(-1, -1, 0, -1), cv(1, -1, 0, -1), cv(0, 1, 0, 1e-30))}) {
    std::vector<WindowTriangle> out;
    ClipStats st;
    clip_triangle(cfg, t, out, st);
    for (const auto& wt : out)
      for (const auto& v : wt.v) {
        EXPECT_TRUE(std::isfinite(v.inv_w));
        EXPECT_GT(v.inv_w, 0);
        EXPECT_LE(v.inv_w, std::ldexp(1.0f, 20) * (1 + 1e-6f));  // w >= 2^-20
      }
    EXPECT_EQ(st.triangles_in, st.clipped + st.culled);
  }
}

TEST(Clip, NonFiniteRejectedAndCounted) {
  const ClipConfig cfg;
  const float bad[3] = {std::numeric_limits<float>::quiet_NaN(),
                        std::numeric_limits<float>::infinity(),
                        -std::numeric_limits<float>::infinity()};
  ClipStats st;
  std::vector<WindowTriangle> out;
  int n = 0;
  for (float b : bad) {
    for (int vtx = 0; vtx < 3; ++vtx) {
      for (int c = 0; c < 4; ++c) {
        ClipTriangle t = tri(cv(0, 0, 0, 1), cv(0.5, 0, 0, 1), cv(0, 0.5, 0, 1));
        t.v[vtx].pos[c] = b;
        clip_triangle(cfg, t, out, st);
        ++n;
      }
    }
  }
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(st.rejected_nonfinite, std::uint64_t(n));
  EXPECT_EQ(st.triangles_in, std::uint64_t(n));
  EXPECT_EQ(st.triangles_out, 0u);
}

// Is window point (px, py) inside (or on) triangle t?
bool covers(const WindowTriangle& t, double px, double py) {
  double s[3];
  for (int i = 0; i < 3; ++i) {
    const auto& a = t.v[i];
    const auto& b = t.v[(i + 1) % 3];
    s[i] = (double(b.x) - a.x) * (py - a.y) - (double(b.y) - a.y) * (px - a.x);
  }
  return (s[0] >= 0 && s[1] >= 0 && s[2] >= 0) || (s[0] <= 0 && s[1] <= 0 && s[2] <= 0);
}

TEST(Clip, GuardBandBoundsAHugeTriangle) {
  for (int g : {4, 10, 13, 20}) {
    for (auto conv : {ViewportConvention::GL, ViewportConvention::SeedMinus1}) {
      ClipConfig cfg;
      cfg.guard_band_bits = g;
      cfg.convention = conv;
      cfg.viewport = g == 4 ? Rect{2, 3, 14, 13} : Rect{0, 0, 640, 480};
      std::vector<WindowTriangle> out;
      ClipStats st;
      clip_triangle(cfg, tri(cv(-1e6, -1e6, 0, 1), cv(1e6, -1e6, 0, 1), cv(0, 1e6, 0, 1)), out, st);
      EXPECT_EQ(st.clipped, 1u);
      ASSERT_FALSE(out.empty());
      const float band = float(std::ldexp(1.0, g) - 1);
      for (const auto& t : out) {
        for (const auto& v : t.v) {
          EXPECT_LE(std::abs(v.x), band) << g;
          EXPECT_LE(std::abs(v.y), band) << g;
        }
      }
      // The clipped pieces still cover the whole viewport.
      const Rect& r = cfg.viewport;
      for (double px : {r.x0 + 0.0, r.x0 + 0.5, (r.x0 + r.x1) / 2.0, r.x1 - 0.5, r.x1 + 0.0}) {
        for (double py : {r.y0 + 0.0, (r.y0 + r.y1) / 2.0, r.y1 + 0.0}) {
          bool any = false;
          for (const auto& t : out)
            any = any || covers(t, px, py);
          EXPECT_TRUE(any) << g << " " << px << "," << py;
        }
      }
    }
  }
}

TEST(Clip, InsideTheGuardBandButOutsideTheViewportIsNotClipped) {
  // Window x from -160 to 960 and y up to 720 on a 640x480 viewport: far outside the viewport,
  // well inside the 2^13 band. Passed unchanged (bit-identical to to_window of the inputs).
  const ClipConfig cfg;
  const ClipTriangle t = tri(cv(-1.5, -0.5, 0.1, 1), cv(2, -0.5, 0.2, 1), cv(0, 2, 0.3, 1));
  std::vector<WindowTriangle> out;
  ClipStats st;
  clip_triangle(cfg, t, out, st);
  EXPECT_EQ(st.trivially_accepted, 1u);
  EXPECT_EQ(st.clipped, 0u);
  ASSERT_EQ(out.size(), 1u);
  for (int i = 0; i < 3; ++i) {
    const WindowVertex want = to_window(cfg, t.v[i], 0);
    EXPECT_EQ(out[0].v[i].x, want.x);
    EXPECT_EQ(out[0].v[i].y, want.y);
    EXPECT_EQ(out[0].v[i].z, want.z);
  }
  EXPECT_EQ(out[0].v[0].x, -160.0f);  // (-1.5 + 1) * 320
  EXPECT_EQ(out[0].v[1].x, 960.0f);
  EXPECT_EQ(out[0].v[2].y, 720.0f);  // (2 + 1) * 240
}

TEST(Clip, WhollyOutsideIsCulled) {
  const ClipConfig cfg;
  struct Case {
    ClipTriangle t;
    const char* what;
  };
  const Case cases[] = {
      {tri(cv(1.5, 0, 0, 1), cv(3, 0, 0, 1), cv(2, 1, 0, 1)), "right of the viewport"},
      {tri(cv(0, -1.5, 0, 1), cv(1, -2, 0, 1), cv(0, -3, 0, 1)), "below the viewport"},
      {tri(cv(0, 0, -2, 1), cv(1, 0, -2, 1), cv(0, 1, -3, 1)), "in front of the near plane"},
      {tri(cv(0, 0, 2, 1), cv(1, 0, 2, 1), cv(0, 1, 3, 1)), "beyond the far plane"},
      {tri(cv(0, 0, 0, -1), cv(1, 0, 0, -1), cv(0, 1, 0, -2)), "behind the eye"},
  };
  for (const Case& c : cases) {
    std::vector<WindowTriangle> out;
    ClipStats st;
    clip_triangle(cfg, c.t, out, st);
    EXPECT_EQ(st.culled, 1u) << c.what;
    EXPECT_TRUE(out.empty()) << c.what;
  }
}

TEST(Clip, SharedEdgeGivesTheSamePoints) {
  // Triangles (a, b, c) and (b, a, d) share edge a-b, which crosses the near plane. Each
  // clipped copy of that edge must end at bit-identical window points.
  const ClipConfig cfg;
  const ClipVertex a = cv(0.3, 0.2, -3, 1), b = cv(-0.4, 0.1, 0.5, 2.5);
  const ClipVertex c = cv(0.9, -0.7, 0.2, 2), d = cv(-0.8, 0.9, 0.1, 1.7);
  std::vector<WindowTriangle> o1, o2;
  ClipStats st;
  clip_triangle(cfg, tri(a, b, c), o1, st);
  clip_triangle(cfg, tri(b, a, d), o2, st);
  ASSERT_FALSE(o1.empty());
  ASSERT_FALSE(o2.empty());
  // The intersection point lies on the near plane: window depth exactly 0 in both.
  auto on_near = [](const std::vector<WindowTriangle>& o) {
    std::vector<std::pair<float, float>> p;
    for (const auto& t : o)
      for (const auto& v : t.v)
        if (v.z == 0.0f) p.emplace_back(v.x, v.y);
    return p;
  };
  const auto p1 = on_near(o1), p2 = on_near(o2);
  ASSERT_FALSE(p1.empty());
  ASSERT_FALSE(p2.empty());
  int shared = 0;
  for (const auto& x : p1)
    for (const auto& y : p2)
      shared += x == y;
  EXPECT_GT(shared, 0);
}

TEST(Clip, OrientationIsPreserved) {
  const std::uint64_t seed = fxr::test::test_seed(7);
  std::printf("FXR_SEED=%llu\n", static_cast<unsigned long long>(seed));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(-4, 4), wd(0.5, 3);
  ClipConfig cfg;
  cfg.guard_band_bits = 9;
  for (int iter = 0; iter < 2000; ++iter) {
    ClipTriangle t;
    for (auto& v : t.v)
      v = cv(pos(rng), pos(rng), pos(rng) * 0.3, wd(rng));
    const double a_in =
        area2(to_window(cfg, t.v[0], 0), to_window(cfg, t.v[1], 0), to_window(cfg, t.v[2], 0));
    if (std::abs(a_in) < 1) continue;
    std::vector<WindowTriangle> out;
    ClipStats st;
    clip_triangle(cfg, t, out, st);
    for (const auto& wt : out) {
      const double a = area2(wt.v[0], wt.v[1], wt.v[2]);
      if (std::abs(a) > 1e-2) {
        EXPECT_EQ(a > 0, a_in > 0) << iter;
      }
    }
  }
}

TEST(Clip, FanAndAttributesThroughManyPlanes) {
  // Crosses near, far and the guard band on all four sides: at most 3 + 7 polygon vertices.
  ClipConfig cfg;
  cfg.guard_band_bits = 9;
  cfg.viewport = Rect{0, 0, 256, 256};
  const ClipTriangle t = tri(cv(-30, -30, -5, 1, 1), cv(30, -30, 5, 1, 2), cv(0, 40, 0, 1, 3), 1);
  std::vector<WindowTriangle> out;
  ClipStats st;
  clip_triangle(cfg, t, out, st);
  EXPECT_EQ(st.clipped, 1u);
  ASSERT_GE(out.size(), 1u);
  EXPECT_LE(out.size(), 8u);
  for (const auto& wt : out) {
    EXPECT_EQ(wt.num_attributes, 1);
    for (const auto& v : wt.v) {
      EXPECT_GE(v.attr[0], 1.0f - 1e-6f);
      EXPECT_LE(v.attr[0], 3.0f + 1e-6f);
    }
    EXPECT_EQ(wt.v[0].x, out[0].v[0].x);  // fanned from the first vertex
  }
}

TEST(Clip, IdAndFlatColourTravel) {
  const ClipConfig cfg;
  ClipTriangle t = tri(cv(0, 0, -2, 1), cv(1, 0, 0, 2), cv(0, 1, 0.5, 1.5));
  t.id = 42;
  t.flat_rgba = {1, 2, 3, 4};
  std::vector<WindowTriangle> out;
  ClipStats st;
  clip_triangle(cfg, t, out, st);
  ASSERT_EQ(out.size(), 2u);
  for (const auto& wt : out) {
    EXPECT_EQ(wt.id, 42u);
    EXPECT_EQ(wt.flat_rgba, t.flat_rgba);
  }
}

TEST(ToWindow, Conventions) {
  ClipConfig cfg;
  cfg.viewport = Rect{10, 20, 10 + 200, 20 + 100};
  cfg.depth_near = 0.2;
  cfg.depth_far = 0.6;
  // gl: x_w = (x_n + 1) * 100 + 10, y_w = (y_n + 1) * 50 + 20, z_w = 0.2 + 0.4 (z_n + 1) / 2.
  const ClipVertex v = cv(-1, 0.5, 0, 2);  // x_n = -0.5, y_n = 0.25, z_n = 0
  WindowVertex w = to_window(cfg, v, 0);
  EXPECT_EQ(w.x, 60.0f);
  EXPECT_EQ(w.y, 82.5f);
  EXPECT_NEAR(w.z, 0.4f, 1e-7);
  EXPECT_EQ(w.inv_w, 0.5f);
  // The seed: x_w = x_n * 100 + 99.5 + 10, y_w = y_n * 50 + 49.5 + 20.
  cfg.convention = ViewportConvention::SeedMinus1;
  w = to_window(cfg, v, 0);
  EXPECT_EQ(w.x, 59.5f);
  EXPECT_EQ(w.y, 82.0f);
  // Vulkan depth: z_w = 0.2 + 0.4 z_n.
  cfg.clip_depth = ClipDepth::ZeroToOne;
  w = to_window(cfg, cv(0, 0, 1, 2), 0);
  EXPECT_NEAR(w.z, 0.4f, 1e-7);
  // Reversed depth range: z_n = -1 (GL) maps to n = 1.
  cfg.clip_depth = ClipDepth::NegOneToOne;
  cfg.depth_near = 1.0;
  cfg.depth_far = 0.0;
  EXPECT_EQ(to_window(cfg, cv(0, 0, -1, 1), 0).z, 1.0f);
  EXPECT_EQ(to_window(cfg, cv(0, 0, 1, 1), 0).z, 0.0f);
  // Pixel centres: x_n = -1 + 1/W maps to x0 + 0.5 (gl).
  cfg.convention = ViewportConvention::GL;
  EXPECT_EQ(to_window(cfg, cv(-1 + 1.0 / 200, 0, 0, 1), 0).x, 10.5f);
}

TEST(ClipStats, Accumulate) {
  ClipStats a{1, 2, 3, 4, 5, 6}, b{10, 20, 30, 40, 50, 60};
  a += b;
  EXPECT_EQ(a.triangles_in, 11u);
  EXPECT_EQ(a.trivially_accepted, 22u);
  EXPECT_EQ(a.clipped, 33u);
  EXPECT_EQ(a.culled, 44u);
  EXPECT_EQ(a.rejected_nonfinite, 55u);
  EXPECT_EQ(a.triangles_out, 66u);
}

}  // namespace
}  // namespace fxr
