// Vector file layouts and conversions of file_units.hpp.
#include "file_units.hpp"

namespace fxr::rtl {

using fxp::i128;

namespace {

VField in(const std::string& n, int w, bool s = false) {
  return {n, w, s, false, 0};
}
VField out(const std::string& n, int w) {
  return {n, w, false, true, 0};
}

int stored_bits(DepthFormat f) {
  return f == DepthFormat::D16 ? 16 : f == DepthFormat::D24 ? 24 : 32;
}

std::vector<VField> edge_fields(const PrecisionConfig& p) {
  const Budgets b = derive_budgets(p);
  std::vector<VField> f;
  for (int i = 0; i < 3; ++i) {
    const std::string k = std::to_string(i);
    f.push_back(in("a" + k, b.edge_coef_bits, true));
    f.push_back(in("b" + k, b.edge_coef_bits, true));
    f.push_back(in("c" + k, b.edge_value_bits, true));
    f.push_back(in("bias" + k, 1));
  }
  return f;
}

// The three edges of row r (field indices looked up once in `ix`).
struct EdgeIndex {
  std::size_t a[3], b[3], c[3], bias[3];
  explicit EdgeIndex(const Vectors& v) {
    for (int i = 0; i < 3; ++i) {
      const std::string k = std::to_string(i);
      a[i] = v.index("a" + k);
      b[i] = v.index("b" + k);
      c[i] = v.index("c" + k);
      bias[i] = v.index("bias" + k);
    }
  }
  std::array<EdgeEq, 3> get(const std::vector<i128>& r) const {
    std::array<EdgeEq, 3> e{};
    for (int i = 0; i < 3; ++i)
      e[i] = EdgeEq{std::int64_t(r[a[i]]), std::int64_t(r[b[i]]), std::int64_t(r[c[i]]),
                    std::int64_t(r[bias[i]])};
    return e;
  }
};

}  // namespace

std::vector<VField> coverage_layout(const PrecisionConfig& p) {
  std::vector<VField> f = edge_fields(p);
  f.push_back(in("qx", p.max_viewport_bits));
  f.push_back(in("qy", p.max_viewport_bits));
  f.push_back(out("mask", 4));
  return f;
}

std::vector<VField> tile_layout(const PrecisionConfig& p) {
  std::vector<VField> f = edge_fields(p);
  f.push_back(in("tx", p.max_viewport_bits));
  f.push_back(in("ty", p.max_viewport_bits));
  f.push_back(in("log2_size", 4));
  f.push_back(out("class", 2));
  return f;
}

std::vector<VField> depth_layout(const PrecisionConfig& p) {
  const Budgets b = derive_budgets(p);
  const int zw = b.depth_out_bits + b.depth_plane_frac + 1, n = stored_bits(p.depth_format);
  return {in("z0", zw),
          in("dzdx", b.depth_coef_bits, true),
          in("dzdy", b.depth_coef_bits, true),
          in("x_ref", b.coord_bits, true),
          in("y_ref", b.coord_bits, true),
          in("zmin", zw),
          in("zmax", zw),
          in("px", p.max_viewport_bits),
          in("py", p.max_viewport_bits),
          in("stored", n),
          in("func", 3),
          in("write", 1),
          out("z", n),
          out("pass", 1),
          out("new_stored", n)};
}

std::vector<VField> recip_layout(const RecipConfig& c) {
  return {in("m", c.input_bits + 1), out("r", c.output_bits + 1)};
}

std::vector<std::vector<i128>> coverage_rows(const std::vector<CoverageIn>& in,
                                             const std::vector<CoverageOut>& out) {
  std::vector<std::vector<i128>> rows;
  for (std::size_t i = 0; i < in.size(); ++i) {
    std::vector<i128> r;
    for (const EdgeEq& e : in[i].edge)
      r.insert(r.end(), {e.a, e.b, e.c, e.bias});
    r.insert(r.end(), {in[i].qx, in[i].qy, out[i].mask});
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<std::vector<i128>> tile_rows(const std::vector<TileIn>& in,
                                         const std::vector<TileOut>& out) {
  std::vector<std::vector<i128>> rows;
  for (std::size_t i = 0; i < in.size(); ++i) {
    std::vector<i128> r;
    for (const EdgeEq& e : in[i].edge)
      r.insert(r.end(), {e.a, e.b, e.c, e.bias});
    r.insert(r.end(), {in[i].tx, in[i].ty, in[i].log2_size, out[i].cls});
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<std::vector<i128>> depth_rows(const std::vector<DepthIn>& in,
                                          const std::vector<DepthOut>& out) {
  std::vector<std::vector<i128>> rows;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const DepthPlane& p = in[i].plane;
    rows.push_back({p.z0, p.dzdx, p.dzdy, p.x_ref, p.y_ref, p.zmin, p.zmax, in[i].px, in[i].py,
                    in[i].stored, int(in[i].func), in[i].write, out[i].z, out[i].pass,
                    out[i].value});
  }
  return rows;
}

std::vector<std::vector<i128>> recip_rows(const std::vector<RecipIn>& in,
                                          const std::vector<RecipOut>& out) {
  std::vector<std::vector<i128>> rows;
  for (std::size_t i = 0; i < in.size(); ++i)
    rows.push_back({i128(in[i].m), i128(out[i].r)});
  return rows;
}

void coverage_from(const Vectors& v, std::vector<CoverageIn>& in, std::vector<CoverageOut>& out) {
  const EdgeIndex e(v);
  const std::size_t qx = v.index("qx"), qy = v.index("qy"), mask = v.index("mask");
  for (const auto& r : v.rows) {
    CoverageIn t;
    t.edge = e.get(r);
    t.qx = int(r[qx]);
    t.qy = int(r[qy]);
    in.push_back(t);
    out.push_back({std::uint8_t(r[mask])});
  }
}

void tile_from(const Vectors& v, std::vector<TileIn>& in, std::vector<TileOut>& out) {
  const EdgeIndex e(v);
  const std::size_t tx = v.index("tx"), ty = v.index("ty"), l = v.index("log2_size"),
                    cls = v.index("class");
  for (const auto& r : v.rows) {
    TileIn t;
    t.edge = e.get(r);
    t.tx = int(r[tx]);
    t.ty = int(r[ty]);
    t.log2_size = int(r[l]);
    in.push_back(t);
    out.push_back({std::uint8_t(r[cls])});
  }
}

void depth_from(const Vectors& v, int plane_frac, std::vector<DepthIn>& in,
                std::vector<DepthOut>& out) {
  const std::size_t z0 = v.index("z0"), dzdx = v.index("dzdx"), dzdy = v.index("dzdy"),
                    xr = v.index("x_ref"), yr = v.index("y_ref"), zmin = v.index("zmin"),
                    zmax = v.index("zmax"), px = v.index("px"), py = v.index("py"),
                    st = v.index("stored"), fn = v.index("func"), wr = v.index("write"),
                    z = v.index("z"), pass = v.index("pass"), ns = v.index("new_stored");
  for (const auto& r : v.rows) {
    DepthIn t;
    t.plane.z0 = r[z0];
    t.plane.dzdx = r[dzdx];
    t.plane.dzdy = r[dzdy];
    t.plane.x_ref = std::int64_t(r[xr]);
    t.plane.y_ref = std::int64_t(r[yr]);
    t.plane.zmin = r[zmin];
    t.plane.zmax = r[zmax];
    t.plane.frac = plane_frac;
    t.px = int(r[px]);
    t.py = int(r[py]);
    t.stored = std::uint32_t(r[st]);
    t.func = DepthFunc(int(r[fn]));
    t.write = r[wr] != 0;
    in.push_back(t);
    out.push_back({std::uint32_t(r[z]), r[pass] != 0, std::uint32_t(r[ns])});
  }
}

void recip_from(const Vectors& v, std::vector<RecipIn>& in, std::vector<RecipOut>& out) {
  const std::size_t m = v.index("m"), r = v.index("r");
  for (const auto& row : v.rows) {
    in.push_back({std::uint64_t(row[m])});
    out.push_back({std::uint64_t(row[r])});
  }
}

}  // namespace fxr::rtl
