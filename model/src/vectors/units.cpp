// The vector units' common part (fxr/vectors/units.hpp): generation order, sidecar, registry,
// loading and checking a file, and the random triangles every unit draws its transactions from.
#include <algorithm>
#include <cmath>

#include "fxr/common/version.hpp"
#include "fxr/pipeline/stats_json.hpp"
#include "gen.hpp"

namespace fxr::vectors {

using nlohmann::ordered_json;

namespace detail {

void add_edge_fields(std::vector<Field>& f, const Budgets& b, Dir dir) {
  for (int i = 0; i < 3; ++i) {
    const std::string n = std::to_string(i);
    f.push_back({"a" + n, b.edge_coef_bits, true, dir});
    f.push_back({"b" + n, b.edge_coef_bits, true, dir});
    f.push_back({"c" + n, b.edge_value_bits, true, dir});
    f.push_back({"bias" + n, 1, false, dir});
  }
}

void set_edges(Rec& r, const std::array<EdgeEq, 3>& e) {
  for (int i = 0; i < 3; ++i) {
    const std::string n = std::to_string(i);
    r.set("a" + n, e[i].a);
    r.set("b" + n, e[i].b);
    r.set("c" + n, e[i].c);
    r.set("bias" + n, e[i].bias);
  }
}

std::array<EdgeEq, 3> get_edges(const Rec& r) {
  std::array<EdgeEq, 3> e{};
  for (int i = 0; i < 3; ++i) {
    const std::string n = std::to_string(i);
    e[i].a = std::int64_t(r.get("a" + n));
    e[i].b = std::int64_t(r.get("b" + n));
    e[i].c = std::int64_t(r.get("c" + n));
    e[i].bias = std::int64_t(r.get("bias" + n));
  }
  return e;
}

SetupConfig vector_setup_config(const PrecisionConfig& p, const Budgets& b, CullMode cull,
                                bool front_ccw) {
  const int v = 1 << p.max_viewport_bits;
  return make_setup_config(p, b, Rect{0, 0, v, v}, std::nullopt, cull, front_ccw);
}

float pixel_coord(std::int64_t k, int e) {
  return static_cast<float>(std::ldexp(static_cast<double>(k), -e));
}

WindowTriangle make_triangle(float x0, float y0, float x1, float y1, float x2, float y2, float z0,
                             float z1, float z2) {
  WindowTriangle t;
  t.v[0].x = x0, t.v[0].y = y0, t.v[0].z = z0;
  t.v[1].x = x1, t.v[1].y = y1, t.v[1].z = z1;
  t.v[2].x = x2, t.v[2].y = y2, t.v[2].z = z2;
  return t;
}

WindowTriangle random_triangle(std::uint64_t& s, const PrecisionConfig& p) {
  const int S = p.subpixel_bits;
  const int e = S + 3;  // finer than the snapping grid, so that snapping rounds
  const std::int64_t vp = std::int64_t(1) << p.max_viewport_bits;
  const std::int64_t gb = std::int64_t(1) << p.guard_band_bits;
  const std::int64_t lim = gb << e;
  auto fine = [&](std::int64_t lo_px, std::int64_t hi_px) {
    return std::clamp(uniform(s, lo_px << e, hi_px << e), -lim, lim);
  };
  std::array<std::int64_t, 3> kx{}, ky{};
  int ex = e;
  const int kind = int(uniform(s, 0, 9));
  if (kind <= 3) {  // small, around the viewport
    const std::int64_t cx = uniform(s, -8, vp + 8), cy = uniform(s, -8, vp + 8);
    const std::int64_t size = std::int64_t(1) << uniform(s, 0, 6);
    for (int i = 0; i < 3; ++i) {
      kx[i] = fine(cx - size, cx + size);
      ky[i] = fine(cy - size, cy + size);
    }
  } else if (kind <= 5) {  // viewport-sized
    for (int i = 0; i < 3; ++i) {
      kx[i] = fine(0, vp);
      ky[i] = fine(0, vp);
    }
  } else if (kind == 6) {  // anywhere in the guard band
    for (int i = 0; i < 3; ++i) {
      kx[i] = fine(-gb, gb);
      ky[i] = fine(-gb, gb);
    }
  } else if (kind == 7) {  // sliver: the third vertex within a few grid steps of the long edge
    kx[0] = fine(-64, vp + 64);
    ky[0] = fine(-64, vp + 64);
    kx[1] = std::clamp(kx[0] + uniform(s, -vp, vp) * (std::int64_t(1) << e), -lim, lim);
    ky[1] = std::clamp(ky[0] + uniform(s, -vp, vp) * (std::int64_t(1) << e), -lim, lim);
    const std::int64_t t = uniform(s, 1, 15);
    kx[2] = std::clamp(kx[0] + (kx[1] - kx[0]) * t / 16 + uniform(s, -32, 32), -lim, lim);
    ky[2] = std::clamp(ky[0] + (ky[1] - ky[0]) * t / 16 + uniform(s, -32, 32), -lim, lim);
  } else if (kind == 8) {  // vertices on pixel centres: edges through pixel centres (ties)
    ex = 1;
    const std::int64_t cx = uniform(s, 0, vp), cy = uniform(s, 0, vp);
    const std::int64_t size = std::int64_t(1) << uniform(s, 0, 5);
    for (int i = 0; i < 3; ++i) {
      kx[i] = 2 * std::clamp(cx + uniform(s, -size, size), -gb, gb - 1) + 1;
      ky[i] = 2 * std::clamp(cy + uniform(s, -size, size), -gb, gb - 1) + 1;
    }
    if (chance(s, 50)) ky[1] = ky[0];  // a horizontal edge
    if (chance(s, 50)) kx[2] = kx[0];  // a vertical edge
  } else {                             // vertices on the snapping grid itself (no rounding)
    ex = S;
    const std::int64_t cx = uniform(s, 0, vp), cy = uniform(s, 0, vp);
    const std::int64_t size = std::int64_t(1) << uniform(s, 0, 6);
    for (int i = 0; i < 3; ++i) {
      kx[i] = std::clamp(uniform(s, (cx - size) << S, (cx + size) << S), -(gb << S), gb << S);
      ky[i] = std::clamp(uniform(s, (cy - size) << S, (cy + size) << S), -(gb << S), gb << S);
    }
  }
  WindowTriangle t;
  for (int i = 0; i < 3; ++i) {
    t.v[i].x = pixel_coord(kx[i], ex);
    t.v[i].y = pixel_coord(ky[i], ex);
    const int zk = int(uniform(s, 0, 9));
    t.v[i].z = zk == 0 ? 0.0f : zk == 1 ? 1.0f : pixel_coord(uniform(s, 0, 1 << 24), 24);
  }
  return t;
}

SetupTriangle random_setup(std::uint64_t& s, const PrecisionConfig& p, const Budgets& b) {
  const SetupConfig cfg = vector_setup_config(p, b);
  SetupStats st;
  for (int tries = 0; tries < 1000; ++tries) {
    if (auto t = setup_triangle(cfg, random_triangle(s, p), st)) return *t;
  }
  throw std::runtime_error("vector generator: no random triangle survived setup");
}

}  // namespace detail

Unit::Unit(const PrecisionConfig& p, Layout layout)
    : precision_(p), budgets_(derive_budgets(p)), layout_(std::move(layout)) {}

std::vector<Values> Unit::generate(std::uint64_t seed, std::size_t count,
                                   std::size_t* num_directed) const {
  std::vector<Values> out = directed();
  if (out.size() > count) out.resize(count);
  if (num_directed) *num_directed = out.size();
  std::uint64_t state = seed;
  while (out.size() < count)
    out.push_back(random_one(state));
  return out;
}

namespace {

// The shortest command that regenerates a file: the precision keys that differ from the
// defaults, in precision_to_json order.
std::string canonical_command(const std::string& unit, std::size_t count, std::uint64_t seed,
                              const PrecisionConfig& p) {
  std::string cmd = "fxraster vectors --unit " + unit + " --count " + std::to_string(count) +
                    " --seed " + std::to_string(seed);
  const ordered_json d = precision_to_json(PrecisionConfig{}), j = precision_to_json(p);
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (d.contains(it.key()) && d[it.key()] == it.value()) continue;
    cmd += " --set precision." + it.key() + "=" +
           (it.value().is_string() ? it.value().get<std::string>() : it.value().dump());
  }
  return cmd;
}

}  // namespace

ordered_json Unit::sidecar(std::uint64_t seed, std::size_t count, std::size_t num_directed) const {
  ordered_json j;
  j["parameters"] = parameters();
  j["precision"] = precision_to_json(precision_);
  j["budgets"] = budgets_to_json(budgets_);
  j["generator"] = {{"seed", seed},
                    {"count", count},
                    {"directed", num_directed},
                    {"random", count - num_directed},
                    {"command", canonical_command(name(), count, seed, precision_)}};
  j["model_version"] = fxr::version();
  return j;
}

const std::vector<std::string>& unit_names() {
  static const std::vector<std::string> kNames{"setup", "coverage", "tile", "depth", "reciprocal"};
  return kNames;
}

std::unique_ptr<Unit> make_unit(const std::string& name, const PrecisionConfig& p) {
  derive_budgets(p);  // a ConfigError naming the key first
  if (name == "setup") return detail::make_setup_unit(p);
  if (name == "coverage") return detail::make_coverage_unit(p);
  if (name == "tile") return detail::make_tile_unit(p);
  if (name == "depth") return detail::make_depth_unit(p);
  if (name == "reciprocal") return detail::make_reciprocal_unit(p);
  std::string all;
  for (const std::string& n : unit_names())
    all += (all.empty() ? "" : ", ") + n;
  throw ConfigError("--unit", "unknown unit '" + name + "' (expected one of " + all + ")");
}

LoadedFile load_vector_file(const std::string& hex_path) {
  LoadedFile lf;
  lf.file = read_vector_file(hex_path);
  const std::string side = sidecar_path(hex_path);
  try {
    lf.unit = make_unit(lf.file.unit, lf.file.precision);
  } catch (const ConfigError& e) {
    throw VectorFileError(side, 0, e.what());
  }
  const Layout& want = lf.unit->layout();
  const Layout& got = lf.file.layout;
  if (!(want == got)) {
    for (std::size_t i = 0; i < std::max(want.size(), got.size()); ++i) {
      if (i >= want.size() || i >= got.size()) {
        throw VectorFileError(side, 0,
                              "fields: " + std::to_string(got.size()) + " listed, the " +
                                  lf.file.unit + " unit has " + std::to_string(want.size()));
      }
      const Field &a = want.fields()[i], &b = got.fields()[i];
      if (a.name != b.name || a.width != b.width || a.is_signed != b.is_signed || a.dir != b.dir) {
        throw VectorFileError(side, 0,
                              "fields[" + std::to_string(i) + "]: '" + b.name + "' (" +
                                  (b.is_signed ? "s" : "u") + std::to_string(b.width) +
                                  ") but the " + lf.file.unit + " unit for this precision has '" +
                                  a.name + "' (" + (a.is_signed ? "s" : "u") +
                                  std::to_string(a.width) + ")");
      }
    }
  }
  return lf;
}

long long check_vectors(const LoadedFile& f, Values* expect) {
  for (std::size_t i = 0; i < f.file.vectors.size(); ++i) {
    Values e = f.file.vectors[i];
    try {
      f.unit->evaluate(e);
    } catch (const std::invalid_argument& ex) {
      throw VectorFileError(f.file.path, int(i + 1), ex.what());
    }
    if (e != f.file.vectors[i]) {
      if (expect) *expect = e;
      return static_cast<long long>(i);
    }
  }
  return -1;
}

}  // namespace fxr::vectors
