// The vector units against exact arithmetic beyond the golden files: the depth unit's stored
// depth of planes from setup against the exact rational plane through the snapped vertices
// (correctly rounded, within the model's documented 1 LSB), the domain checks of every unit,
// and the typed views.
#include <gtest/gtest.h>

#include <random>

#include "common/seed.hpp"
#include "fxr/depth/depth.hpp"
#include "fxr/vectors/units.hpp"
#include "vectors/vector_oracle.hpp"

namespace fxr::vectors {
namespace {

namespace o = fxr::test::oracle;
using i128 = o::i128;

// D16 / D24: a random small triangle with depths k / 2^24 (exact in u0.32), set up by the model;
// at every pixel centre inside it the unit's depth is within 1 LSB of the correctly rounded
// exact plane scale * sum(E_i * zv_i) / (area2 * 2^ZF), and most are exact.
void depth_against_exact_plane(DepthFormat fmt) {
  PrecisionConfig p;
  p.depth_format = fmt;
  const Budgets b = derive_budgets(p);
  const SetupConfig cfg = make_setup_config(p, b, Rect{0, 0, 4096, 4096});
  std::mt19937_64 rng(fxr::test::test_seed(fmt == DepthFormat::D16 ? 16 : 24));
  std::uniform_int_distribution<int> pos(0, 64 << 8), zk(0, 1 << 24);
  const int S = p.subpixel_bits, ZF = p.depth_vertex_frac_bits;
  const i128 scale = (i128(1) << (fmt == DepthFormat::D16 ? 16 : 24)) - 1;
  long samples = 0, exact = 0;
  for (int tri = 0; tri < 200; ++tri) {
    WindowTriangle w;
    std::array<std::int64_t, 3> zq{};
    for (int i = 0; i < 3; ++i) {
      w.v[i].x = float(100 + pos(rng) / 256.0);
      w.v[i].y = float(100 + pos(rng) / 256.0);
      const int k = zk(rng);
      w.v[i].z = float(k) / float(1 << 24);  // exact
      zq[i] = std::int64_t(k) << (ZF - 24);  // the same depth as u0.ZF
    }
    SetupStats st;
    const auto t = setup_triangle(cfg, w, st);
    if (!t) continue;
    // Setup reorders the vertices counter-clockwise; find each one's depth by position.
    std::array<i128, 3> zv{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (snap_coordinate(w.v[j].x, S, p.snap_rounding) == t->x[i] &&
            snap_coordinate(w.v[j].y, S, p.snap_rounding) == t->y[i])
          zv[i] = zq[j];
    for (int py = t->bbox.y0; py < t->bbox.y1; ++py) {
      for (int px = t->bbox.x0; px < t->bbox.x1; ++px) {
        const i128 x = o::centre(px, S), y = o::centre(py, S);
        i128 sum = 0;
        bool inside = true;
        for (int i = 0; i < 3; ++i) {
          const int j = (i + 1) % 3, k = (i + 2) % 3;
          const i128 e =
              (i128(t->x[k]) - t->x[j]) * (y - t->y[j]) - (i128(t->y[k]) - t->y[j]) * (x - t->x[j]);
          inside = inside && e >= 0;
          sum += e * zv[i];
        }
        if (!inside) continue;
        const i128 want = o::round_rational_even(scale * sum, i128(t->area2) << ZF);
        DepthIn in;
        in.plane = t->depth;
        in.px = px;
        in.py = py;
        in.func = DepthFunc::Always;
        const DepthOut out = depth_model(p, b, in);
        const i128 d = i128(out.z) - want;
        ASSERT_LE(d < 0 ? -d : d, 1) << "triangle " << tri << " pixel " << px << "," << py;
        ++samples;
        exact += d == 0;
      }
    }
  }
  std::printf("[depth-exact] %s: %ld samples, %ld exact (%.4f%%), rest within 1 LSB\n",
              fxr::name(fmt), samples, exact, 100.0 * double(exact) / double(samples));
  EXPECT_GT(samples, 1000);
  EXPECT_GT(exact, samples * 99 / 100);
}

TEST(VectorUnits, DepthD24WithinOneLsbOfTheExactPlane) {
  depth_against_exact_plane(DepthFormat::D24);
}
TEST(VectorUnits, DepthD16WithinOneLsbOfTheExactPlane) {
  depth_against_exact_plane(DepthFormat::D16);
}

TEST(VectorUnits, RefuseInputsOutsideTheirDomain) {
  const PrecisionConfig p;
  const Budgets b = derive_budgets(p);
  CoverageIn c;
  c.qx = 1;  // odd
  EXPECT_THROW(coverage_model(p, c), std::invalid_argument);
  c.qx = 4095;  // the quad's second column would be outside
  EXPECT_THROW(coverage_model(p, c), std::invalid_argument);
  c.qx = 4094;
  EXPECT_EQ(coverage_model(p, c), 0xF);  // a = b = c = 0, bias 0: inside everywhere
  c.edge[1].bias = 2;
  EXPECT_THROW(coverage_model(p, c), std::invalid_argument);
  c.edge[1].bias = 1;
  EXPECT_EQ(coverage_model(p, c), 0x0);
  c.edge[1] = EdgeEq{std::int64_t(1) << 40, 0, 0, 0};  // E leaves the 48-bit budget
  EXPECT_THROW(coverage_model(p, c), std::invalid_argument);

  TileIn t;
  t.log2_size = 7;  // 128 > first level 64
  EXPECT_THROW(tile_model(p, t), std::invalid_argument);
  t.log2_size = 2;
  t.tx = 2;  // not aligned to 4
  EXPECT_THROW(tile_model(p, t), std::invalid_argument);
  t.tx = 4092;
  EXPECT_EQ(tile_model(p, t), TileClass::Accept);

  DepthIn d;
  d.plane.frac = b.depth_plane_frac;
  d.px = 4096;
  EXPECT_THROW(depth_model(p, b, d), std::invalid_argument);
  d.px = 0;
  d.plane.zmin = 2;
  d.plane.zmax = 1;
  EXPECT_THROW(depth_model(p, b, d), std::invalid_argument);
  d.plane.zmin = 0;
  d.plane.frac = 3;
  EXPECT_THROW(depth_model(p, b, d), std::invalid_argument);

  const Reciprocal r(recip_config(p));
  EXPECT_THROW(reciprocal_model(r, (1u << 24) - 1), std::invalid_argument);
  EXPECT_THROW(reciprocal_model(r, 1u << 25), std::invalid_argument);
  // 1/1.0 within the bound B_1 * 2^R + 1/2 (~64.5 ulp; docs/interp.md), from below.
  EXPECT_LE(reciprocal_model(r, 1u << 24), 1u << 24);
  EXPECT_GE(reciprocal_model(r, 1u << 24), (1u << 24) - 64);

  SetupIn s;
  s.x = {1, 0, 0};  // odd: not a snapped coordinate
  EXPECT_THROW(setup_model(p, b, s), std::invalid_argument);
  s.x = {std::int64_t(1) << 23, 0, 0};  // beyond the guard band 2^(g+S+1) = 2^22
  EXPECT_THROW(setup_model(p, b, s), std::invalid_argument);
}

// The depth function codes of the file are the DepthFunc enum order, and write gates the update.
TEST(VectorUnits, DepthFunctionCodes) {
  const PrecisionConfig p;
  const Budgets b = derive_budgets(p);
  DepthIn d;
  d.plane.frac = b.depth_plane_frac;
  d.plane.z0 = d.plane.zmin = d.plane.zmax = i128(100) << b.depth_plane_frac;  // z = 100
  for (int f = 0; f < 8; ++f) {
    for (const std::uint32_t stored : {99u, 100u, 101u}) {
      for (const bool wr : {false, true}) {
        d.func = static_cast<DepthFunc>(f);
        d.stored = stored;
        d.write = wr;
        const DepthOut out = depth_model(p, b, d);
        EXPECT_EQ(out.z, 100u);
        EXPECT_EQ(out.pass, o::depth_compare(f, 100, stored)) << f << " " << stored;
        EXPECT_EQ(out.new_stored, out.pass && wr ? 100u : stored);
      }
    }
  }
}

// Setup: the reasons a triangle is dropped, by hand.
TEST(VectorUnits, SetupFlagsByHand) {
  const PrecisionConfig p;  // S = 8: one pixel is 512 internal units
  const Budgets b = derive_budgets(p);
  SetupIn s;
  s.x = {0, 5120, 0};
  s.y = {0, 0, 5120};  // ccw, 10 px legs from the origin
  SetupOut o1 = setup_model(p, b, s);
  EXPECT_TRUE(o1.valid);
  EXPECT_FALSE(o1.swapped);
  EXPECT_TRUE(o1.front_facing);
  EXPECT_EQ(o1.area2, 5120 * 5120);
  EXPECT_EQ(o1.bbox.x0, 0);
  EXPECT_EQ(o1.bbox.x1, 10);  // centres 0.5 .. 9.5 lie in [0, 10]
  s.cull = CullMode::Front;
  EXPECT_TRUE(setup_model(p, b, s).culled);
  std::swap(s.x[1], s.x[2]);
  std::swap(s.y[1], s.y[2]);  // clockwise: back-facing, survives front culling, swapped
  const SetupOut o2 = setup_model(p, b, s);
  EXPECT_TRUE(o2.valid && o2.swapped && !o2.front_facing);
  s.y = {0, 0, 0};
  EXPECT_TRUE(setup_model(p, b, s).zero_area);
  s.cull = CullMode::None;
  s.x = {-5120, -2560, -5120};
  s.y = {0, 0, 2560};
  EXPECT_TRUE(setup_model(p, b, s).outside);
}

}  // namespace
}  // namespace fxr::vectors
