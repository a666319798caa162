// Lockstep cosimulation of the RTL reference units against the C++ blocks (docs/rtl.md): every
// transaction through both, each output compared; random input gaps and output stalls; the
// measured latency and throughput checked against fxr/timing/unit_timing.hpp.
//
// FXR_COSIM_FST=DIR writes, on a failure, an FST waveform of the cycles around the first mismatch
// to DIR/<test>.fst. FXR_SEED pins the seed (tests/common/seed.hpp).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "Vfxr_coverage.h"
#include "Vfxr_coverage_s4.h"
#include "Vfxr_depth_d16.h"
#include "Vfxr_depth_d16_trn.h"
#include "Vfxr_depth_d24.h"
#include "Vfxr_depth_d32f.h"
#include "Vfxr_recip.h"
#include "Vfxr_recip_small.h"
#include "Vfxr_tile.h"
#include "common/seed.hpp"
#include "lockstep.hpp"
#include "units.hpp"

namespace fxr::rtl {
namespace {

using Coverage = CoverageUnit<Vfxr_coverage, params::coverage>;
using CoverageS4 = CoverageUnit<Vfxr_coverage_s4, params::coverage_s4>;
using Tile = TileUnit<Vfxr_tile, params::tile>;
using DepthD16Rne = DepthUnit<Vfxr_depth_d16, params::depth_d16>;
using DepthD24 = DepthUnit<Vfxr_depth_d24, params::depth_d24>;
using DepthD16 = DepthUnit<Vfxr_depth_d16_trn, params::depth_d16_trn>;
using DepthD32F = DepthUnit<Vfxr_depth_d32f, params::depth_d32f>;
using Recip = RecipUnit<Vfxr_recip, params::recip>;
using RecipSmall = RecipUnit<Vfxr_recip_small, params::recip_small>;

std::string fst_for_test() {
  const char* dir = std::getenv("FXR_COSIM_FST");
  if (!dir) return "";
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string(dir) + "/" + info->test_suite_name() + "." + info->name() + ".fst";
}

// Random handshakes, then a run without gaps or stalls for latency and throughput.
template <class U>
void lockstep(const U& unit, const std::vector<typename U::In>& txns, std::uint64_t seed) {
  LockstepOptions opt;
  opt.seed = seed;
  opt.gap_percent = 30;
  opt.stall_percent = 30;
  opt.fst_path = fst_for_test();
  const LockstepResult r = run_lockstep(unit, txns, opt);
  EXPECT_TRUE(r.ok()) << describe(r);
  EXPECT_EQ(r.received, txns.size());
  EXPECT_GE(r.latency_min, U::timing().latency) << describe(r);

  LockstepOptions full;  // no gaps, no stalls
  full.seed = seed;
  const LockstepResult f = run_lockstep(unit, txns, full);
  EXPECT_TRUE(f.ok()) << describe(f);
  EXPECT_EQ(f.latency_min, U::timing().latency) << describe(f);
  EXPECT_EQ(f.latency_max, U::timing().latency) << describe(f);
  EXPECT_EQ(int(f.max_accept_gap), U::timing().initiation_interval) << describe(f);
  // N transactions leave in N + latency cycles: one per cycle.
  EXPECT_EQ(f.cycles, txns.size() + std::uint64_t(U::timing().latency)) << describe(f);
  std::printf("[cosim] %zu transactions: %s\n", txns.size(), describe(r).c_str());
}

TEST(Lockstep, CoverageDefault) {
  std::mt19937_64 rng(test::test_seed(1));
  const PrecisionConfig p = coverage_precision(params::coverage::S);
  const Budgets b = derive_budgets(p);
  ASSERT_EQ(b.edge_coef_bits, params::coverage::CW);
  ASSERT_EQ(b.edge_value_bits, params::coverage::EW);
  ASSERT_EQ(p.max_viewport_bits, params::coverage::PW);
  const auto txns = random_coverage(rng, 20000, p);
  // The random set is not trivial: partial quads are common, and so are empty and full ones.
  int partial = 0, empty = 0, full = 0;
  for (const auto& t : txns) {
    const int m = coverage_model(t, p.subpixel_bits).mask;
    partial += m != 0 && m != 15;
    empty += m == 0;
    full += m == 15;
  }
  EXPECT_GT(partial, 2000);
  EXPECT_GT(empty, 2000);
  EXPECT_GT(full, 2000);
  lockstep(Coverage{}, txns, rng());
}

TEST(Lockstep, CoverageSubpixel4) {
  std::mt19937_64 rng(test::test_seed(7));
  const PrecisionConfig p = coverage_precision(params::coverage_s4::S);
  const Budgets b = derive_budgets(p);
  ASSERT_EQ(b.edge_coef_bits, params::coverage_s4::CW);
  ASSERT_EQ(b.edge_value_bits, params::coverage_s4::EW);
  lockstep(CoverageS4{}, random_coverage(rng, 5000, p), rng());
}

// The port widths driven to their limits: a, b, c anywhere in their signed ranges (their extremes
// included) and quads at the ends of the viewport. The C++ block (covers) evaluates in 128 bits;
// the RTL's internal width holds every such E exactly.
TEST(Lockstep, CoverageWidthLimits) {
  std::mt19937_64 rng(test::test_seed(8));
  using P = params::coverage;
  const std::int64_t amax = (std::int64_t(1) << (P::CW - 1)) - 1;
  const std::int64_t cmax = (std::int64_t(1) << (P::EW - 1)) - 1;
  std::uniform_int_distribution<std::int64_t> a(-amax - 1, amax), c(-cmax - 1, cmax);
  std::uniform_int_distribution<int> q(0, (1 << (P::PW - 1)) - 1), pick(0, 3);
  std::vector<CoverageIn> txns(20000);
  for (auto& t : txns) {
    for (auto& e : t.edge) {
      auto ext = [&](std::int64_t m, std::int64_t v) {
        return pick(rng) == 0 ? m : pick(rng) == 0 ? -m - 1 : v;
      };
      e = {ext(amax, a(rng)), ext(amax, a(rng)), ext(cmax, c(rng)), std::int64_t(pick(rng) & 1)};
    }
    t.qx = pick(rng) == 0 ? (1 << P::PW) - 2 : 2 * q(rng);
    t.qy = pick(rng) == 0 ? (1 << P::PW) - 2 : 2 * q(rng);
  }
  lockstep(Coverage{}, txns, rng());
}

// An independent oracle of the tile class: the rasterizer's 128-bit per-sample test covers() at
// the tile's four corner pixel centres, one edge at a time (vectors/README.md's definition).
int tile_oracle(const TileIn& t, int S) {
  const int T = 1 << t.log2_size;
  const int cx[4] = {t.tx, t.tx + T - 1, t.tx, t.tx + T - 1};
  const int cy[4] = {t.ty, t.ty, t.ty + T - 1, t.ty + T - 1};
  bool all = true;
  for (int i = 0; i < 3; ++i) {
    SetupTriangle one;  // edge i alone: the other two include every sample (0x + 0y + 0 >= 0)
    one.edge[i] = t.edge[i];
    one.bbox = Rect{0, 0, 1 << 17, 1 << 17};  // no bounding box: any corner of a port value
    bool any = false;
    for (int k = 0; k < 4; ++k) {
      const bool in = covers(one, cx[k], cy[k], S);
      any = any || in;
      all = all && in;
    }
    if (!any) return 0;
  }
  return all ? 2 : 1;
}

TEST(Lockstep, TileDefault) {
  std::mt19937_64 rng(test::test_seed(21));
  const PrecisionConfig p = coverage_precision(params::tile::S);
  const Budgets b = derive_budgets(p);
  ASSERT_EQ(b.edge_coef_bits, params::tile::CW);
  ASSERT_EQ(b.edge_value_bits, params::tile::EW);
  ASSERT_EQ(p.max_viewport_bits, params::tile::PW);
  ASSERT_GE(1 << ((1 << params::tile::LW) - 1), p.tile_levels.front());  // log2_size's width
  const auto txns = random_tile(rng, 20000, p);
  // The C++ block against the oracle, and all three classes common.
  int count[3] = {0, 0, 0};
  for (const auto& t : txns) {
    const int c = tile_model(t, p.subpixel_bits).cls;
    ASSERT_EQ(c, tile_oracle(t, p.subpixel_bits)) << str(t);
    ++count[c];
  }
  std::printf("[cosim] reject %d, partial %d, accept %d\n", count[0], count[1], count[2]);
  EXPECT_GT(count[0], 2000);
  EXPECT_GT(count[1], 2000);
  EXPECT_GT(count[2], 2000);
  lockstep(Tile{}, txns, rng());
}

// The port widths driven to their limits: a, b, c anywhere in their signed ranges (extremes
// included), any tile position (aligned or not) and any log2_size of the port, 0 and 15 included.
// At these widths tile_class's int64 arithmetic is still exact (|a·x| < 2^46, |a·ext| < 2^49), and
// so is the RTL's internal width.
TEST(Lockstep, TileWidthLimits) {
  std::mt19937_64 rng(test::test_seed(22));
  using P = params::tile;
  const std::int64_t amax = (std::int64_t(1) << (P::CW - 1)) - 1;
  const std::int64_t cmax = (std::int64_t(1) << (P::EW - 1)) - 1;
  std::uniform_int_distribution<std::int64_t> a(-amax - 1, amax), c(-cmax - 1, cmax);
  std::uniform_int_distribution<int> q(0, (1 << P::PW) - 1), pick(0, 3), l(0, (1 << P::LW) - 1);
  std::vector<TileIn> txns(20000);
  for (auto& t : txns) {
    for (auto& e : t.edge) {
      auto ext = [&](std::int64_t m, std::int64_t v) {
        return pick(rng) == 0 ? m : pick(rng) == 0 ? -m - 1 : v;
      };
      e = {ext(amax, a(rng)), ext(amax, a(rng)), ext(cmax, c(rng)), std::int64_t(pick(rng) & 1)};
    }
    t.tx = pick(rng) == 0 ? (1 << P::PW) - 1 : q(rng);
    t.ty = pick(rng) == 0 ? (1 << P::PW) - 1 : q(rng);
    t.log2_size = pick(rng) == 0 ? (pick(rng) & 1) * ((1 << P::LW) - 1) : l(rng);
    ASSERT_EQ(tile_model(t, P::S).cls, tile_oracle(t, P::S)) << str(t);
  }
  lockstep(Tile{}, txns, rng());
}

TEST(Lockstep, DepthD24RndConv) {
  std::mt19937_64 rng(test::test_seed(2));
  const PrecisionConfig p = depth_precision(params::depth_d24::S, 24, true);
  const Budgets b = derive_budgets(p);
  ASSERT_EQ(b.depth_plane_frac, params::depth_d24::P);
  ASSERT_EQ(b.depth_coef_bits, params::depth_d24::DW);
  ASSERT_EQ(b.coord_bits, params::depth_d24::XW);
  ASSERT_EQ(b.depth_out_bits + b.depth_plane_frac + 1, params::depth_d24::ZW);
  const auto txns = random_depth(rng, 20000, p);
  int pass = 0;
  const DepthConfig dc = make_depth_config(p);
  for (const auto& t : txns)
    pass += depth_model(t, dc, 8).pass;
  EXPECT_GT(pass, 4000);  // both outcomes common
  EXPECT_LT(pass, 16000);
  lockstep(DepthD24{}, txns, rng());
}

TEST(Lockstep, DepthD16RndConv) {
  std::mt19937_64 rng(test::test_seed(9));
  const PrecisionConfig p = depth_precision(params::depth_d16::S, 16, true);
  ASSERT_EQ(derive_budgets(p).depth_coef_bits, params::depth_d16::DW);
  lockstep(DepthD16Rne{}, random_depth(rng, 5000, p), rng());
}

// The port widths at their limits: slopes, reference vertex, z0 and the clamp range anywhere in
// their ranges (extremes included), pixels anywhere in the viewport. The C++ block evaluates the
// plane in 128 bits (these never leave them: |dzdx * dx| < 2^(75 + 27)).
TEST(Lockstep, DepthWidthLimits) {
  std::mt19937_64 rng(test::test_seed(10));
  using P = params::depth_d24;
  const fxp::i128 dmax = (fxp::i128(1) << (P::DW - 1)) - 1;
  const std::int64_t xmax = (std::int64_t(1) << (P::XW - 1)) - 1;
  const std::int64_t zmax = (std::int64_t(1) << P::ZW) - 1;
  std::uniform_int_distribution<std::int64_t> d64(INT64_MIN, INT64_MAX), x(-xmax - 1, xmax),
      z(0, zmax);
  std::uniform_int_distribution<int> pix(0, (1 << P::PW) - 1), pick(0, 3), func(0, 7);
  std::uniform_int_distribution<std::uint32_t> st(0, (1u << P::N) - 1);
  auto slope = [&] {
    const int k = pick(rng);
    if (k == 0) return dmax;
    if (k == 1) return -dmax - 1;
    fxp::i128 v = (fxp::i128(d64(rng)) << 64) | fxp::i128(std::uint64_t(d64(rng)));
    return v >> (128 - P::DW);  // uniform in the signed DW-bit range
  };
  std::vector<DepthIn> txns(20000);
  for (auto& t : txns) {
    t.plane.dzdx = slope();
    t.plane.dzdy = slope();
    t.plane.x_ref = pick(rng) == 0 ? -xmax - 1 : x(rng);
    t.plane.y_ref = pick(rng) == 0 ? xmax : x(rng);
    t.plane.z0 = pick(rng) == 0 ? zmax : z(rng);
    std::int64_t lo = z(rng), hi = pick(rng) == 0 ? zmax : z(rng);
    if (lo > hi) std::swap(lo, hi);
    t.plane.zmin = lo;
    t.plane.zmax = hi;
    t.plane.frac = P::P;
    t.px = pix(rng);
    t.py = pix(rng);
    t.stored = st(rng);
    t.func = DepthFunc(func(rng));
    t.write = pick(rng) & 1;
  }
  lockstep(DepthD24{}, txns, rng());
}

TEST(Lockstep, DepthD16Trn) {
  std::mt19937_64 rng(test::test_seed(3));
  const PrecisionConfig p = depth_precision(params::depth_d16_trn::S, 16, false);
  const Budgets b = derive_budgets(p);
  ASSERT_EQ(b.depth_plane_frac, params::depth_d16_trn::P);
  ASSERT_EQ(b.depth_coef_bits, params::depth_d16_trn::DW);
  ASSERT_EQ(b.depth_out_bits + b.depth_plane_frac + 1, params::depth_d16_trn::ZW);
  lockstep(DepthD16{}, random_depth(rng, 10000, p), rng());
}

// D32F: the float encoding of the plane value (f32_bits_round), ties to even, at most 1.0f.
TEST(Lockstep, DepthD32F) {
  std::mt19937_64 rng(test::test_seed(9));
  const PrecisionConfig p = depth_precision(params::depth_d32f::S, 32, true);
  const Budgets b = derive_budgets(p);
  ASSERT_EQ(b.depth_plane_frac, params::depth_d32f::P);
  ASSERT_EQ(b.depth_coef_bits, params::depth_d32f::DW);
  ASSERT_EQ(b.coord_bits, params::depth_d32f::XW);
  ASSERT_EQ(p.depth_vertex_frac_bits, params::depth_d32f::ZF);
  ASSERT_EQ(p.depth_vertex_frac_bits + b.depth_plane_frac + 1, params::depth_d32f::ZW);
  lockstep(DepthD32F{}, random_depth(rng, 20000, p), rng());
}

TEST(Lockstep, ReciprocalDefault) {
  std::mt19937_64 rng(test::test_seed(4));
  const PrecisionConfig p;  // the defaults are the verilated parameters
  ASSERT_EQ(p.recip_input_bits, params::recip::M);
  ASSERT_EQ(p.recip_table_bits, params::recip::T);
  ASSERT_EQ(p.recip_iterations, params::recip::K);
  ASSERT_EQ(p.recip_output_bits, params::recip::R);
  lockstep(Recip{}, random_recip(rng, 20000, Recip::config()), rng());
}

TEST(Lockstep, ReciprocalSmallExhaustive) {
  // Every input of the small configuration (M = 12: 4096 values), twice over.
  std::vector<RecipIn> all;
  const std::uint64_t one = std::uint64_t(1) << params::recip_small::M;
  for (int rep = 0; rep < 2; ++rep)
    for (std::uint64_t m = one; m < 2 * one; ++m)
      all.push_back({m});
  lockstep(RecipSmall{}, all, test::test_seed(5));
}

// The mismatch report and the waveform: a block that is wrong on purpose (the C++ depth block
// with every 1000th transaction's expected value off by one) must be caught at that transaction,
// with its inputs, both outputs and the cycle, and the FST file must appear.
struct BrokenDepth : DepthD24 {
  Out model(const In& in) const {
    Out o = DepthD24::model(in);
    if (in.px == broken_px && in.py == broken_py) o.value ^= 1;
    return o;
  }
  int broken_px = -1, broken_py = -1;
};

TEST(Lockstep, FirstMismatchReportedWithWaveform) {
  std::mt19937_64 rng(test::test_seed(6));
  const PrecisionConfig p = depth_precision(params::depth_d24::S, 24, true);
  std::vector<DepthIn> txns = random_depth(rng, 3000, p);
  BrokenDepth unit;
  // The first transaction with this pixel is number 1234 or earlier (the pixel may repeat).
  unit.broken_px = txns[1234].px;
  unit.broken_py = txns[1234].py;
  std::size_t first = 0;
  while (txns[first].px != unit.broken_px || txns[first].py != unit.broken_py)
    ++first;

  const auto dir =
      std::filesystem::temp_directory_path() / ("fxr_cosim_fst_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  LockstepOptions opt;
  opt.seed = rng();
  opt.gap_percent = 20;
  opt.stall_percent = 20;
  opt.fst_path = (dir / "mismatch.fst").string();
  const LockstepResult r = run_lockstep(unit, txns, opt);
  ASSERT_TRUE(r.first.has_value());
  EXPECT_EQ(r.first->index, first);
  EXPECT_GT(r.first->cycle, first);  // at least one cycle per earlier transaction
  EXPECT_NE(r.first->input.find("px=" + std::to_string(unit.broken_px)), std::string::npos);
  EXPECT_NE(r.first->expected, r.first->actual);
  const std::string text = describe(r);
  std::printf("[cosim] the report of a deliberate mismatch:\n%s\n", text.c_str());
  EXPECT_NE(text.find("first mismatch: transaction " + std::to_string(first)), std::string::npos)
      << text;
  ASSERT_EQ(r.trace_written, opt.fst_path);
  ASSERT_TRUE(std::filesystem::exists(opt.fst_path));
  EXPECT_GT(std::filesystem::file_size(opt.fst_path), 100u);
  std::ifstream f(opt.fst_path, std::ios::binary);
  char head = 0;
  f.read(&head, 1);
  EXPECT_EQ(head, 0);  // FST block type FST_BL_HDR
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fxr::rtl
