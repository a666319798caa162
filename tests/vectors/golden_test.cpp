// The golden set in vectors/: (a) regenerating every file with its sidecar's seed and precision
// reproduces the .hex bit for bit and the sidecar except its model_version; (b) every vector's
// expected outputs agree with the independent oracles of vector_oracle.hpp (exact integer
// arithmetic from the definitions, no model code), so the vectors are right, not merely stable.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "fxr/common/version.hpp"
#include "fxr/vectors/units.hpp"
#include "vectors/vector_oracle.hpp"

namespace fxr::vectors {
namespace {

namespace fs = std::filesystem;
namespace o = fxr::test::oracle;
using i128 = o::i128;

// The golden files vectors/README.md promises.
const std::vector<std::string> kGolden = {"setup/setup_default.hex",
                                          "coverage/coverage_default.hex",
                                          "coverage/coverage_s4.hex",
                                          "tile/tile_default.hex",
                                          "depth/depth_d24.hex",
                                          "depth/depth_d16.hex",
                                          "depth/depth_d32f.hex",
                                          "reciprocal/reciprocal_default.hex",
                                          "reciprocal/reciprocal_small.hex"};

std::string golden(const std::string& rel) {
  return (fs::path(FXR_SOURCE_DIR) / "vectors" / rel).string();
}

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Field access by name.
struct View {
  const VectorFile& f;
  const Values& v;
  i128 operator[](const std::string& n) const { return v[f.layout.index(n)]; }
};

const nlohmann::ordered_json& budget(const VectorFile& f) {
  return f.sidecar["budgets"];
}
int bint(const VectorFile& f, const char* k) {
  return budget(f)[k].get<int>();
}

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, RegeneratesBitForBit) {
  const std::string hex = golden(GetParam());
  ASSERT_TRUE(fs::exists(hex)) << hex << " is missing: run scripts/gen-vectors.sh";
  const LoadedFile lf = load_vector_file(hex);
  std::size_t nd = 0;
  const std::vector<Values> v = lf.unit->generate(lf.file.seed, lf.file.vectors.size(), &nd);
  EXPECT_TRUE(hex_text(lf.unit->layout(), v) == slurp(hex))
      << hex << " differs from its regeneration";
  nlohmann::ordered_json side = lf.file.sidecar;
  side["model_version"] = fxr::version();  // the one member that names the commit
  const nlohmann::ordered_json regen =
      make_sidecar(lf.unit->layout(), lf.unit->sidecar(lf.file.seed, v.size(), nd), v.size());
  EXPECT_EQ(side.dump(2), regen.dump(2)) << sidecar_path(hex);
  EXPECT_EQ(slurp(sidecar_path(hex)).back(), '\n');
}

// -- oracles per unit ------------------------------------------------------------------------

void check_setup(const VectorFile& f, const Values& vals, std::size_t line) {
  const View v{f, vals};
  const auto& par = f.sidecar["parameters"];
  const int S = par["subpixel_bits"], V = par["max_viewport_bits"];
  const o::Tie tie = o::tie_from_name(par["tie_rule"]);
  std::array<i128, 3> x{v["x0"], v["x1"], v["x2"]}, y{v["y0"], v["y1"], v["y2"]};
  const i128 area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
  std::map<std::string, i128> want;
  for (std::size_t i = 0; i < f.layout.size(); ++i)
    if (f.layout.fields()[i].dir == Dir::Out) want[f.layout.fields()[i].name] = 0;
  const int cull = int(v["cull"]);
  const bool front = (area > 0) == (v["front_ccw"] != 0);
  if (area == 0) {
    want["zero_area"] = 1;
  } else if ((cull == 1 && !front) || (cull == 2 && front)) {
    want["culled"] = 1;
  } else {
    if (area < 0) {
      std::swap(x[1], x[2]);
      std::swap(y[1], y[2]);
    }
    const i128 half = i128(1) << S, unit = i128(2) << S;
    const i128 xmin = std::min({x[0], x[1], x[2]}), xmax = std::max({x[0], x[1], x[2]});
    const i128 ymin = std::min({y[0], y[1], y[2]}), ymax = std::max({y[0], y[1], y[2]});
    const i128 vp = i128(1) << V;
    const i128 bx0 = std::max<i128>(o::ceil_div(xmin - half, unit), 0);
    const i128 bx1 = std::min<i128>(o::floor_div(xmax - half, unit) + 1, vp);
    const i128 by0 = std::max<i128>(o::ceil_div(ymin - half, unit), 0);
    const i128 by1 = std::min<i128>(o::floor_div(ymax - half, unit) + 1, vp);
    if (bx1 <= bx0 || by1 <= by0) {
      want["outside"] = 1;
    } else {
      want["valid"] = 1;
      want["front_facing"] = front;
      want["swapped"] = area < 0;
      want["area2"] = area < 0 ? -area : area;
      for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        // The line through v_j and v_k, positive towards v_i: E(v_j) = E(v_k) = 0.
        const i128 a = y[j] - y[k], b = x[k] - x[j], c = x[j] * y[k] - x[k] * y[j];
        ASSERT_EQ(a * x[i] + b * y[i] + c, want["area2"]);
        const std::string n = std::to_string(i);
        want["a" + n] = a;
        want["b" + n] = b;
        want["c" + n] = c;
        want["bias" + n] = o::inclusive(tie, a, b) ? 0 : 1;
      }
      want["bbox_x0"] = bx0, want["bbox_x1"] = bx1, want["bbox_y0"] = by0, want["bbox_y1"] = by1;
    }
  }
  for (const auto& [name, value] : want)
    ASSERT_TRUE(v[name] == value) << f.path << ", line " << line << ": " << name << " is "
                                  << fxp::to_string(v[name]) << ", oracle "
                                  << fxp::to_string(value);
}

std::array<o::Edge, 3> edges(const View& v) {
  std::array<o::Edge, 3> e;
  for (int i = 0; i < 3; ++i) {
    const std::string n = std::to_string(i);
    e[i] = {v["a" + n], v["b" + n], v["c" + n], v["bias" + n]};
  }
  return e;
}

void check_coverage(const VectorFile& f, const Values& vals, std::size_t line) {
  const View v{f, vals};
  const int S = f.sidecar["parameters"]["subpixel_bits"];
  const int We = bint(f, "edge_value_bits");
  const auto e = edges(v);
  int mask = 0;
  for (int bit = 0; bit < 4; ++bit) {
    const i128 x = o::centre(v["qx"] + (bit & 1), S), y = o::centre(v["qy"] + (bit >> 1), S);
    bool in = true;
    for (const o::Edge& ed : e) {
      // The edge value and E - bias fit the budget's width (what an RTL datapath holds).
      ASSERT_TRUE(fxp::fits(ed.at(x, y), We, true) && fxp::fits(ed.at(x, y) - ed.bias, We, true))
          << f.path << ", line " << line;
      in = in && ed.inside(x, y);
    }
    if (in) mask |= 1 << bit;
  }
  ASSERT_EQ(v["qx"] % 2, 0);
  ASSERT_EQ(v["qy"] % 2, 0);
  ASSERT_TRUE(v["mask"] == mask) << f.path << ", line " << line << ": mask "
                                 << fxp::to_string(v["mask"]) << ", oracle " << mask;
}

void check_tile(const VectorFile& f, const Values& vals, std::size_t line) {
  const View v{f, vals};
  const int S = f.sidecar["parameters"]["subpixel_bits"];
  const auto e = edges(v);
  const i128 T = i128(1) << int(v["log2_size"]), tx = v["tx"], ty = v["ty"];
  ASSERT_EQ(tx % T, 0);
  ASSERT_EQ(ty % T, 0);
  const std::array<std::array<i128, 2>, 4> c{
      {{tx, ty}, {tx + T - 1, ty}, {tx, ty + T - 1}, {tx + T - 1, ty + T - 1}}};
  bool reject = false, accept = true;
  for (const o::Edge& ed : e) {
    bool any_in = false;
    for (const auto& p : c) {
      const bool in = ed.inside(o::centre(p[0], S), o::centre(p[1], S));
      any_in = any_in || in;
      accept = accept && in;
    }
    reject = reject || !any_in;
  }
  const int cls = reject ? 0 : accept ? 2 : 1;
  ASSERT_TRUE(v["class"] == cls) << f.path << ", line " << line;
  // The classes are sound for every pixel of the tile (small tiles: brute force).
  if (T <= 16) {
    int covered = 0;
    for (i128 py = ty; py < ty + T; ++py)
      for (i128 px = tx; px < tx + T; ++px) {
        bool in = true;
        for (const o::Edge& ed : e)
          in = in && ed.inside(o::centre(px, S), o::centre(py, S));
        covered += in;
      }
    if (cls == 0) {
      ASSERT_EQ(covered, 0) << f.path << ", line " << line;
    }
    if (cls == 2) {
      ASSERT_EQ(covered, T * T) << f.path << ", line " << line;
    }
  }
}

void check_depth(const VectorFile& f, const Values& vals, std::size_t line) {
  const View v{f, vals};
  const auto& par = f.sidecar["parameters"];
  const int S = par["subpixel_bits"], P = par["depth_plane_frac"], N = par["stored_bits"];
  const int ZF = par["depth_vertex_frac_bits"], eval_bits = par["eval_bits"];
  const std::string fmt = par["depth_format"], rnd = par["depth_rounding"];
  const i128 dx = o::centre(v["px"], S) - v["x_ref"], dy = o::centre(v["py"], S) - v["y_ref"];
  const i128 tx = v["dzdx"] * dx, ty = v["dzdy"] * dy;
  const i128 zp = v["z0"] + tx + ty;
  for (const i128 t : {dx, dy, tx, ty, v["z0"] + tx, zp})
    ASSERT_TRUE(fxp::fits(t, eval_bits, true)) << f.path << ", line " << line;
  ASSERT_TRUE(v["zmin"] <= v["zmax"]);
  const i128 zc = std::clamp(zp, v["zmin"], v["zmax"]);
  std::uint32_t z = 0;
  if (fmt == "d32f") {
    z = std::min<std::uint32_t>(o::f32_bits(zc, ZF + P), 0x3f800000u);
  } else {
    const i128 max = (i128(1) << N) - 1;
    z = std::uint32_t(std::clamp<i128>(o::round_shift_even(zc, P, rnd == "rnd_conv"), 0, max));
  }
  const std::uint32_t stored = std::uint32_t(v["stored"]);
  const bool pass = o::depth_compare(int(v["func"]), z, stored);
  const std::uint32_t next = pass && v["write"] != 0 ? z : stored;
  ASSERT_TRUE(v["z"] == z) << f.path << ", line " << line << ": z " << fxp::to_string(v["z"])
                           << ", oracle " << z;
  ASSERT_TRUE(v["pass"] == pass) << f.path << ", line " << line;
  ASSERT_TRUE(v["new_stored"] == next) << f.path << ", line " << line;
}

// docs/interp.md: |r - 2^(M+R)/m| <= B_k * 2^R + 1/2 with B_0 = 2^-(T+1) + 2^-W,
// B_{j+1} = B_j^2 + (3 + B_j) * 2^-(W+1), W = R + 2; and r in [2^(R-1), 2^R].
void check_reciprocal(const VectorFile& f, const Values& vals, std::size_t line) {
  const View v{f, vals};
  const auto& par = f.sidecar["parameters"];
  const int M = par["input_bits"], T = par["table_bits"], k = par["iterations"];
  const int R = par["output_bits"], W = R + 2;
  const i128 m = v["m"], r = v["r"];
  ASSERT_TRUE(m >= (i128(1) << M) && m < (i128(2) << M));
  ASSERT_TRUE(r >= (i128(1) << (R - 1)) && r <= (i128(1) << R)) << f.path << ", line " << line;
  long double B = std::ldexp(1.0L, -(T + 1)) + std::ldexp(1.0L, -W);
  for (int j = 0; j < k; ++j)
    B = B * B + (3 + B) * std::ldexp(1.0L, -(W + 1));
  // |r*m - 2^(M+R)| / m, exact numerator (< 2^82).
  const i128 num = r * m - (i128(1) << (M + R));
  const long double err =
      static_cast<long double>(num < 0 ? -num : num) / static_cast<long double>(m);
  ASSERT_LE(err, B * std::ldexp(1.0L, R) + 0.5L + 1e-9L) << f.path << ", line " << line;
  // Powers of two within the bound land exactly: m = 2^M gives 2^R when the bound is below 1.
  if (m == (i128(1) << M) && B * std::ldexp(1.0L, R) + 0.5L < 1.0L) {
    ASSERT_TRUE(r == (i128(1) << R));
  }
}

void check_any(const VectorFile& f, const Values& v, std::size_t line) {
  if (f.unit == "setup") {
    check_setup(f, v, line);
  } else if (f.unit == "coverage") {
    check_coverage(f, v, line);
  } else if (f.unit == "tile") {
    check_tile(f, v, line);
  } else if (f.unit == "depth") {
    check_depth(f, v, line);
  } else if (f.unit == "reciprocal") {
    check_reciprocal(f, v, line);
  } else {
    FAIL() << "no oracle for unit " << f.unit;
  }
}

TEST_P(Golden, AgreesWithTheOracle) {
  const std::string hex = golden(GetParam());
  ASSERT_TRUE(fs::exists(hex)) << hex;
  const VectorFile f = read_vector_file(hex);
  ASSERT_GT(f.vectors.size(), 0u);
  for (std::size_t i = 0; i < f.vectors.size(); ++i) {
    const std::size_t line = i + 1;
    check_any(f, f.vectors[i], line);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

// What the directed and random parts of each set are meant to contain is there.
TEST_P(Golden, CoversItsHardCases) {
  const VectorFile f = read_vector_file(golden(GetParam()));
  std::map<std::string, std::map<i128, int>> seen;  // field -> value -> count
  for (const Values& v : f.vectors)
    for (std::size_t i = 0; i < f.layout.size(); ++i)
      if (f.layout.fields()[i].dir == Dir::Out || f.layout.fields()[i].width <= 3)
        ++seen[f.layout.fields()[i].name][v[i]];
  if (f.unit == "coverage") {
    EXPECT_EQ(seen["mask"].size(), 16u) << "every mask value appears";
    // Ties: some pixel centre exactly on an edge, covered with bias 0 and not with bias 1.
    const int S = f.sidecar["parameters"]["subpixel_bits"];
    int ties0 = 0, ties1 = 0;
    for (const Values& vals : f.vectors) {
      const View v{f, vals};
      for (const o::Edge& e : edges(v))
        for (int bit = 0; bit < 4; ++bit)
          if (e.at(o::centre(v["qx"] + (bit & 1), S), o::centre(v["qy"] + (bit >> 1), S)) == 0)
            ++(e.bias == 0 ? ties0 : ties1);
    }
    EXPECT_GT(ties0, 20);
    EXPECT_GT(ties1, 20);
  } else if (f.unit == "tile") {
    EXPECT_EQ(seen["class"].size(), 3u);
  } else if (f.unit == "depth") {
    EXPECT_EQ(seen["func"].size(), 8u);
    EXPECT_EQ(seen["pass"].size(), 2u);
    EXPECT_GT(seen["z"][0], 0) << "depth 0";
    const std::uint32_t max = f.sidecar["parameters"]["stored_max"];
    EXPECT_GT(seen["z"][max], 0) << "depth 1";
  } else if (f.unit == "setup") {
    for (const char* flag : {"valid", "zero_area", "culled", "outside", "swapped", "front_facing"})
      EXPECT_GT(seen[flag][1], 0) << flag;
  } else if (f.unit == "reciprocal") {
    const int M = f.sidecar["parameters"]["input_bits"];
    bool lo = false, hi = false;
    for (const Values& v : f.vectors) {
      lo = lo || v[0] == (i128(1) << M);
      hi = hi || v[0] == (i128(2) << M) - 1;
    }
    EXPECT_TRUE(lo && hi) << "minimum and maximum input";
  }
}

// The generator and the units for other configurations (not in the golden set): every unit's
// vectors agree with the oracle too, and regeneration is deterministic.
TEST(GeneratedSets, AgreeWithTheOracleAcrossConfigs) {
  const std::vector<std::vector<std::string>> configs = {
      {"precision.subpixel_bits=0"},
      {"precision.subpixel_bits=16"},
      {"precision.subpixel_bits=2", "precision.tie_rule=top_left_yup",
       "precision.depth_rounding=trn", "precision.max_viewport_bits=8",
       "precision.guard_band_bits=9"},
      {"precision.tie_rule=bottom_right", "precision.depth_format=d32f",
       "precision.recip_iterations=0", "precision.recip_table_bits=4"},
      {"precision.tie_rule=all_exclusive", "precision.recip_iterations=2",
       "precision.recip_input_bits=12", "precision.recip_output_bits=10",
       "precision.tile_levels=[32,8,2]"},
      {"precision.tie_rule=all_inclusive", "precision.depth_format=d16",
       "precision.depth_vertex_frac_bits=16", "precision.depth_plane_guard_bits=1"},
  };
  for (const auto& sets : configs) {
    const PrecisionConfig p = precision_from_sets(sets);
    for (const std::string& unit : unit_names()) {
      const auto u = make_unit(unit, p);
      VectorFile f;
      f.path = unit + " [" + sets.front() + "...]";
      f.unit = unit;
      f.layout = u->layout();
      std::size_t nd = 0;
      f.vectors = u->generate(99, 300, &nd);
      f.sidecar = make_sidecar(u->layout(), u->sidecar(99, 300, nd), 300);
      ASSERT_EQ(u->generate(99, 300), f.vectors) << f.path;
      for (std::size_t i = 0; i < f.vectors.size(); ++i) {
        ASSERT_NO_THROW(pack(f.layout, f.vectors[i])) << f.path;
        check_any(f, f.vectors[i], i + 1);
        if (::testing::Test::HasFatalFailure()) return;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Files, Golden, ::testing::ValuesIn(kGolden),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = fs::path(i.param).stem().string();
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace
}  // namespace fxr::vectors
