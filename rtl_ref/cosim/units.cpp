// The C++ blocks the RTL units are checked against, and the random transactions (units.hpp).
#include "units.hpp"

#include <algorithm>
#include <sstream>

namespace fxr::rtl {

namespace {

std::string i128_str(fxp::i128 v) {
  if (v == 0) return "0";
  const bool neg = v < 0;
  fxp::u128 m = neg ? fxp::u128(0) - fxp::u128(v) : fxp::u128(v);
  std::string s;
  while (m) {
    s.push_back(char('0' + int(m % 10)));
    m /= 10;
  }
  if (neg) s.push_back('-');
  return {s.rbegin(), s.rend()};
}

// A random window coordinate: on a pixel centre (ties), on the snap grid, or anywhere.
float coord(std::mt19937_64& rng, int lo, int hi, int S) {
  std::uniform_int_distribution<int> pix(lo, hi), kind(0, 2);
  const int p = pix(rng);
  switch (kind(rng)) {
    case 0:
      return float(p) + 0.5f;
    case 1: {
      std::uniform_int_distribution<int> f(0, (1 << S) - 1);
      return float(p) + float(f(rng)) / float(1 << S);
    }
    default: {
      std::uniform_real_distribution<float> f(0.0f, 1.0f);
      return float(p) + f(rng);
    }
  }
}

// A random triangle that survives setup (ccw or cw, any size up to the guard band).
SetupTriangle random_triangle(std::mt19937_64& rng, const SetupConfig& sc) {
  const int S = sc.precision.subpixel_bits, V = 1 << sc.precision.max_viewport_bits;
  const int G = (1 << sc.precision.guard_band_bits) - 1;
  std::uniform_int_distribution<int> kind(0, 9), centre(0, V - 1);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  SetupStats stats;
  for (;;) {
    WindowTriangle t;
    const int k = kind(rng);
    const int cx = centre(rng), cy = centre(rng);
    // Extent: a few pixels, tens, hundreds, or the whole guard band.
    const int ext = k < 4 ? 4 : k < 7 ? 40 : k < 9 ? 600 : G;
    for (auto& v : t.v) {
      v.x = coord(rng, std::max(-G, cx - ext), std::min(G - 1, cx + ext), S);
      v.y = coord(rng, std::max(-G, cy - ext), std::min(G - 1, cy + ext), S);
      v.z = unit(rng);
    }
    if (kind(rng) == 0) {  // a sliver: the third vertex near the line of the first two
      const float s = unit(rng);
      t.v[2].x = t.v[0].x + s * (t.v[1].x - t.v[0].x) + 0.25f;
      t.v[2].y = t.v[0].y + s * (t.v[1].y - t.v[0].y);
    }
    if (kind(rng) == 0) {  // depth at the ends of the range
      for (auto& v : t.v)
        v.z = kind(rng) < 5 ? 0.0f : 1.0f;
    }
    if (auto st = setup_triangle(sc, t, stats)) return *st;
  }
}

SetupConfig setup_config(const PrecisionConfig& p) {
  const int V = 1 << p.max_viewport_bits;
  return make_setup_config(p, derive_budgets(p), Rect{0, 0, V, V});
}

// A pixel in or around the bounding box (up to 8 pixels outside), inside the viewport.
std::pair<int, int> pixel_near(std::mt19937_64& rng, const Rect& bb, int V) {
  std::uniform_int_distribution<int> px(bb.x0 - 8, bb.x1 + 7), py(bb.y0 - 8, bb.y1 + 7);
  return {std::clamp(px(rng), 0, V - 1), std::clamp(py(rng), 0, V - 1)};
}

}  // namespace

std::string str(const CoverageIn& v) {
  std::ostringstream o;
  for (int i = 0; i < 3; ++i)
    o << "a" << i << "=" << v.edge[i].a << " b" << i << "=" << v.edge[i].b << " c" << i << "="
      << v.edge[i].c << " bias" << i << "=" << v.edge[i].bias << " ";
  o << "qx=" << v.qx << " qy=" << v.qy;
  return o.str();
}
std::string str(const CoverageOut& v) {
  return "mask=" + std::to_string(int(v.mask));
}

std::string str(const TileIn& v) {
  std::ostringstream o;
  for (int i = 0; i < 3; ++i)
    o << "a" << i << "=" << v.edge[i].a << " b" << i << "=" << v.edge[i].b << " c" << i << "="
      << v.edge[i].c << " bias" << i << "=" << v.edge[i].bias << " ";
  o << "tx=" << v.tx << " ty=" << v.ty << " log2_size=" << v.log2_size;
  return o.str();
}
std::string str(const TileOut& v) {
  static const char* const kNames[] = {"reject", "partial", "accept"};
  return "class=" + std::to_string(int(v.cls)) +
         (v.cls < 3 ? std::string(" (") + kNames[v.cls] + ")" : std::string());
}

std::string str(const DepthIn& v) {
  std::ostringstream o;
  o << "z0=" << i128_str(v.plane.z0) << " dzdx=" << i128_str(v.plane.dzdx)
    << " dzdy=" << i128_str(v.plane.dzdy) << " x_ref=" << v.plane.x_ref
    << " y_ref=" << v.plane.y_ref << " zmin=" << i128_str(v.plane.zmin)
    << " zmax=" << i128_str(v.plane.zmax) << " px=" << v.px << " py=" << v.py
    << " stored=" << v.stored << " func=" << name(v.func) << " write=" << v.write;
  return o.str();
}
std::string str(const DepthOut& v) {
  return "z=" + std::to_string(v.z) + " pass=" + std::to_string(v.pass) +
         " new_stored=" + std::to_string(v.value);
}
std::string str(const RecipIn& v) {
  return "m=" + std::to_string(v.m);
}
std::string str(const RecipOut& v) {
  return "r=" + std::to_string(v.r);
}

PrecisionConfig coverage_precision(int subpixel_bits) {
  PrecisionConfig p;
  p.subpixel_bits = subpixel_bits;
  return p;
}

PrecisionConfig depth_precision(int subpixel_bits, int depth_bits, bool rne) {
  PrecisionConfig p;
  p.subpixel_bits = subpixel_bits;
  p.depth_format = depth_bits == 16   ? DepthFormat::D16
                   : depth_bits == 32 ? DepthFormat::D32F
                                      : DepthFormat::D24;
  p.depth_rounding = rne ? fxp::Quant::RndConv : fxp::Quant::Trn;
  return p;
}

std::vector<CoverageIn> random_coverage(std::mt19937_64& rng, std::size_t n,
                                        const PrecisionConfig& p) {
  const SetupConfig sc = setup_config(p);
  const int V = 1 << p.max_viewport_bits;
  std::vector<CoverageIn> out;
  out.reserve(n);
  bool corners = true;
  while (out.size() < n) {
    const SetupTriangle t = random_triangle(rng, sc);
    std::uniform_int_distribution<int> edge(0, 2), frac(0, 1024), side(0, 1);
    for (int q = 0; q < 16 && out.size() < n; ++q) {
      auto [x, y] = pixel_near(rng, t.bbox, V);
      if (side(rng)) {  // a quad on an edge: a point of the edge, in pixels (floor)
        const int i = edge(rng), j = (i + 1) % 3, f = frac(rng);
        const std::int64_t xi = t.x[i] + (t.x[j] - t.x[i]) * f / 1024;
        const std::int64_t yi = t.y[i] + (t.y[j] - t.y[i]) * f / 1024;
        x = int(std::clamp<std::int64_t>(xi >> (p.subpixel_bits + 1), 0, V - 1));
        y = int(std::clamp<std::int64_t>(yi >> (p.subpixel_bits + 1), 0, V - 1));
      }
      CoverageIn in;
      in.edge = t.edge;
      in.qx = std::min(x & ~1, V - 2);
      in.qy = std::min(y & ~1, V - 2);
      out.push_back(in);
    }
    if (corners) {  // the quads at the viewport's first and last corner
      for (const int q : {0, V - 2}) {
        CoverageIn in;
        in.edge = t.edge;
        in.qx = in.qy = q;
        out.push_back(in);
      }
      corners = false;
    }
  }
  out.resize(n);
  return out;
}

std::vector<TileIn> random_tile(std::mt19937_64& rng, std::size_t n, const PrecisionConfig& p) {
  const SetupConfig sc = setup_config(p);
  const int V = 1 << p.max_viewport_bits;
  std::vector<int> log2s{1};  // 2x2, then every tile level
  for (const int t : p.tile_levels) {
    int l = 0;
    while ((2 << l) <= t)
      ++l;
    log2s.push_back(l);
  }
  std::uniform_int_distribution<std::size_t> level(0, log2s.size() - 1);
  std::uniform_int_distribution<int> edge(0, 2), frac(0, 1024), side(0, 2);
  std::vector<TileIn> out;
  out.reserve(n);
  bool corners = true;
  while (out.size() < n) {
    const SetupTriangle t = random_triangle(rng, sc);
    for (int q = 0; q < 16 && out.size() < n; ++q) {
      const int l = log2s[level(rng)], T = 1 << l;
      std::uniform_int_distribution<int> px(t.bbox.x0 - 2 * T, t.bbox.x1 + 2 * T),
          py(t.bbox.y0 - 2 * T, t.bbox.y1 + 2 * T);
      std::int64_t x = px(rng), y = py(rng);
      const int k = side(rng);
      if (k == 1) {  // a tile on an edge: a point of the edge, in pixels (floor)
        const int i = edge(rng), j = (i + 1) % 3, f = frac(rng);
        x = (t.x[i] + (t.x[j] - t.x[i]) * f / 1024) >> (p.subpixel_bits + 1);
        y = (t.y[i] + (t.y[j] - t.y[i]) * f / 1024) >> (p.subpixel_bits + 1);
      } else if (k == 2) {  // a tile at the centroid (inside the triangle: accepts)
        x = ((t.x[0] + t.x[1] + t.x[2]) / 3) >> (p.subpixel_bits + 1);
        y = ((t.y[0] + t.y[1] + t.y[2]) / 3) >> (p.subpixel_bits + 1);
      }
      TileIn in;
      in.edge = t.edge;
      in.log2_size = l;
      in.tx = int(std::clamp<std::int64_t>(x, 0, V - T)) & ~(T - 1);
      in.ty = int(std::clamp<std::int64_t>(y, 0, V - T)) & ~(T - 1);
      out.push_back(in);
    }
    if (corners) {  // the viewport's first and last tile of each size
      for (const int l : log2s) {
        for (const int q : {0, V - (1 << l)}) {
          TileIn in;
          in.edge = t.edge;
          in.log2_size = l;
          in.tx = in.ty = q;
          out.push_back(in);
        }
      }
      corners = false;
    }
  }
  out.resize(n);
  return out;
}

std::vector<DepthIn> random_depth(std::mt19937_64& rng, std::size_t n, const PrecisionConfig& p) {
  const SetupConfig sc = setup_config(p);
  const int V = 1 << p.max_viewport_bits;
  const std::uint32_t max = depth_max_value(p.depth_format);
  std::uniform_int_distribution<int> func(0, 7), kind(0, 5), coin(0, 1);
  std::uniform_int_distribution<std::uint32_t> any(0, max);
  std::vector<DepthIn> out;
  out.reserve(n);
  const DepthConfig dc = make_depth_config(p);
  while (out.size() < n) {
    const SetupTriangle t = random_triangle(rng, sc);
    for (int q = 0; q < 16 && out.size() < n; ++q) {
      DepthIn in;
      in.plane = t.depth;
      std::tie(in.px, in.py) = pixel_near(rng, t.bbox, V);
      const std::uint32_t z = depth_at(dc, t.depth, in.px, in.py, p.subpixel_bits);
      switch (kind(rng)) {  // stored: equal, one below, one above, the ends, anything
        case 0:
          in.stored = z;
          break;
        case 1:
          in.stored = z > 0 ? z - 1 : 0;
          break;
        case 2:
          in.stored = z < max ? z + 1 : max;
          break;
        case 3:
          in.stored = coin(rng) ? 0 : max;
          break;
        default:
          in.stored = any(rng);
      }
      in.func = DepthFunc(func(rng));
      in.write = coin(rng);
      out.push_back(in);
    }
  }
  return out;
}

std::vector<RecipIn> random_recip(std::mt19937_64& rng, std::size_t n, const RecipConfig& c) {
  const std::uint64_t one = std::uint64_t(1) << c.input_bits;
  std::vector<RecipIn> out;
  out.push_back({one});
  out.push_back({2 * one - 1});
  for (int j = 0; j < c.input_bits; ++j)
    out.push_back({one + (std::uint64_t(1) << j)});
  const std::uint64_t step = one >> c.table_bits;  // table interval boundaries, both sides
  for (std::uint64_t i = 1; i < (std::uint64_t(1) << c.table_bits) && out.size() < n / 2; ++i) {
    out.push_back({one + i * step});
    out.push_back({one + i * step - 1});
  }
  std::uniform_int_distribution<std::uint64_t> m(one, 2 * one - 1);
  while (out.size() < n)
    out.push_back({m(rng)});
  out.resize(n);
  return out;
}

}  // namespace fxr::rtl
