// The `setup` vector unit: snapped vertices, cull mode and front face -> edges with tie bias,
// bounding box, area and the drop flags, through setup_triangle() (model/src/setup). The snapped
// vertices are handed to setup as the FP32 window coordinates that snap to them exactly.
#include <algorithm>

#include "gen.hpp"

namespace fxr::vectors {

using namespace detail;

namespace {
constexpr const char* kX[3] = {"x0", "x1", "x2"};
constexpr const char* kY[3] = {"y0", "y1", "y2"};
}  // namespace

SetupOut setup_model(const PrecisionConfig& p, const Budgets& b, const SetupIn& in) {
  const int S = p.subpixel_bits;
  const std::int64_t limit = std::int64_t(1) << (p.guard_band_bits + S + 1);
  WindowTriangle w;
  for (int i = 0; i < 3; ++i) {
    for (const std::int64_t X : {in.x[i], in.y[i]}) {
      if (X % 2 != 0)
        throw std::invalid_argument("setup: snapped coordinate " + std::to_string(X) +
                                    " is odd (internal units are 2 * round(v * 2^S))");
      if (X > limit || X < -limit)
        throw std::invalid_argument("setup: snapped coordinate " + std::to_string(X) +
                                    " is outside the guard band (|X| <= 2^(g+S+1))");
    }
    // X / 2 has at most g + S + 1 <= 37 bits; as k * 2^-S it is exact in a float when it came
    // from snapping one, and the snap check below refuses any other.
    w.v[i].x = pixel_coord(in.x[i] / 2, S);
    w.v[i].y = pixel_coord(in.y[i] / 2, S);
    w.v[i].z = 0.5f;
    if (snap_coordinate(w.v[i].x, S, p.snap_rounding) != in.x[i] ||
        snap_coordinate(w.v[i].y, S, p.snap_rounding) != in.y[i])
      throw std::invalid_argument("setup: vertex " + std::to_string(i) +
                                  " is not the snap of any FP32 window coordinate");
  }
  const SetupConfig cfg = vector_setup_config(p, b, in.cull, in.front_ccw);
  SetupStats st;
  const SetupResult t = setup_triangle(cfg, w, st);
  SetupOut o;
  o.zero_area = t.outcome == SetupOutcome::ZeroArea;
  o.culled = t.outcome == SetupOutcome::Culled;
  o.outside = t.outcome == SetupOutcome::Outside;
  if (t.outcome == SetupOutcome::RejectedRange)
    throw std::invalid_argument("setup: vertex outside the guard band");
  if (!t) return o;
  o.valid = true;
  o.front_facing = t->front_facing;
  o.swapped = t->x[1] != in.x[1] || t->y[1] != in.y[1];
  o.area2 = t->area2;
  o.edge = t->edge;
  o.bbox = t->bbox;
  return o;
}

SetupIn setup_in(const Layout& l, const Values& v) {
  Values copy = v;
  const Rec r(l, copy);
  SetupIn in;
  for (int i = 0; i < 3; ++i) {
    in.x[i] = std::int64_t(r.get(kX[i]));
    in.y[i] = std::int64_t(r.get(kY[i]));
  }
  const Value c = r.get("cull");
  if (c > 2) throw std::invalid_argument("setup: cull code " + fxp::to_string(c) + " (0..2)");
  in.cull = static_cast<CullMode>(int(c));
  in.front_ccw = r.get("front_ccw") != 0;
  return in;
}

namespace detail {
namespace {

class SetupUnit final : public Unit {
 public:
  explicit SetupUnit(const PrecisionConfig& p) : Unit(p, make_layout(p)) {}

  static Layout make_layout(const PrecisionConfig& p) {
    const Budgets b = derive_budgets(p);
    const int V = p.max_viewport_bits;
    const int area_bits = 2 * (p.guard_band_bits + p.subpixel_bits) + 6;
    std::vector<Field> f;
    for (int i = 0; i < 3; ++i) {
      f.push_back({kX[i], b.coord_bits, true, Dir::In});
      f.push_back({kY[i], b.coord_bits, true, Dir::In});
    }
    f.push_back({"cull", 2, false, Dir::In});
    f.push_back({"front_ccw", 1, false, Dir::In});
    for (const char* n : {"valid", "zero_area", "culled", "outside", "front_facing", "swapped"})
      f.push_back({n, 1, false, Dir::Out});
    f.push_back({"area2", area_bits, false, Dir::Out});
    add_edge_fields(f, b, Dir::Out);
    for (const char* n : {"bbox_x0", "bbox_y0", "bbox_x1", "bbox_y1"})
      f.push_back({n, V + 1, false, Dir::Out});
    return Layout("setup", std::move(f));
  }

  nlohmann::ordered_json parameters() const override {
    return {
        {"subpixel_bits", precision_.subpixel_bits},
        {"guard_band_bits", precision_.guard_band_bits},
        {"max_viewport_bits", precision_.max_viewport_bits},
        {"tie_rule", fxr::name(precision_.tie_rule)},
        {"snap_rounding", fxp::name(precision_.snap_rounding)},
        {"viewport", {0, 0, 1 << precision_.max_viewport_bits, 1 << precision_.max_viewport_bits}}};
  }

  void evaluate(Values& v) const override {
    const SetupIn in = setup_in(layout_, v);
    const SetupOut o = setup_model(precision_, budgets_, in);
    Rec r(layout_, v);
    r.set("valid", o.valid);
    r.set("zero_area", o.zero_area);
    r.set("culled", o.culled);
    r.set("outside", o.outside);
    r.set("front_facing", o.front_facing);
    r.set("swapped", o.swapped);
    r.set("area2", o.area2);
    set_edges(r, o.edge);
    r.set("bbox_x0", o.bbox.x0);
    r.set("bbox_y0", o.bbox.y0);
    r.set("bbox_x1", o.bbox.x1);
    r.set("bbox_y1", o.bbox.y1);
  }

  std::vector<Values> directed() const override {
    const int S = precision_.subpixel_bits, V = precision_.max_viewport_bits;
    const std::int64_t L = std::int64_t(1) << (precision_.guard_band_bits + S + 1);  // limit
    const std::int64_t u = std::int64_t(1) << (S + 1);                               // one pixel
    // Half a pixel (a pixel centre's offset); pixel centres are on the snapping grid for S >= 1.
    const std::int64_t h = S >= 1 ? std::int64_t(1) << S : 0;
    const std::int64_t vp = std::int64_t(1) << V;
    using T = std::array<std::int64_t, 6>;  // x0 y0 x1 y1 x2 y2
    std::vector<T> tris = {
        // Guard band corners: the widest coefficients and constants, both windings.
        {-L, -L, L, -L, -L, L},
        {-L, -L, -L, L, L, -L},
        {L, L, -L, L, L, -L},
        {-L, -L, L, L, -L, L},
        {-L, L, L, -L, L, L},
        // Zero area: collinear, coincident, all equal.
        {0, 0, 4 * u, 4 * u, 8 * u, 8 * u},
        {10 * u, 10 * u, 10 * u, 10 * u, 20 * u, 12 * u},
        {6, 6, 6, 6, 6, 6},
        {-L, -L, 0, 0, L, L},
        // Minimum area (area2 = 4, one grid step) at a pixel centre, both windings.
        {10 * u + h, 10 * u + h, 10 * u + h + 2, 10 * u + h, 10 * u + h, 10 * u + h + 2},
        {10 * u + h, 10 * u + h, 10 * u + h, 10 * u + h + 2, 10 * u + h + 2, 10 * u + h},
        // Slivers across the viewport.
        {0, 0, vp * u, 2, vp * u, 4},
        {h, h, (vp - 1) * u + h, (vp - 1) * u + h, (vp - 1) * u + h + 2, (vp - 1) * u + h},
        // Vertices on pixel centres (edges through sample points).
        {10 * u + h, 10 * u + h, 20 * u + h, 10 * u + h, 10 * u + h, 20 * u + h},
        {20 * u + h, 20 * u + h, 10 * u + h, 20 * u + h, 20 * u + h, 10 * u + h},
        // The viewport's corners and beyond it: a clamped bounding box.
        {0, 0, vp * u, 0, 0, vp * u},
        {(vp - 2) * u, (vp - 2) * u, L, (vp - 2) * u, (vp - 2) * u, L},
        // Wholly outside [0, 2^V)^2: left, below, right, above.
        {-8 * u, 0, -2 * u, 0, -4 * u, 8 * u},
        {0, -8 * u, 8 * u, -2 * u, 4 * u, -6 * u},
        {(vp + 2) * u, 0, (vp + 9) * u, 0, (vp + 4) * u, 5 * u},
        {0, (vp + 2) * u, 5 * u, (vp + 2) * u, 0, (vp + 7) * u},
        // Touching the viewport edge only at pixel boundaries (no centre inside).
        {-4 * u, 0, 0, 0, 0, 4 * u},
    };
    std::vector<Values> out;
    for (const T& t : tris) {
      for (int cull = 0; cull < 3; ++cull) {
        for (int ccw = 0; ccw < 2; ++ccw) {
          if (cull == 0 && ccw == 0) continue;  // without culling the front face only sets a flag
          Values v(layout_.size(), 0);
          Rec r(layout_, v);
          // Each coordinate as the snap of the FP32 nearest to it (for S > 23 - g a few of
          // these are not FP32 values themselves).
          auto snapped = [&](std::int64_t X) {
            return snap_coordinate(pixel_coord(X / 2, S), S, precision_.snap_rounding);
          };
          for (int i = 0; i < 3; ++i) {
            r.set(kX[i], snapped(t[2 * i]));
            r.set(kY[i], snapped(t[2 * i + 1]));
          }
          r.set("cull", cull);
          r.set("front_ccw", ccw);
          evaluate(v);
          out.push_back(std::move(v));
        }
      }
    }
    return out;
  }

 protected:
  Values random_one(std::uint64_t& s) const override {
    const WindowTriangle w = random_triangle(s, precision_);
    Values v(layout_.size(), 0);
    Rec r(layout_, v);
    const int S = precision_.subpixel_bits;
    for (int i = 0; i < 3; ++i) {
      r.set(kX[i], snap_coordinate(w.v[i].x, S, precision_.snap_rounding));
      r.set(kY[i], snap_coordinate(w.v[i].y, S, precision_.snap_rounding));
    }
    r.set("cull", uniform(s, 0, 2));
    r.set("front_ccw", uniform(s, 0, 1));
    evaluate(v);
    return v;
  }
};

}  // namespace

std::unique_ptr<Unit> make_setup_unit(const PrecisionConfig& p) {
  return std::make_unique<SetupUnit>(p);
}

}  // namespace detail
}  // namespace fxr::vectors
