// The depth-precision study (fxr/study/zfight.hpp, docs/depth-precision.md): scenes, sweeps,
// measurement and the analytic comparison. Host code driving the bit-accurate model.
#include "fxr/study/zfight.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "fxr/clip/clip.hpp"
#include "fxr/pipeline/pipeline.hpp"

namespace fxr::study {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kSlope = 0.05;  // tan of the half field of view (both axes)
constexpr std::array<std::uint8_t, 4> kNear{255, 0, 0, 255}, kFar{0, 255, 0, 255};

RasterCoreConfig core_config(const PrecisionConfig& p, bool reversed, int size) {
  RasterCoreConfig c;
  c.width = c.height = size;
  c.viewport = Rect{0, 0, size, size};
  c.precision = p;
  c.depth_func = reversed ? DepthFunc::Greater : DepthFunc::Less;
  c.clear_depth = reversed ? 0.0 : 1.0;
  return c;
}

RasterCoreConfig core_config(const DepthSetup& s, int size) {
  return core_config(pair_precision(s), s.reversed, size);
}

ClipConfig clip_config(const PrecisionConfig& p, int size) {
  ClipConfig c;
  c.viewport = Rect{0, 0, size, size};
  c.clip_depth = ClipDepth::ZeroToOne;
  c.guard_band_bits = p.guard_band_bits;
  return c;
}

ClipConfig clip_config(const DepthSetup& s, int size) {
  return clip_config(pair_precision(s), size);
}

// Clip-space vertex (FP32, correctly rounded from double; or the double itself for the FP64
// front end, precision.vertex_arithmetic) of the eye-space point (X, Y) at distance dist in
// front of the eye: Vulkan-style projection with depth [0, 1] (reversed: near at 1, far at 0).
template <class Real>
ClipVertexT<Real> clip_vertex(bool reversed, double n, double f, double X, double Y, double dist) {
  ClipVertexT<Real> v;
  const double zc = reversed ? n * (f - dist) / (f - n) : f * (dist - n) / (f - n);
  v.pos = {Real(X / kSlope), Real(Y / kSlope), Real(zc), Real(dist)};
  return v;
}

// A plane at distance zq on the view axis, facing the eye or tilted 45 degrees about x
// (distance zq + Y), as a quad of two triangles; `extent` is the half size relative to the
// screen edge at that distance; `alt` picks the other diagonal (another tessellation).
template <class Real>
void plane_quad(bool reversed, double n, double f, double zq, bool tilted, double extent, bool alt,
                std::uint32_t id, const std::array<std::uint8_t, 4>& rgba,
                std::vector<ClipTriangleT<Real>>& out) {
  std::array<ClipVertexT<Real>, 4> c;
  const double a = extent * kSlope * zq;
  const double xs[4] = {-1, 1, 1, -1}, ys[4] = {-1, -1, 1, 1};
  for (int i = 0; i < 4; ++i) {
    const double Y = ys[i] * a;
    const double dist = tilted ? zq + Y : zq;
    c[i] = clip_vertex<Real>(reversed, n, f, xs[i] * extent * kSlope * dist, Y, dist);
  }
  const int t[2][3] = {{0, 1, 2}, {0, 2, 3}}, ta[2][3] = {{0, 1, 3}, {1, 2, 3}};
  for (int k = 0; k < 2; ++k) {
    ClipTriangleT<Real> tri;
    for (int j = 0; j < 3; ++j)
      tri.v[j] = c[alt ? ta[k][j] : t[k][j]];
    tri.id = id + k;
    tri.flat_rgba = rgba;
    out.push_back(tri);
  }
}

template <class Real>
void draw_all(RasterCore& core, const ClipConfig& cc, const std::vector<ClipTriangleT<Real>>& tris,
              std::vector<SetupTriangle>* setups) {
  std::vector<WindowTriangleT<Real>> win;
  ClipStats cs;
  for (const ClipTriangleT<Real>& t : tris) {
    win.clear();
    clip_triangle(cc, t, win, cs);
    for (const WindowTriangleT<Real>& w : win) {
      if (setups) {
        SetupStats ss;
        if (auto st = setup_triangle(core.setup_config(), w, ss)) {
          apply_depth_bias(core.depth_bias(), st->depth);
          setups->push_back(*st);
        }
      }
      core.draw(w);
    }
  }
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const std::size_t i = std::size_t(pos);
  const double fr = pos - double(i);
  return i + 1 < v.size() ? v[i] * (1 - fr) + v[i + 1] * fr : v[i];
}

// Fraction of the decal's pixels where the surface below it shows (the decal is coplanar with
// the surface, another tessellation, drawn second with the bias towards the eye).
double decal_fight(const DepthSetup& s, int size, double n, double f, double z, bool tilted,
                   double constant, double slope) {
  const RasterCoreConfig base = core_config(s, size);
  const ClipConfig cc = clip_config(s, size);
  std::vector<ClipTriangle> surf, decal;
  plane_quad(s.reversed, n, f, z, tilted, 2.0, false, 0, kFar, surf);
  plane_quad(s.reversed, n, f, z, tilted, 0.8, true, 2, kNear, decal);
  RasterCore a(base);
  draw_all(a, cc, surf, nullptr);
  RasterCoreConfig bc = base;
  const double sign = s.reversed ? 1.0 : -1.0;  // towards the eye
  bc.depth_bias = depth_bias_factors(sign * constant, sign * slope, 0.0);
  RasterCore b(bc);
  b.framebuffer() = a.framebuffer();
  std::vector<std::uint32_t> cov_before = b.framebuffer().coverage;
  draw_all(b, cc, decal, nullptr);
  const Framebuffer& fb = b.framebuffer();
  std::size_t covered = 0, lost = 0;
  for (std::size_t i = 0; i < fb.color.size(); ++i) {
    if (fb.coverage[i] == cov_before[i]) continue;  // not under the decal
    ++covered;
    lost += fb.color[i] != kNear;
  }
  return covered ? double(lost) / double(covered) : 0.0;
}

}  // namespace

ZfightConfig zfight_config(bool quick) {
  ZfightConfig c;
  c.quick = quick;
  c.setups = {
      {"d16", DepthFormat::D16, false, 32, 13},
      {"d24", DepthFormat::D24, false, 32, 13},
      {"d32f", DepthFormat::D32F, false, 32, 13},
      {"d32f_rev", DepthFormat::D32F, true, 32, 13},
      {"d24_rev", DepthFormat::D24, true, 32, 13},
      // Reversed D32F with the widest vertex depth (u0.48) the depth budget allows at the default
      // guard band.
      {"d32f_rev_zf48", DepthFormat::D32F, true, 48, 13},
  };
  if (quick) {
    c.size = 32;
    c.ratios = {10, 1e3, 1e5};
    c.z_count = 3;
    c.d_per_decade = 4;
    c.d_rel_min = 1e-8;
  } else {
    c.ratios = {10, 1e2, 1e3, 1e4, 1e5, 1e6};
  }
  return c;
}

double window_depth(const DepthSetup& s, double n, double f, double z) {
  return s.reversed ? n * (f - z) / ((f - n) * z) : f * (z - n) / ((f - n) * z);
}

double analytic_resolution(const DepthSetup& s, double n, double f, double z, bool model_limited) {
  const double dwdz = f * n / ((f - n) * z * z);  // |d w / d z|, the same for both directions
  double step;
  if (s.format == DepthFormat::D32F) {
    const double w = window_depth(s, n, f, z);
    int e = 0;
    std::frexp(w, &e);                                   // w = m 2^e, m in [0.5, 1)
    step = std::ldexp(1.0, std::max(e - 1, -126) - 23);  // ulp of binary32 at w
  } else {
    step = 1.0 / (std::ldexp(1.0, s.format == DepthFormat::D16 ? 16 : 24) - 1);
  }
  if (model_limited) step = std::max(step, std::ldexp(1.0, -s.vertex_frac_bits));
  return step / dwdz;
}

PrecisionConfig pair_precision(const DepthSetup& s) {
  PrecisionConfig p;
  p.depth_format = s.format;
  p.depth_vertex_frac_bits = s.vertex_frac_bits;
  p.guard_band_bits = s.guard_band_bits;
  p.max_viewport_bits = std::min(12, s.guard_band_bits);
  return p;
}

PairRender render_pair(const DepthSetup& s, int size, double n, double f, double z, double d,
                       bool tilted) {
  return render_pair(pair_precision(s), s.reversed, size, n, f, z, d, tilted);
}

namespace {

// The pair in both orders through the front end of arithmetic Real into cores a and b.
template <class Real>
void draw_pair(RasterCore& a, RasterCore& b, const ClipConfig& cc, bool reversed, double n,
               double f, double z, double d, bool tilted, std::vector<SetupTriangle>& tris) {
  std::vector<ClipTriangleT<Real>> near_t, far_t;
  plane_quad(reversed, n, f, z, tilted, 2.0, false, 0, kNear, near_t);
  plane_quad(reversed, n, f, z + d, tilted, 2.0, false, 2, kFar, far_t);
  draw_all(a, cc, near_t, &tris);
  draw_all(a, cc, far_t, &tris);
  draw_all(b, cc, far_t, nullptr);
  draw_all(b, cc, near_t, nullptr);
}

}  // namespace

PairRender render_pair(const PrecisionConfig& p, bool reversed, int size, double n, double f,
                       double z, double d, bool tilted, PairImage* image) {
  const RasterCoreConfig rc = core_config(p, reversed, size);
  const ClipConfig cc = clip_config(p, size);
  PairRender out;
  RasterCore a(rc), b(rc);
  if (p.vertex_arithmetic == VertexArithmetic::FP64)
    draw_pair<double>(a, b, cc, reversed, n, f, z, d, tilted, out.tris);
  else
    draw_pair<float>(a, b, cc, reversed, n, f, z, d, tilted, out.tris);
  const Framebuffer &fa = a.framebuffer(), &fb = b.framebuffer();
  out.fight.assign(std::size_t(size) * size, 0);
  std::size_t count = 0;
  for (std::size_t i = 0; i < out.fight.size(); ++i) {
    // Fighting: the near plane does not show in one of the orders (the far plane wins or ties,
    // or neither passes against the clear value: both stored as the clear value).
    out.fight[i] = (fa.color[i] != kNear || fb.color[i] != kNear) ? 1 : 0;
    count += out.fight[i];
  }
  out.fraction = double(count) / double(out.fight.size());
  if (image) {
    image->fb = fa;
    image->stats = a.stats();
  }
  return out;
}

ZfightResult run_zfight(const ZfightConfig& cfg) {
  const auto t_all = Clock::now();
  ZfightResult r;
  r.cfg = cfg;
  for (int k = 0;; ++k) {
    const double v = cfg.d_rel_min * std::pow(10.0, double(k) / cfg.d_per_decade);
    if (v > cfg.d_rel_max * (1 + 1e-9)) break;
    r.d_rel.push_back(v);
  }
  const double n = cfg.near;
  for (const DepthSetup& s : cfg.setups) {
    for (double ratio : cfg.ratios) {
      const double f = n * ratio;
      for (int iz = 0; iz < cfg.z_count; ++iz) {
        const double z = n * std::pow(ratio, (iz + 0.5) / cfg.z_count);
        for (bool tilted : {false, true}) {
          ZfightRow row;
          row.setup = s.name;
          row.pair = tilted ? "tilted" : "facing";
          row.ratio = ratio;
          row.n = n;
          row.f = f;
          row.z = z;
          row.analytic = analytic_resolution(s, n, f, z, true);
          row.analytic_format = analytic_resolution(s, n, f, z, false);
          const auto t0 = Clock::now();
          // The visible part of a tilted plane spans distances within +-5.3 % of its centre.
          const double reach = tilted ? 1.06 : 1.0;
          int last_fight = -1, last_valid = -1;
          for (std::size_t k = 0; k < r.d_rel.size(); ++k) {
            const double d = r.d_rel[k] * z;
            if ((z + d) * reach > f || (tilted && z * 0.94 < n)) {
              row.fight.push_back(-1);
              continue;
            }
            const PairRender pr = render_pair(s, cfg.size, n, f, z, d, tilted);
            ++row.renders;
            row.fight.push_back(pr.fraction);
            last_valid = int(k);
            if (pr.fraction > 0) last_fight = int(k);
          }
          row.host_s = std::chrono::duration<double>(Clock::now() - t0).count();
          if (last_valid >= 0 && last_fight < last_valid) row.d_min = r.d_rel[last_fight + 1] * z;
          r.rows.push_back(std::move(row));
        }
      }
    }
  }
  if (cfg.bias_sweep) {
    for (const DepthSetup& s : cfg.setups) {
      for (double ratio : cfg.ratios) {
        const double f = n * ratio;
        const double z = n * std::sqrt(ratio);  // the geometric middle of [n, f]
        for (bool tilted : {false, true}) {
          const auto t0 = Clock::now();
          BiasRow b;
          b.setup = s.name;
          b.pair = tilted ? "tilted" : "facing";
          b.ratio = ratio;
          b.z = z;
          b.fight_unbiased = decal_fight(s, cfg.size, n, f, z, tilted, 0, 0);
          // Constant factors 0, 2^-2 .. 2^16 (slope 0); tilted: slope factors 0, 2^-6 .. 2^8
          // (constant 0).
          for (int e = -3; e <= 16; ++e) {
            const double c = e < -2 ? 0.0 : std::ldexp(1.0, e);
            if ((c == 0 ? b.fight_unbiased : decal_fight(s, cfg.size, n, f, z, tilted, c, 0)) ==
                0) {
              b.constant = c;
              break;
            }
          }
          if (tilted) {
            for (int e = -7; e <= 8; ++e) {
              const double sl = e < -6 ? 0.0 : std::ldexp(1.0, e);
              if ((sl == 0 ? b.fight_unbiased
                           : decal_fight(s, cfg.size, n, f, z, tilted, 0.0, sl)) == 0) {
                b.slope = sl;
                break;
              }
            }
          }
          if (b.constant > 0) {
            // r of the exact convention at z, as an eye-space distance: c r / |dw/dz|.
            const double dwdz = f * n / ((f - n) * z * z);
            double rr;
            if (s.format == DepthFormat::D32F) {
              int e = 0;
              std::frexp(window_depth(s, n, f, z), &e);
              rr = std::ldexp(1.0, std::max(e - 1, -126) - 23);
            } else {
              rr = std::ldexp(1.0, -(s.format == DepthFormat::D16 ? 16 : 24));
            }
            b.eye_distance = b.constant * rr / dwdz;
          }
          b.host_s = std::chrono::duration<double>(Clock::now() - t0).count();
          r.bias.push_back(b);
        }
      }
    }
  }
  r.total_s = std::chrono::duration<double>(Clock::now() - t_all).count();
  return r;
}

Agreement agreement(const ZfightResult& r, const std::string& pair, const std::string& setup) {
  Agreement a;
  std::vector<double> q;
  for (const ZfightRow& row : r.rows) {
    if (row.pair != pair || (!setup.empty() && row.setup != setup)) continue;
    ++a.rows;
    if (row.d_min < 0) {
      ++a.unresolved;
      continue;
    }
    q.push_back(row.d_min / row.analytic);
  }
  if (!q.empty()) {
    a.median = percentile(q, 0.5);
    a.p10 = percentile(q, 0.1);
    a.p90 = percentile(q, 0.9);
    a.min = *std::min_element(q.begin(), q.end());
    a.max = *std::max_element(q.begin(), q.end());
  }
  return a;
}

}  // namespace fxr::study
