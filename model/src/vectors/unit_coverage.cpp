// The `coverage` and `tile` vector units: three edges (a, b, c, tie bias) and a 2x2 quad -> the
// quad's coverage mask, or a tile -> reject / partial / accept. Both through the rasterizer's
// per-sample test covers() (model/src/raster) with no bounding box (the whole sample range
// [0, 2^V)^2): the coverage unit is the per-pixel edge test, the tile unit the walk's trivial
// reject / trivial accept at the tile's corner samples.
#include <algorithm>

#include "fxr/raster/raster.hpp"
#include "gen.hpp"

namespace fxr::vectors {

using namespace detail;
using fxp::i128;

namespace {

void check_edges(const std::array<EdgeEq, 3>& e, const char* unit) {
  for (int i = 0; i < 3; ++i)
    if (e[i].bias != 0 && e[i].bias != 1)
      throw std::invalid_argument(std::string(unit) + ": bias" + std::to_string(i) +
                                  " must be 0 or 1");
}

// Every edge value the unit forms at pixel (px, py) must fit the edge value budget, so that an
// RTL datapath of edge_value_bits computes the same E - bias as the model's 128-bit test.
void check_range(const std::array<EdgeEq, 3>& e, int px, int py, int S, int We, const char* unit) {
  const i128 x = sample_coord(px, S), y = sample_coord(py, S);
  for (int i = 0; i < 3; ++i) {
    const i128 v = i128(e[i].a) * x + i128(e[i].b) * y + e[i].c;
    if (!fxp::fits(v, We, true) || !fxp::fits(v - e[i].bias, We, true))
      throw std::invalid_argument(std::string(unit) + ": edge " + std::to_string(i) +
                                  " at pixel (" + std::to_string(px) + ", " + std::to_string(py) +
                                  ") leaves the " + std::to_string(We) + "-bit edge value budget");
  }
}

SetupTriangle edge_only(const std::array<EdgeEq, 3>& e, int V) {
  SetupTriangle t;
  t.edge = e;
  t.bbox = Rect{0, 0, 1 << V, 1 << V};
  return t;
}

}  // namespace

std::uint8_t coverage_model(const PrecisionConfig& p, const CoverageIn& in) {
  const int V = p.max_viewport_bits, S = p.subpixel_bits;
  const int last = (1 << V) - 2;
  if (in.qx < 0 || in.qy < 0 || in.qx > last || in.qy > last || (in.qx & 1) || (in.qy & 1))
    throw std::invalid_argument("coverage: quad (" + std::to_string(in.qx) + ", " +
                                std::to_string(in.qy) + ") must be even and in [0, 2^V - 2]");
  check_edges(in.edge, "coverage");
  const Budgets b = derive_budgets(p);
  const SetupTriangle t = edge_only(in.edge, V);
  unsigned mask = 0;
  for (unsigned bit = 0; bit < 4; ++bit) {
    const int px = in.qx + int(bit & 1), py = in.qy + int(bit >> 1);
    check_range(in.edge, px, py, S, b.edge_value_bits, "coverage");
    if (covers(t, px, py, S)) mask |= 1u << bit;
  }
  return std::uint8_t(mask);
}

TileClass tile_model(const PrecisionConfig& p, const TileIn& in) {
  const int V = p.max_viewport_bits, S = p.subpixel_bits;
  const int T0 = p.tile_levels.front();
  if (in.log2_size < 1 || (1 << in.log2_size) > T0)
    throw std::invalid_argument("tile: log2_size " + std::to_string(in.log2_size) +
                                " must give a size in [2, " + std::to_string(T0) + "]");
  const int T = 1 << in.log2_size;
  if (in.tx < 0 || in.ty < 0 || in.tx % T || in.ty % T || in.tx + T > (1 << V) ||
      in.ty + T > (1 << V))
    throw std::invalid_argument("tile: tile (" + std::to_string(in.tx) + ", " +
                                std::to_string(in.ty) + ") of size " + std::to_string(T) +
                                " must be aligned and inside [0, 2^V)");
  check_edges(in.edge, "tile");
  const Budgets b = derive_budgets(p);
  const std::array<std::array<int, 2>, 4> corners{{{in.tx, in.ty},
                                                   {in.tx + T - 1, in.ty},
                                                   {in.tx, in.ty + T - 1},
                                                   {in.tx + T - 1, in.ty + T - 1}}};
  for (const auto& c : corners)
    check_range(in.edge, c[0], c[1], S, b.edge_value_bits, "tile");
  // Trivial reject: one edge alone excludes all four corners (the other two always include).
  for (int i = 0; i < 3; ++i) {
    std::array<EdgeEq, 3> one{};
    one[i] = in.edge[i];
    const SetupTriangle t = edge_only(one, V);
    bool any = false;
    for (const auto& c : corners)
      any = any || covers(t, c[0], c[1], S);
    if (!any) return TileClass::Reject;
  }
  const SetupTriangle t = edge_only(in.edge, V);
  for (const auto& c : corners)
    if (!covers(t, c[0], c[1], S)) return TileClass::Partial;
  return TileClass::Accept;
}

CoverageIn coverage_in(const Layout& l, const Values& v) {
  Values copy = v;
  const Rec r(l, copy);
  CoverageIn in;
  in.edge = get_edges(r);
  in.qx = int(r.get("qx"));
  in.qy = int(r.get("qy"));
  return in;
}

TileIn tile_in(const Layout& l, const Values& v) {
  Values copy = v;
  const Rec r(l, copy);
  TileIn in;
  in.edge = get_edges(r);
  in.tx = int(r.get("tx"));
  in.ty = int(r.get("ty"));
  in.log2_size = int(r.get("log2_size"));
  return in;
}

namespace detail {
namespace {

int clamp_even(std::int64_t v, int last) {
  return int(std::clamp<std::int64_t>(v, 0, last)) & ~1;
}

// Pixel containing the internal-unit point (x, y) (floor).
std::array<std::int64_t, 2> pixel_of(std::int64_t x, std::int64_t y, int S) {
  return {x >> (S + 1), y >> (S + 1)};
}

class CoverageUnit final : public Unit {
 public:
  explicit CoverageUnit(const PrecisionConfig& p) : Unit(p, make_layout(p)) {}

  static Layout make_layout(const PrecisionConfig& p) {
    const Budgets b = derive_budgets(p);
    std::vector<Field> f;
    add_edge_fields(f, b, Dir::In);
    f.push_back({"qx", p.max_viewport_bits, false, Dir::In});
    f.push_back({"qy", p.max_viewport_bits, false, Dir::In});
    f.push_back({"mask", 4, false, Dir::Out});
    return Layout("coverage", std::move(f));
  }

  nlohmann::ordered_json parameters() const override {
    return {{"subpixel_bits", precision_.subpixel_bits},
            {"max_viewport_bits", precision_.max_viewport_bits},
            {"edge_coef_bits", budgets_.edge_coef_bits},
            {"edge_value_bits", budgets_.edge_value_bits},
            {"mask_order", "bit i: pixel (qx + (i & 1), qy + (i >> 1))"}};
  }

  void evaluate(Values& v) const override {
    const std::uint8_t m = coverage_model(precision_, coverage_in(layout_, v));
    Rec(layout_, v).set("mask", m);
  }

  Values make(const std::array<EdgeEq, 3>& e, int qx, int qy) const {
    Values v(layout_.size(), 0);
    Rec r(layout_, v);
    set_edges(r, e);
    r.set("qx", qx);
    r.set("qy", qy);
    evaluate(v);
    return v;
  }

  std::vector<Values> directed() const override {
    const PrecisionConfig& p = precision_;
    const int S = p.subpixel_bits, V = p.max_viewport_bits;
    const int vp = 1 << V, last = vp - 2;
    const float g = float(std::int64_t(1) << p.guard_band_bits);
    const SetupConfig cfg = vector_setup_config(p, budgets_);
    SetupStats st;
    std::vector<Values> out;
    // A directed triangle that a small configuration (tiny viewport) drops is left out.
    auto setup = [&](const WindowTriangle& w) { return setup_triangle(cfg, w, st); };

    // 1. Ties: edges through pixel centres, every edge with bias 0 and 1 (all 8 combinations),
    // at quads where some pixel centre lies exactly on an edge.
    std::vector<WindowTriangle> ties;
    ties.push_back(make_triangle(10, 10, 20, 10, 10, 20));  // x + y = 30 through centres
    ties.push_back(make_triangle(20, 20, 10, 20, 20, 10));
    if (S >= 1) {  // vertices on pixel centres: horizontal and vertical edges through centres
      ties.push_back(make_triangle(10.5f, 10.5f, 20.5f, 10.5f, 10.5f, 20.5f));
      ties.push_back(make_triangle(20.5f, 20.5f, 10.5f, 20.5f, 20.5f, 10.5f));
      ties.push_back(make_triangle(30.5f, 10.5f, 34.5f, 18.5f, 26.5f, 14.5f));  // slopes 2, 1/2
    }
    for (const WindowTriangle& w : ties) {
      const auto ot = setup(w);
      if (!ot) continue;
      const SetupTriangle& t = *ot;
      std::vector<std::array<int, 2>> quads;
      for (int qy = t.bbox.y0 & ~1; qy < t.bbox.y1 && quads.size() < 6; qy += 2) {
        for (int qx = t.bbox.x0 & ~1; qx < t.bbox.x1 && quads.size() < 6; qx += 2) {
          bool tie = false;
          for (int bit = 0; bit < 4; ++bit)
            for (const EdgeEq& e : t.edge)
              tie = tie ||
                    e.eval(sample_coord(qx + (bit & 1), S), sample_coord(qy + (bit >> 1), S)) == 0;
          // Spread the picks: every other tie quad.
          if (tie && ((qx + qy) / 2) % 2 == 0) quads.push_back({qx, qy});
        }
      }
      for (const auto& q : quads) {
        for (int combo = 0; combo < 8; ++combo) {
          std::array<EdgeEq, 3> e = t.edge;
          for (int i = 0; i < 3; ++i)
            e[i].bias = (combo >> i) & 1;
          out.push_back(make(e, q[0], q[1]));
        }
      }
    }

    // 2. Guard band triangles (widest coefficients and constants) at the viewport's corners
    // and centre, and a triangle with a vertex at the largest pixel.
    const std::array<WindowTriangle, 5> big{
        make_triangle(-g, -g, g, -g, -g, g), make_triangle(g, g, -g, g, g, -g),
        make_triangle(-g, -g, g, g, -g, g), make_triangle(-g, g, g, -g, g, g),
        make_triangle(0, 0, float(vp), float(vp), 0, float(vp))};
    for (const WindowTriangle& w : big) {
      const auto t = setup(w);
      if (!t) continue;
      for (const auto& q : std::array<std::array<int, 2>, 5>{
               {{0, 0}, {last, 0}, {0, last}, {last, last}, {vp / 2, vp / 2}}})
        out.push_back(make(t->edge, clamp_even(q[0], last), clamp_even(q[1], last)));
    }

    // 3. Degenerate edges (a = b = 0): always inside (c >= bias) or always outside.
    const auto base = setup(make_triangle(0, 0, 2, 0, 0, 2));
    for (const auto& d :
         std::array<std::array<std::int64_t, 2>, 4>{{{0, 0}, {0, 1}, {-1, 0}, {1, 1}}}) {
      const EdgeEq flat{0, 0, d[0], d[1]};
      if (base) out.push_back(make({base->edge[0], flat, flat}, 0, 0));
      out.push_back(make({flat, flat, flat}, 0, 0));
    }

    // 4. Slivers across the viewport, one grid step thick; quads along them.
    const float step = std::ldexp(1.0f, -S);
    const std::array<WindowTriangle, 2> slivers{
        make_triangle(0.5f, 0.5f, float(vp) - 0.5f, 1.5f, float(vp) - 0.5f, 1.5f + step),
        make_triangle(1, 1, float(vp) - 1, float(vp) - 2, float(vp) - 1 - step, float(vp) - 2)};
    for (const WindowTriangle& w : slivers) {
      const auto ot = setup(w);
      if (!ot) continue;
      const SetupTriangle& t = *ot;
      for (int k = 0; k <= 8; ++k) {
        const std::int64_t x = t.x[0] + (t.x[1] - t.x[0]) * k / 8;
        const std::int64_t y = t.y[0] + (t.y[1] - t.y[0]) * k / 8;
        const auto px = pixel_of(x, y, S);
        out.push_back(make(t.edge, clamp_even(px[0], last), clamp_even(px[1], last)));
      }
    }

    // 5. Diagonal masks (0b0110, 0b1001): a thin triangle along a quad's diagonal, its base
    // 1/32 pixel from the two pixel centres on it, its apex 1/4 pixel beyond them.
    for (const int q : {100, vp / 2, last - 2}) {
      const float c = float(q) + 1.0f, d = 1.0f / 32, t = 2.625f, w = 0.25f;
      const std::array<WindowTriangle, 2> diag{
          // along (1, -1): pixels (1, 0) and (0, 1)
          make_triangle(c - t - d, c + t - d, c + t - d, c - t - d, c + w, c + w),
          // along (1, 1): pixels (0, 0) and (1, 1)
          make_triangle(c - t - d, c - t + d, c + w, c - w, c + t - d, c + t + d)};
      for (const WindowTriangle& w3 : diag) {
        const auto t3 = setup(w3);
        if (t3) out.push_back(make(t3->edge, clamp_even(q, last), clamp_even(q, last)));
      }
    }

    // 6. The smallest triangle (area2 = 4) with a vertex on a pixel centre.
    if (S >= 1) {
      const auto t = setup(make_triangle(40.5f, 40.5f, 40.5f + step, 40.5f, 40.5f, 40.5f + step));
      const auto u = setup(make_triangle(40.5f, 40.5f, 40.5f - step, 40.5f, 40.5f, 40.5f - step));
      if (t) {
        for (const auto& q : std::array<std::array<int, 2>, 2>{{{40, 40}, {38, 38}}})
          out.push_back(make(t->edge, q[0], q[1]));
      }
      if (u) out.push_back(make(u->edge, 40, 40));
    }
    return out;
  }

 protected:
  Values random_one(std::uint64_t& s) const override {
    const int S = precision_.subpixel_bits, last = (1 << precision_.max_viewport_bits) - 2;
    const SetupTriangle t = random_setup(s, precision_, budgets_);
    std::int64_t px = 0, py = 0;
    if (chance(s, 80)) {  // near an edge: a point on it, jittered by up to a pixel
      const int j = int(uniform(s, 0, 2)), k = (j + 1) % 3;
      const std::int64_t num = uniform(s, 0, 1024);
      const auto p = pixel_of(t.x[j] + (t.x[k] - t.x[j]) * num / 1024,
                              t.y[j] + (t.y[k] - t.y[j]) * num / 1024, S);
      px = p[0] + uniform(s, -1, 1);
      py = p[1] + uniform(s, -1, 1);
    } else {  // anywhere in the bounding box and a quad around it
      px = uniform(s, t.bbox.x0 - 2, t.bbox.x1 + 1);
      py = uniform(s, t.bbox.y0 - 2, t.bbox.y1 + 1);
    }
    return make(t.edge, clamp_even(px, last), clamp_even(py, last));
  }
};

class TileUnit final : public Unit {
 public:
  explicit TileUnit(const PrecisionConfig& p) : Unit(p, make_layout(p)) {}

  static Layout make_layout(const PrecisionConfig& p) {
    const Budgets b = derive_budgets(p);
    std::vector<Field> f;
    add_edge_fields(f, b, Dir::In);
    f.push_back({"tx", p.max_viewport_bits, false, Dir::In});
    f.push_back({"ty", p.max_viewport_bits, false, Dir::In});
    f.push_back({"log2_size", 4, false, Dir::In});
    f.push_back({"class", 2, false, Dir::Out});
    return Layout("tile", std::move(f));
  }

  nlohmann::ordered_json parameters() const override {
    return {{"subpixel_bits", precision_.subpixel_bits},
            {"max_viewport_bits", precision_.max_viewport_bits},
            {"tile_levels", precision_.tile_levels},
            {"edge_coef_bits", budgets_.edge_coef_bits},
            {"edge_value_bits", budgets_.edge_value_bits},
            {"classes", {"reject", "partial", "accept"}}};
  }

  void evaluate(Values& v) const override {
    const TileClass c = tile_model(precision_, tile_in(layout_, v));
    Rec(layout_, v).set("class", int(c));
  }

  Values make(const std::array<EdgeEq, 3>& e, int tx, int ty, int log2) const {
    Values v(layout_.size(), 0);
    Rec r(layout_, v);
    set_edges(r, e);
    r.set("tx", tx);
    r.set("ty", ty);
    r.set("log2_size", log2);
    evaluate(v);
    return v;
  }

  std::vector<int> level_log2() const {
    std::vector<int> l;
    const int vp = 1 << precision_.max_viewport_bits;
    for (int t : precision_.tile_levels)
      if (t <= vp) l.push_back(fxp::bit_length(fxp::u128(t)) - 1);
    if (l.empty() || l.back() > 1) l.push_back(1);  // 2x2: the quad itself
    return l;
  }

  std::vector<Values> directed() const override {
    const PrecisionConfig& p = precision_;
    const int vp = 1 << p.max_viewport_bits;
    const float g = float(std::int64_t(1) << p.guard_band_bits);
    const SetupConfig cfg = vector_setup_config(p, budgets_);
    SetupStats st;
    std::vector<Values> out;
    const std::array<WindowTriangle, 4> tris{
        make_triangle(-g, -g, g, -g, -g, g),
        make_triangle(0, 0, float(vp), float(vp), 0, float(vp)),
        make_triangle(8, 8, 40, 8, 8, 40),  // edges on tile boundaries: x = 8, y = 8 (inclusive)
        make_triangle(40, 40, 8, 40, 40, 8)};
    for (const WindowTriangle& w : tris) {
      const auto t = setup_triangle(cfg, w, st);
      if (!t) continue;  // dropped by a tiny viewport
      for (int l2 : level_log2()) {
        const int T = 1 << l2;
        auto al = [&](int v) { return std::clamp(v, 0, vp - T) & ~(T - 1); };
        for (const auto& q :
             std::array<std::array<int, 2>, 4>{{{0, 0}, {vp - T, vp - T}, {8, 8}, {vp / 2, 0}}})
          out.push_back(make(t->edge, al(q[0]), al(q[1]), l2));
      }
    }
    return out;
  }

 protected:
  Values random_one(std::uint64_t& s) const override {
    const int vp = 1 << precision_.max_viewport_bits;
    const SetupTriangle t = random_setup(s, precision_, budgets_);
    const std::vector<int> levels = level_log2();
    const int l2 = levels[std::size_t(uniform(s, 0, std::int64_t(levels.size()) - 1))];
    const int T = 1 << l2;
    const std::int64_t x = uniform(s, t.bbox.x0 - T, t.bbox.x1);
    const std::int64_t y = uniform(s, t.bbox.y0 - T, t.bbox.y1);
    const int tx = int(std::clamp<std::int64_t>(x, 0, vp - T)) & ~(T - 1);
    const int ty = int(std::clamp<std::int64_t>(y, 0, vp - T)) & ~(T - 1);
    return make(t.edge, tx, ty, l2);
  }
};

}  // namespace

std::unique_ptr<Unit> make_coverage_unit(const PrecisionConfig& p) {
  return std::make_unique<CoverageUnit>(p);
}
std::unique_ptr<Unit> make_tile_unit(const PrecisionConfig& p) {
  return std::make_unique<TileUnit>(p);
}

}  // namespace detail
}  // namespace fxr::vectors
