// The `depth` vector unit: a depth plane (z0, dz/dx, dz/dy, reference vertex, clamp range), a
// pixel, the stored value, the depth function and the write enable -> the incoming depth in the
// stored encoding, pass and the new stored value, through depth_at() and depth_test()
// (model/src/depth): plane evaluation at the pixel centre, clamp, conversion (UNORM rounding or
// binary32), compare, write.
#include <algorithm>

#include "fxr/depth/depth.hpp"
#include "gen.hpp"

namespace fxr::vectors {

using namespace detail;
using fxp::i128;

int depth_stored_bits(DepthFormat f) {
  return f == DepthFormat::D16 ? 16 : f == DepthFormat::D24 ? 24 : 32;
}

DepthOut depth_model(const PrecisionConfig& p, const Budgets& b, const DepthIn& in) {
  const int V = p.max_viewport_bits, S = p.subpixel_bits;
  if (in.px < 0 || in.py < 0 || in.px >= (1 << V) || in.py >= (1 << V))
    throw std::invalid_argument("depth: pixel (" + std::to_string(in.px) + ", " +
                                std::to_string(in.py) + ") outside [0, 2^V)");
  if (in.plane.zmin > in.plane.zmax) throw std::invalid_argument("depth: zmin > zmax");
  if (in.plane.frac != b.depth_plane_frac)
    throw std::invalid_argument("depth: plane fraction differs from depth_plane_frac");
  // Every partial sum of the evaluation must fit the budget's width (so that an RTL datapath
  // of depth_eval_bits forms the same value as the model's 128-bit one).
  DepthEvalTrace tr;
  try {
    depth_plane_value(in.plane, sample_coord(in.px, S), sample_coord(in.py, S), &tr);
  } catch (const fxp::OverflowError& e) {
    throw std::invalid_argument(std::string("depth: ") + e.what());
  }
  for (const i128 v : {tr.dx, tr.dy, tr.term_x, tr.term_y, tr.sum_x, tr.sum})
    if (!fxp::fits(v, b.depth_eval_bits, true))
      throw std::invalid_argument("depth: a partial sum of the plane evaluation leaves the " +
                                  std::to_string(b.depth_eval_bits) + "-bit budget");
  const DepthConfig dc = make_depth_config(p, in.func, in.write);
  DepthOut o;
  o.z = depth_at(dc, in.plane, in.px, in.py, S);
  o.pass = depth_test(in.func, o.z, in.stored);
  o.new_stored = o.pass && in.write ? o.z : in.stored;
  return o;
}

DepthIn depth_in(const Layout& l, const Values& v, int plane_frac) {
  Values copy = v;
  const Rec r(l, copy);
  DepthIn in;
  in.plane.z0 = r.get("z0");
  in.plane.dzdx = r.get("dzdx");
  in.plane.dzdy = r.get("dzdy");
  in.plane.x_ref = std::int64_t(r.get("x_ref"));
  in.plane.y_ref = std::int64_t(r.get("y_ref"));
  in.plane.zmin = r.get("zmin");
  in.plane.zmax = r.get("zmax");
  in.plane.frac = plane_frac;
  in.px = int(r.get("px"));
  in.py = int(r.get("py"));
  in.stored = std::uint32_t(r.get("stored"));
  in.func = static_cast<DepthFunc>(int(r.get("func")));  // 3 bits: every code is a function
  in.write = r.get("write") != 0;
  return in;
}

namespace detail {
namespace {

class DepthUnit final : public Unit {
 public:
  explicit DepthUnit(const PrecisionConfig& p) : Unit(p, make_layout(p)) {}

  static Layout make_layout(const PrecisionConfig& p) {
    const Budgets b = derive_budgets(p);
    const int Z = b.depth_out_bits + b.depth_plane_frac + 1;
    const int N = depth_stored_bits(p.depth_format);
    std::vector<Field> f = {
        {"z0", Z, false, Dir::In},
        {"dzdx", b.depth_coef_bits, true, Dir::In},
        {"dzdy", b.depth_coef_bits, true, Dir::In},
        {"x_ref", b.coord_bits, true, Dir::In},
        {"y_ref", b.coord_bits, true, Dir::In},
        {"zmin", Z, false, Dir::In},
        {"zmax", Z, false, Dir::In},
        {"px", p.max_viewport_bits, false, Dir::In},
        {"py", p.max_viewport_bits, false, Dir::In},
        {"stored", N, false, Dir::In},
        {"func", 3, false, Dir::In},
        {"write", 1, false, Dir::In},
        {"z", N, false, Dir::Out},
        {"pass", 1, false, Dir::Out},
        {"new_stored", N, false, Dir::Out},
    };
    return Layout("depth", std::move(f));
  }

  nlohmann::ordered_json parameters() const override {
    return {
        {"subpixel_bits", precision_.subpixel_bits},
        {"max_viewport_bits", precision_.max_viewport_bits},
        {"depth_format", fxr::name(precision_.depth_format)},
        {"depth_rounding", fxp::name(precision_.depth_rounding)},
        {"depth_vertex_frac_bits", precision_.depth_vertex_frac_bits},
        {"depth_out_bits", budgets_.depth_out_bits},
        {"depth_plane_frac", budgets_.depth_plane_frac},
        {"stored_bits", depth_stored_bits(precision_.depth_format)},
        {"stored_max", depth_max_value(precision_.depth_format)},
        {"eval_bits", budgets_.depth_eval_bits},
        {"funcs", {"never", "less", "equal", "lequal", "greater", "notequal", "gequal", "always"}}};
  }

  void evaluate(Values& v) const override {
    const DepthOut o =
        depth_model(precision_, budgets_, depth_in(layout_, v, budgets_.depth_plane_frac));
    Rec r(layout_, v);
    r.set("z", o.z);
    r.set("pass", o.pass);
    r.set("new_stored", o.new_stored);
  }

  Values make(const DepthPlane& pl, int px, int py, std::uint32_t stored, int func,
              bool write) const {
    Values v(layout_.size(), 0);
    Rec r(layout_, v);
    r.set("z0", pl.z0);
    r.set("dzdx", pl.dzdx);
    r.set("dzdy", pl.dzdy);
    r.set("x_ref", pl.x_ref);
    r.set("y_ref", pl.y_ref);
    r.set("zmin", pl.zmin);
    r.set("zmax", pl.zmax);
    r.set("px", px);
    r.set("py", py);
    r.set("stored", stored);
    r.set("func", func);
    r.set("write", write);
    evaluate(v);
    return v;
  }

  std::uint32_t z_of(const DepthPlane& pl, int px, int py) const {
    Values v = make(pl, px, py, 0, int(DepthFunc::Always), false);
    return std::uint32_t(v[layout_.index("z")]);
  }

  // Stored values around the incoming depth z: below, equal, above (within [0, max]).
  std::array<std::uint32_t, 5> around(std::uint32_t z) const {
    const std::uint32_t max = depth_max_value(precision_.depth_format);
    return {z > 0 ? z - 1 : 0, z, z < max ? z + 1 : max, 0, max};
  }

  std::vector<Values> directed() const override {
    const PrecisionConfig& p = precision_;
    const int vp = 1 << p.max_viewport_bits;
    const float g = float(std::int64_t(1) << p.guard_band_bits), fv = float(vp);
    const SetupConfig cfg = vector_setup_config(p, budgets_);
    SetupStats st;
    const float lo = std::ldexp(1.0f, -24), hi = 1.0f - lo;
    // Planes: a general one, constant 0, 1 and 1/2 (an exact rounding tie for UNORM), one from
    // 0 to 1, the guard band, a steep sliver, and depths one quantum from 0 and 1.
    const std::vector<WindowTriangle> tris{
        make_triangle(100, 100, 300, 120, 150, 350, 0.2f, 0.7f, 0.4f),
        make_triangle(10, 10, 200, 10, 10, 200, 0, 0, 0),
        make_triangle(10, 10, 200, 10, 10, 200, 1, 1, 1),
        make_triangle(10, 10, 200, 10, 10, 200, 0.5f, 0.5f, 0.5f),
        make_triangle(0, 0, fv, 0, 0, fv, 0, 1, 0.5f),
        make_triangle(-g, -g, g, -g, -g, g, 0, 1, 0.25f),
        make_triangle(0.5f, 0.5f, fv - 0.5f, 2.5f, fv - 0.5f, 3.0f, 0, 1, 0),
        make_triangle(20, 20, 60, 24, 30, 70, lo, hi, lo),
    };
    std::vector<Values> out;
    std::size_t combo = 0;
    for (const WindowTriangle& w : tris) {
      const auto t = setup_triangle(cfg, w, st);
      if (!t) continue;  // dropped by a tiny viewport
      const Rect& bb = t->bbox;
      // Pixels: the bounding box's corners (outside the triangle: the clamp acts), its centre,
      // the vertices' pixels, and the extreme pixels of the sample range.
      std::vector<std::array<int, 2>> px{{bb.x0, bb.y0},
                                         {bb.x1 - 1, bb.y1 - 1},
                                         {(bb.x0 + bb.x1) / 2, (bb.y0 + bb.y1) / 2},
                                         {0, 0},
                                         {vp - 1, vp - 1}};
      for (int i = 0; i < 3; ++i) {
        const std::int64_t x = t->x[i] >> (p.subpixel_bits + 1),
                           y = t->y[i] >> (p.subpixel_bits + 1);
        px.push_back({int(std::clamp<std::int64_t>(x, 0, vp - 1)),
                      int(std::clamp<std::int64_t>(y, 0, vp - 1))});
      }
      for (const auto& q : px) {
        const std::uint32_t z = z_of(t->depth, q[0], q[1]);
        const auto s = around(z);
        if (combo < 2) {  // every function x stored below / equal / above / 0 / max x write
          for (int f = 0; f < 8; ++f)
            for (const std::uint32_t sv : s)
              for (int wr = 0; wr < 2; ++wr)
                out.push_back(make(t->depth, q[0], q[1], sv, f, wr != 0));
        } else {  // four functions in turn, stored below, equal, above and at an extreme
          for (int j = 0; j < 4; ++j)
            out.push_back(make(t->depth, q[0], q[1], s[std::size_t(j + int(combo)) % 5],
                               int((combo * 4 + std::size_t(j)) % 8),
                               (combo + std::size_t(j)) % 2 == 0));
        }
        ++combo;
      }
    }
    return out;
  }

 protected:
  Values random_one(std::uint64_t& s) const override {
    const int vp = 1 << precision_.max_viewport_bits;
    const SetupTriangle t = random_setup(s, precision_, budgets_);
    const Rect& bb = t.bbox;
    std::int64_t x = 0, y = 0;
    if (chance(s, 80)) {
      x = uniform(s, bb.x0, bb.x1 - 1);
      y = uniform(s, bb.y0, bb.y1 - 1);
    } else {  // around the box: helper pixels where the clamp acts
      x = uniform(s, bb.x0 - 16, bb.x1 + 15);
      y = uniform(s, bb.y0 - 16, bb.y1 + 15);
    }
    const int px = int(std::clamp<std::int64_t>(x, 0, vp - 1));
    const int py = int(std::clamp<std::int64_t>(y, 0, vp - 1));
    const std::uint32_t z = z_of(t.depth, px, py);
    const std::uint32_t max = depth_max_value(precision_.depth_format);
    const int pick = int(uniform(s, 0, 5));
    const std::uint32_t stored = pick < 3    ? around(z)[std::size_t(pick)]
                                 : pick == 3 ? std::uint32_t(uniform(s, 0, max))
                                             : around(z)[std::size_t(pick - 1)];
    return make(t.depth, px, py, stored, int(uniform(s, 0, 7)), chance(s, 50));
  }
};

}  // namespace

std::unique_ptr<Unit> make_depth_unit(const PrecisionConfig& p) {
  return std::make_unique<DepthUnit>(p);
}

}  // namespace detail
}  // namespace fxr::vectors
