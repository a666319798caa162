// Frame-level lockstep of fxr_raster_top against the C++ model and the timing model against the
// RTL's counters (frame.hpp, docs/rtl.md "Frame cosimulation", docs/timing-validation.md).
#include "frame.hpp"

#include <verilated_fst_c.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <tuple>

#include "Vfxr_frame.h"
#include "Vfxr_frame_d32f_t8.h"
#include "Vfxr_frame_fifo1.h"
#include "fxr/clip/clip.hpp"
#include "fxr/depth/depth_bias.hpp"
#include "fxr/io/output_set.hpp"
#include "fxr/io/triangles.hpp"
#include "fxr/pipeline/pipeline.hpp"
#include "fxr/scene/scene.hpp"
#include "fxr/timing/timing.hpp"
#include "fxr/timing/unit_timing.hpp"
#include "fxr/vertex/vertex.hpp"
#include "fxr_rtl_params.hpp"
#include "ports.hpp"

#ifndef FXR_SOURCE_DIR
#error "FXR_SOURCE_DIR: the checkout, for the RTL pipeline's timing configurations"
#endif

namespace fxr::rtl {
namespace {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Options {
  std::string input, size, depth = "d24", tie_rule = "top_left", depth_func = "less";
  std::string cull = "none", subpixel_bits = "8", fst, timing_config, json;
  std::vector<std::string> sets, tile_levels, timing_sets;
  bool window = false, scene = false;
  int fst_window = 16;
  double max_cycle_error = -1;  // percent; < 0: not checked
  // percent of the RTL's frame cycles, every block's busy and stalled counts; < 0: not checked
  double max_counter_error = -1;
  std::vector<int> corrupt;  // X,Y: the model's depth there changed by one LSB (a self-test)
};

// What the harness feeds the RTL: a set-up record, or a triangle setup dropped.
struct Record {
  bool drop = true;
  SetupTriangle tri;
};

// The frame to draw: the raster core's configuration and the window triangles in order.
struct Frame {
  RasterCoreConfig cfg;
  std::vector<WindowTriangle> tris;
};

// The RTL's outcome of one frame.
struct RtlRun {
  std::uint64_t cycles = 0;
  std::vector<std::uint32_t> depth, color, count;  // per pixel, row-major, row 0 = bottom
  std::vector<std::int64_t> last_cycle;            // per pixel: the last depth-stage result
  std::vector<std::uint32_t> last_tri;             // and its triangle (id)
  std::vector<BlockCounts> blocks;                 // setup, tile_walk, coverage, depth, rop
  std::uint64_t hazard = 0;
  int high_water[4] = {0, 0, 0, 0};  // tri, tile, quad, ROP FIFOs
  double seconds = 0;                // host time of the frame's cycles
  double total_seconds = 0;          // with the memory clear and read-back
};

// ---- the frame's triangles ----

Frame frame_from_scene(const Options& o) {
  const Scene scene = load_scene(o.input, o.sets);
  if (scene.precision.vertex_arithmetic != VertexArithmetic::FP32)
    throw InputError(o.input + ": precision.vertex_arithmetic: the frame cosim runs fp32 only");
  Frame f;
  f.cfg = raster_config_for(scene);
  VertexStats vs;
  const std::vector<ClipTriangle> clip = run_vertex_stage(scene, vs);
  const ClipConfig cc = clip_config_for(scene);
  ClipStats cs;
  std::vector<WindowTriangle> win;
  for (const ClipTriangle& t : clip) {
    win.clear();
    clip_triangle(cc, t, win, cs);
    f.tris.insert(f.tris.end(), win.begin(), win.end());
  }
  return f;
}

template <class E>
E parse_enum(const std::string& flag, const std::string& value) {
  E e{};
  if (!fxr::parse(value, e))
    throw InputError(flag + ": unknown value '" + value + "' (expected one of " +
                     fxr::names_of<E>() + ")");
  return e;
}

int parse_int(const std::string& flag, const std::string& text, int lo, int hi) {
  int v = 0;
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || p != end || v < lo || v > hi)
    throw InputError(flag + ": '" + text + "' is not a decimal integer in [" + std::to_string(lo) +
                     ", " + std::to_string(hi) + "]");
  return v;
}

// `fxraster raster`'s flags (model/cli/cmd_raster.cpp), and --tile-levels.
Frame frame_from_list(const Options& o) {
  Frame f;
  RasterCoreConfig& cfg = f.cfg;
  const auto x = o.size.find('x');
  if (o.size.empty() || x == std::string::npos)
    throw InputError("--size: expected WxH, e.g. 256x256, got '" + o.size + "'");
  const int w = parse_int("--size (width)", o.size.substr(0, x), 1, 4096);
  const int h = parse_int("--size (height)", o.size.substr(x + 1), 1, 4096);
  cfg.width = w;
  cfg.height = h;
  cfg.viewport = {0, 0, w, h};
  cfg.precision.subpixel_bits = parse_int("--subpixel-bits", o.subpixel_bits, 0, 16);
  cfg.precision.depth_format = parse_enum<DepthFormat>("--depth", o.depth);
  cfg.precision.tie_rule = parse_enum<TieRule>("--tie-rule", o.tie_rule);
  cfg.depth_func = parse_enum<DepthFunc>("--depth-func", o.depth_func);
  cfg.cull = parse_enum<CullMode>("--cull", o.cull);
  if (!o.tile_levels.empty()) {
    cfg.precision.tile_levels.clear();
    for (const std::string& t : o.tile_levels)
      cfg.precision.tile_levels.push_back(parse_int("--tile-levels", t, 2, 1024));
  }
  derive_budgets(cfg.precision);  // ConfigError naming the key when no width fits
  if (o.window) {
    f.tris = load_window_triangles(o.input);
  } else {
    ClipConfig clip;
    clip.viewport = cfg.viewport;
    clip.guard_band_bits = cfg.precision.guard_band_bits;
    ClipStats cs;
    std::vector<WindowTriangle> win;
    for (const ClipTriangle& t : load_clip_triangles(o.input)) {
      win.clear();
      clip_triangle(clip, t, win, cs);
      f.tris.insert(f.tris.end(), win.begin(), win.end());
    }
  }
  return f;
}

// ---- the RTL ----

struct VariantInfo {
  const char* name;
  int S, N, RNE, NL, TL, FBL, F_TRI, F_TILE, F_QUAD, F_ROP;
  int CW, EW, PW, ZW, DW, XW, P;
};
template <class Prm>
constexpr VariantInfo info(const char* name) {
  return {name,     Prm::S,     Prm::N,      Prm::RNE,    Prm::NL,    Prm::TL,
          Prm::FBL, Prm::F_TRI, Prm::F_TILE, Prm::F_QUAD, Prm::F_ROP, Prm::CW,
          Prm::EW,  Prm::PW,    Prm::ZW,     Prm::DW,     Prm::XW,    Prm::P};
}

std::vector<int> variant_levels(const VariantInfo& v) {
  std::vector<int> l;
  for (int i = 0; i < v.NL; ++i)
    l.push_back(1 << ((v.TL >> (4 * i)) & 15));
  return l;
}

// Does the variant implement this configuration? Empty: yes; else the keys that differ.
std::string variant_mismatch(const VariantInfo& v, const RasterCoreConfig& c, const Budgets& b) {
  std::string why;
  auto diff = [&](const char* key, long long want, long long have) {
    if (want != have)
      why += std::string(why.empty() ? "" : ", ") + key + " " + std::to_string(want) + " (built " +
             std::to_string(have) + ")";
  };
  const PrecisionConfig& p = c.precision;
  diff("subpixel_bits", p.subpixel_bits, v.S);
  diff("depth bits",
       p.depth_format == DepthFormat::D16   ? 16
       : p.depth_format == DepthFormat::D24 ? 24
                                            : 32,
       v.N);
  diff("depth_rounding rnd_conv", p.depth_rounding == fxp::Quant::RndConv, v.RNE);
  diff("max_viewport_bits", p.max_viewport_bits, v.PW);
  diff("edge_coef_bits", b.edge_coef_bits, v.CW);
  diff("edge_value_bits", b.edge_value_bits, v.EW);
  diff("depth_plane_frac", b.depth_plane_frac, v.P);
  diff("depth_coef_bits", b.depth_coef_bits, v.DW);
  diff("coord_bits", b.coord_bits, v.XW);
  const std::vector<int> lv = variant_levels(v);
  if (p.tile_levels != lv) {
    std::string a, h;
    for (int t : p.tile_levels)
      a += (a.empty() ? "" : ",") + std::to_string(t);
    for (int t : lv)
      h += (h.empty() ? "" : ",") + std::to_string(t);
    why += std::string(why.empty() ? "" : ", ") + "tile_levels [" + a + "] (built [" + h + "])";
  }
  return why;
}

bool fits_signed(fxp::i128 v, int w) {
  const fxp::i128 lim = fxp::i128(1) << (w - 1);
  return v >= -lim && v < lim;
}
bool fits_unsigned(fxp::i128 v, int w) {
  return v >= 0 && v < (fxp::i128(1) << w);
}

template <class Dut>
struct Rtl {
  std::unique_ptr<VerilatedContext> ctx;
  std::unique_ptr<Dut> dut;
  std::unique_ptr<VerilatedFstC> fst;
  std::int64_t from = 0, to = -1;
  explicit Rtl(const std::string& trace_path, std::int64_t f, std::int64_t t) : from(f), to(t) {
    ctx = std::make_unique<VerilatedContext>();
    ctx->traceEverOn(!trace_path.empty());
    dut = std::make_unique<Dut>(ctx.get(), "top");
    if (!trace_path.empty()) {
      fst = std::make_unique<VerilatedFstC>();
      dut->trace(fst.get(), 99);
      fst->open(trace_path.c_str());
    }
  }
  ~Rtl() {
    dut->final();
    if (fst) fst->close();
  }
  void tick(std::int64_t cycle) {  // the combinational settle was done by the caller
    if (fst && cycle >= from && cycle <= to) fst->dump(std::uint64_t(2 * (cycle - from)));
    dut->clk = 1;
    dut->eval();
    if (fst && cycle >= from && cycle <= to) fst->dump(std::uint64_t(2 * (cycle - from) + 1));
    dut->clk = 0;
    dut->eval();
  }
};

template <class Dut, class Prm>
RtlRun run_rtl(const VariantInfo& v, const std::vector<Record>& recs, const RasterCoreConfig& cfg,
               std::uint32_t clear_depth, const std::string& trace_path, std::int64_t from,
               std::int64_t to) {
  const auto t0 = std::chrono::steady_clock::now();
  Rtl<Dut> r(trace_path, from, to);
  Dut& d = *r.dut;
  d.clk = 0;
  d.rst_n = 0;
  d.in_valid = 0;
  d.dbg_we = 0;
  d.eval();
  d.rst_n = 1;
  d.eval();
  d.cfg_func = std::uint8_t(cfg.depth_func);
  d.cfg_write = cfg.depth_write;
  // Clear the memories through the harness port (not part of the frame's cycles).
  const int side = 1 << v.FBL, qside = side / 2;
  std::uint32_t rgba = 0;
  for (int i = 0; i < 4; ++i)
    rgba |= std::uint32_t(cfg.clear_rgba[std::size_t(i)]) << (8 * i);
  d.dbg_we = 1;
  for (int i = 0; i < 4; ++i) {
    put_bits(d.dbg_wdepth, i * v.N, v.N, clear_depth);
    put_bits(d.dbg_wcolor, i * 32, 32, rgba);
  }
  for (int a = 0; a < qside * qside; ++a) {
    d.dbg_addr = std::uint32_t(a);
    d.eval();
    r.tick(-1);
  }
  d.dbg_we = 0;
  d.rst_n = 0;  // the counters from zero (the memories keep their contents)
  d.eval();
  d.rst_n = 1;
  d.eval();
  const auto t1 = std::chrono::steady_clock::now();

  RtlRun out;
  const std::size_t np = std::size_t(cfg.width) * cfg.height;
  out.last_cycle.assign(np, -1);
  out.last_tri.assign(np, 0);
  std::size_t next = 0;
  std::int64_t cycle = 0;
  const std::int64_t limit = 2000000000;
  for (;; ++cycle) {
    if (next < recs.size()) {
      const Record& rec = recs[next];
      d.in_valid = 1;
      d.in_drop = rec.drop;
      const SetupTriangle& t = rec.tri;
      for (int i = 0; i < 3; ++i) {
        put_bits(d.in_a, i * v.CW, v.CW, t.edge[std::size_t(i)].a);
        put_bits(d.in_b, i * v.CW, v.CW, t.edge[std::size_t(i)].b);
        put_bits(d.in_c, i * v.EW, v.EW, t.edge[std::size_t(i)].c);
      }
      d.in_bias = std::uint8_t((t.edge[0].bias & 1) | (t.edge[1].bias & 1) << 1 |
                               (t.edge[2].bias & 1) << 2);
      d.in_x0 = std::uint16_t(t.bbox.x0);
      d.in_y0 = std::uint16_t(t.bbox.y0);
      d.in_x1 = std::uint16_t(t.bbox.x1);
      d.in_y1 = std::uint16_t(t.bbox.y1);
      put_bits(d.in_z0, 0, v.ZW, t.depth.z0);
      put_bits(d.in_dzdx, 0, v.DW, t.depth.dzdx);
      put_bits(d.in_dzdy, 0, v.DW, t.depth.dzdy);
      put_bits(d.in_x_ref, 0, v.XW, t.depth.x_ref);
      put_bits(d.in_y_ref, 0, v.XW, t.depth.y_ref);
      put_bits(d.in_zmin, 0, v.ZW, t.depth.zmin);
      put_bits(d.in_zmax, 0, v.ZW, t.depth.zmax);
      std::uint32_t c = 0;
      for (int i = 0; i < 4; ++i)
        c |= std::uint32_t(t.flat_rgba[std::size_t(i)]) << (8 * i);
      d.in_color = c;
      d.in_id = t.id;
    } else {
      d.in_valid = 0;
    }
    d.eval();
    const bool accepted = d.in_valid && d.in_ready;
    if (d.ev_valid) {
      const int qx = int(d.ev_qx), qy = int(d.ev_qy);
      for (int b = 0; b < 4; ++b) {
        const int x = qx + (b & 1), y = qy + (b >> 1);
        if (!((d.ev_covered >> b) & 1) || x >= cfg.width || y >= cfg.height) continue;
        const std::size_t i = std::size_t(y) * cfg.width + x;
        out.last_cycle[i] = cycle;
        out.last_tri[i] = d.ev_id;
      }
    }
    for (int f = 0; f < 4; ++f)
      out.high_water[f] = std::max(out.high_water[f], int((d.fifo_counts >> (8 * f)) & 0xFF));
    if (next == recs.size() && d.idle) break;
    if (cycle >= limit) throw std::runtime_error("the RTL made no progress (a hang)");
    r.tick(cycle);
    if (accepted) ++next;
  }
  const auto t2 = std::chrono::steady_clock::now();
  out.cycles = std::uint64_t(cycle);
  out.blocks = {{"setup", d.ctr_in_busy, d.ctr_in_stall, 0},
                {"tile_walk", d.ctr_walk_busy, d.ctr_walk_stall, d.ctr_walk_starve},
                {"coverage", d.ctr_cov_busy, d.ctr_cov_stall, d.ctr_cov_starve},
                {"depth", d.ctr_dep_busy, d.ctr_dep_stall, d.ctr_dep_starve},
                {"rop", d.ctr_rop_busy, 0, d.ctr_rop_starve}};
  out.hazard = d.ctr_dep_hazard;
  // Read the memories back.
  out.depth.assign(np, 0);
  out.color.assign(np, 0);
  out.count.assign(np, 0);
  for (int qy = 0; qy < cfg.height; qy += 2) {
    for (int qx = 0; qx < cfg.width; qx += 2) {
      d.dbg_addr = std::uint32_t((qy / 2) * qside + qx / 2);
      d.eval();
      for (int b = 0; b < 4; ++b) {
        const int x = qx + (b & 1), y = qy + (b >> 1);
        if (x >= cfg.width || y >= cfg.height) continue;
        const std::size_t i = std::size_t(y) * cfg.width + x;
        out.depth[i] = std::uint32_t(get_bits(d.dbg_rdepth, b * v.N, v.N));
        out.color[i] = std::uint32_t(get_bits(d.dbg_rcolor, b * 32, 32));
        out.count[i] = std::uint32_t(get_bits(d.dbg_rcount, b * 16, 16));
      }
    }
  }
  out.seconds = std::chrono::duration<double>(t2 - t1).count();
  out.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

// ---- the comparison ----

struct Mismatch {
  int x = 0, y = 0;
  std::string what;
  std::int64_t cycle = -1;
  std::uint32_t tri = 0;
};

std::optional<Mismatch> compare(const Framebuffer& fb, const RtlRun& r, std::uint64_t* count) {
  std::optional<Mismatch> first;
  *count = 0;
  for (int y = 0; y < fb.height; ++y) {
    for (int x = 0; x < fb.width; ++x) {
      const std::size_t i = fb.index(x, y);
      std::uint32_t c = 0;
      for (int k = 0; k < 4; ++k)
        c |= std::uint32_t(fb.color[i][std::size_t(k)]) << (8 * k);
      std::string what;
      char buf[160];
      if (fb.depth.at(x, y) != r.depth[i]) {
        std::snprintf(buf, sizeof buf, "depth: model %u, RTL %u", fb.depth.at(x, y), r.depth[i]);
        what = buf;
      } else if (c != r.color[i]) {
        std::snprintf(buf, sizeof buf, "colour: model %08x, RTL %08x (ABGR)", c, r.color[i]);
        what = buf;
      } else if (fb.coverage[i] != r.count[i]) {
        std::snprintf(buf, sizeof buf, "coverage: model %u fragments, RTL %u", fb.coverage[i],
                      r.count[i]);
        what = buf;
      }
      if (what.empty()) continue;
      ++*count;
      // The first in time: the pixel whose last RTL result came earliest.
      const std::int64_t cyc = r.last_cycle[i];
      if (!first || (cyc >= 0 && (first->cycle < 0 || cyc < first->cycle)))
        first = Mismatch{x, y, what, cyc, r.last_tri[i]};
    }
  }
  return first;
}

double pct_error(double model, double rtl) {
  return rtl > 0 ? 100.0 * (model - rtl) / rtl : (model > 0 ? 100.0 : 0.0);
}

struct Variant {
  VariantInfo v;
  RtlRun (*run)(const VariantInfo&, const std::vector<Record>&, const RasterCoreConfig&,
                std::uint32_t, const std::string&, std::int64_t, std::int64_t);
};

const Variant kVariants[] = {
    {info<params::frame>("frame"), &run_rtl<Vfxr_frame, params::frame>},
    {info<params::frame_d32f_t8>("frame_d32f_t8"),
     &run_rtl<Vfxr_frame_d32f_t8, params::frame_d32f_t8>},
    {info<params::frame_fifo1>("frame_fifo1"), &run_rtl<Vfxr_frame_fifo1, params::frame_fifo1>},
};

int run_frame(const Options& o, bool fifo1) {
  Frame f = o.scene ? frame_from_scene(o) : frame_from_list(o);
  // The RTL has no interpolator: every triangle is drawn in its flat colour (the model's fixed
  // colour path without attribute channels); coverage and depth are the triangles' own.
  for (WindowTriangle& t : f.tris)
    t.num_attributes = 0;
  if (f.tris.size() > 65535)
    throw InputError(o.input + ": " + std::to_string(f.tris.size()) +
                     " triangles: more than the RTL's 16-bit coverage counts hold (65535)");
  const Budgets b = derive_budgets(f.cfg.precision);
  const Variant* var = nullptr;
  std::string why;
  for (const Variant& v : kVariants) {
    if ((std::string(v.v.name) == "frame_fifo1") != fifo1) continue;
    const std::string m = variant_mismatch(v.v, f.cfg, b);
    if (m.empty()) {
      var = &v;
      break;
    }
    why += std::string(why.empty() ? "" : "; ") + v.v.name + ": " + m;
  }
  if (!var)
    throw InputError(o.input + ": no verilated raster pipeline for this configuration (" + why +
                     ")");
  const int side = 1 << var->v.FBL;
  if (f.cfg.width > side || f.cfg.height > side)
    throw InputError(o.input + ": framebuffer " + std::to_string(f.cfg.width) + "x" +
                     std::to_string(f.cfg.height) + " is larger than the RTL's " +
                     std::to_string(side) + "x" + std::to_string(side));

  // The model: the raster core renders (recording the work trace); the records for the RTL come
  // from the same setup configuration and depth bias.
  RasterCore core(f.cfg);
  timing::WorkRecorder rec;
  core.record(&rec);
  std::vector<Record> recs;
  recs.reserve(f.tris.size());
  SetupStats ss;
  for (const WindowTriangle& t : f.tris) {
    core.draw(t);
    SetupResult st = setup_triangle(core.setup_config(), t, ss);
    Record r;
    r.drop = !st;
    if (st) {
      apply_depth_bias(core.depth_bias(), st->depth);
      r.tri = *st;
      const DepthPlane& p = r.tri.depth;
      bool ok = fits_unsigned(p.z0, var->v.ZW) && fits_unsigned(p.zmin, var->v.ZW) &&
                fits_unsigned(p.zmax, var->v.ZW) && fits_signed(p.dzdx, var->v.DW) &&
                fits_signed(p.dzdy, var->v.DW) && fits_signed(p.x_ref, var->v.XW) &&
                fits_signed(p.y_ref, var->v.XW);
      for (const EdgeEq& e : r.tri.edge)
        ok &= fits_signed(e.a, var->v.CW) && fits_signed(e.b, var->v.CW) &&
              fits_signed(e.c, var->v.EW) && (e.bias == 0 || e.bias == 1);
      if (!ok)
        throw InternalError("triangle " + std::to_string(t.id) +
                            ": a set-up field outside the RTL's port widths");
    }
    recs.push_back(r);
  }
  if (!o.corrupt.empty()) {  // the mismatch report's own test: a model wrong on purpose
    if (o.corrupt.size() != 2 || o.corrupt[0] < 0 || o.corrupt[1] < 0 ||
        o.corrupt[0] >= f.cfg.width || o.corrupt[1] >= f.cfg.height)
      throw InputError("--corrupt-expected: X,Y inside the framebuffer");
    core.framebuffer().depth.at(o.corrupt[0], o.corrupt[1]) ^= 1u;
  }
  const Framebuffer& fb = core.framebuffer();
  const std::uint32_t clear_depth = depth_from_double(
      f.cfg.precision.depth_format, f.cfg.precision.depth_rounding, f.cfg.clear_depth);

  // The timing model with the RTL pipeline's parameters.
  const std::string tpath =
      !o.timing_config.empty()
          ? o.timing_config
          : std::string(FXR_SOURCE_DIR) + "/rtl_ref/timing/" + var->v.name + ".json";
  const timing::TimingConfig tc = timing::load_timing_config(tpath);
  // The model's FIFO in front of a stage, from the RTL's (docs/timing-validation.md, "The
  // configuration"): the coverage and depth units' pipeline stages hold a quad each (valid/ready
  // per stage), so the FIFO behind a unit of latency L is the RTL's FIFO + L slots; the tile
  // classifier's stages are a stage of the model's own (tile_class, with tile_walk.tile_jobs:
  // a test per stage, the head's hand-over refused by a full tile FIFO holding those behind it),
  // so the coverage FIFO is the RTL's tile FIFO.
  const int lc = timing::coverage_quad_timing().latency, ld = timing::depth_unit_timing().latency;
  if (tc.tile_walk.fifo != var->v.F_TRI || tc.coverage.fifo != var->v.F_TILE ||
      tc.depth.fifo != var->v.F_QUAD + lc || tc.rop.fifo != var->v.F_ROP + ld)
    throw InputError(tpath + ": the FIFO depths differ from the RTL's (" + var->v.name +
                     ": tile_walk.fifo = F_TRI = " + std::to_string(var->v.F_TRI) +
                     ", coverage.fifo = F_TILE = " + std::to_string(var->v.F_TILE) +
                     ", depth.fifo = F_QUAD + " + std::to_string(lc) + " = " +
                     std::to_string(var->v.F_QUAD + lc) + ", rop.fifo = F_ROP + " +
                     std::to_string(ld) + " = " + std::to_string(var->v.F_ROP + ld) + ")");
  RtlRun r = var->run(var->v, recs, f.cfg, clear_depth, "", 0, -1);
  std::uint64_t nbad = 0;
  const std::optional<Mismatch> first = compare(fb, r, &nbad);
  std::printf(
      "fxraster-cosim: %s: %zu triangles (%zu set up), %dx%d, RTL %s\n", o.input.c_str(),
      f.tris.size(),
      std::size_t(std::count_if(recs.begin(), recs.end(), [](const Record& x) { return !x.drop; })),
      f.cfg.width, f.cfg.height, var->v.name);
  std::printf(
      "RTL: %llu cycles in %.3f s (%.3f M cycles/s; %.3f s with the memory clear and "
      "read-back); depth-stage hazard waits %llu\n",
      (unsigned long long)r.cycles, r.seconds, double(r.cycles) / r.seconds / 1e6, r.total_seconds,
      (unsigned long long)r.hazard);
  std::printf("pixels: %llu of %d mismatch (depth, colour, coverage count)\n",
              (unsigned long long)nbad, f.cfg.width * f.cfg.height);
  if (first) {
    std::printf("first mismatch: pixel (%d, %d): %s; last RTL depth-stage result there: ", first->x,
                first->y, first->what.c_str());
    if (first->cycle >= 0)
      std::printf("triangle %u at cycle %lld\n", first->tri, (long long)first->cycle);
    else
      std::printf("none (the RTL never reached the pixel)\n");
    if (!o.fst.empty()) {
      const std::int64_t at = first->cycle >= 0 ? first->cycle : std::int64_t(r.cycles);
      OutputSet outs({o.input});
      outs.stage_by_name(o.fst, [&](const std::string& tmp) {
        var->run(var->v, recs, f.cfg, clear_depth, tmp, at - o.fst_window, at + o.fst_window);
      });
      outs.commit();
      std::printf("waveform: %s (cycles %lld .. %lld; FST time 0 = cycle %lld)\n", o.fst.c_str(),
                  (long long)(at - o.fst_window), (long long)(at + o.fst_window),
                  (long long)(at - o.fst_window));
    }
  }

  if (tc.memory.enabled)  // the RTL's buffers are on chip, read and written in the cycle
    throw InputError(tpath +
                     ": memory.enabled must be false for the RTL pipeline (its depth, "
                     "colour and count memories are ideal: one access per cycle)");
  // --timing-set: after the check (a study of the configuration, e.g. its FIFO depths).
  const timing::TimingConfig tcs =
      o.timing_sets.empty() ? tc : timing::load_timing_config(tpath, o.timing_sets);
  const timing::TimingReport rep = timing::run_timing(tcs, rec.trace());
  const double err = pct_error(double(rep.cycles), double(r.cycles));
  std::string over;
  for (const std::string& t : o.timing_sets)
    over += " --timing-set " + t;
  std::printf("timing: model %llu cycles, RTL %llu cycles, error %+.2f %% (%s%s)\n",
              (unsigned long long)rep.cycles, (unsigned long long)r.cycles, err, tpath.c_str(),
              over.c_str());
  std::printf("    %-10s %10s %10s %10s %10s %10s %10s\n", "block", "busy", "model", "stalled",
              "model", "starved", "model");
  nlohmann::ordered_json blocks = nlohmann::ordered_json::array();
  // The largest |model - RTL| of a block's busy or stalled cycles, in percent of the RTL's frame.
  double worst_counter = 0;
  std::string worst_block;
  for (const BlockCounts& bc : r.blocks) {
    const auto it = std::find_if(rep.stages.begin(), rep.stages.end(),
                                 [&](const timing::StageResult& s) { return s.name == bc.name; });
    timing::StageResult m = it != rep.stages.end() ? *it : timing::StageResult{};
    // The RTL counts the walk stalled while the classifier's head is refused: with the model's
    // classifier a stage of its own (tile_walk.tile_jobs), that stage's stalled cycles.
    const auto cls =
        std::find_if(rep.stages.begin(), rep.stages.end(),
                     [](const timing::StageResult& s) { return s.name == "tile_class"; });
    if (bc.name == "tile_walk" && cls != rep.stages.end()) m.stalled = cls->stalled;
    std::printf("    %-10s %10llu %10llu %10llu %10llu %10llu %10llu\n", bc.name.c_str(),
                (unsigned long long)bc.busy, (unsigned long long)m.busy,
                (unsigned long long)bc.stalled, (unsigned long long)m.stalled,
                (unsigned long long)bc.starved, (unsigned long long)m.starved);
    for (const auto& [what, rtl_n, model_n] :
         {std::tuple{"busy", bc.busy, m.busy}, std::tuple{"stalled", bc.stalled, m.stalled}}) {
      const double e = 100.0 * std::fabs(double(model_n) - double(rtl_n)) /
                       double(std::max<std::uint64_t>(r.cycles, 1));
      if (e > worst_counter || worst_block.empty()) {
        worst_counter = e;
        worst_block = bc.name + " " + what;
      }
    }
    blocks.push_back(
        {{"name", bc.name},
         {"rtl", {{"busy", bc.busy}, {"stalled", bc.stalled}, {"starved", bc.starved}}},
         {"model", {{"busy", m.busy}, {"stalled", m.stalled}, {"starved", m.starved}}}});
  }
  if (!o.json.empty()) {
    nlohmann::ordered_json j = {
        {"input", o.input},         {"variant", var->v.name},     {"width", f.cfg.width},
        {"height", f.cfg.height},   {"triangles", f.tris.size()}, {"mismatched_pixels", nbad},
        {"rtl_cycles", r.cycles},   {"model_cycles", rep.cycles}, {"error_pct", err},
        {"rtl_seconds", r.seconds}, {"hazard_waits", r.hazard},   {"blocks", blocks}};
    OutputSet outs({o.input, tpath});
    outs.stage(o.json, [&](std::ostream& os) { os << j.dump(2) << "\n"; });
    outs.commit();
  }
  bool ok = !first;
  if (o.max_cycle_error >= 0 && std::fabs(err) > o.max_cycle_error) {
    std::printf("timing: |error| %.2f %% exceeds the bound %.2f %%\n", std::fabs(err),
                o.max_cycle_error);
    ok = false;
  }
  if (o.max_counter_error >= 0 && worst_counter > o.max_counter_error) {
    std::printf("timing: %s cycles differ by %.2f %% of the frame, over the bound %.2f %%\n",
                worst_block.c_str(), worst_counter, o.max_counter_error);
    ok = false;
  }
  std::printf("%s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}

}  // namespace

int frame_main(int argc, char** argv) {
  CLI::App app{
      "Render a frame through the RTL raster pipeline and the C++ model; compare every "
      "pixel and the timing model's cycles (docs/rtl.md)"};
  Options o;
  std::string scene_path;
  bool fifo1 = false;
  app.add_option("--frame", o.input, "SCENE.json, or a triangle list TRIS.txt with --size")
      ->required();
  app.add_option("--size", o.size, "WxH: the list's framebuffer (a list only)");
  app.add_flag("--window", o.window, "the list is in window space");
  app.add_option("--subpixel-bits", o.subpixel_bits, "as fxraster raster");
  app.add_option("--depth", o.depth, "d16|d24|d32f (as fxraster raster)");
  app.add_option("--tie-rule", o.tie_rule, "as fxraster raster");
  app.add_option("--depth-func", o.depth_func, "as fxraster raster");
  app.add_option("--cull", o.cull, "as fxraster raster");
  app.add_option("--tile-levels", o.tile_levels, "tile sizes, e.g. --tile-levels 8")
      ->delimiter(',');
  app.add_option("--set", o.sets, "KEY=VALUE of a scene (as fxraster render)");
  app.add_flag("--fifo1", fifo1, "the RTL variant with every FIFO of depth 1");
  app.add_option("--fst", o.fst, "on a mismatch, an FST waveform of the cycles around it");
  app.add_option("--fst-window", o.fst_window, "cycles either side of the mismatch (16)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--timing-config", o.timing_config,
                 "the timing model's configuration (default rtl_ref/timing/VARIANT.json)");
  app.add_option("--json", o.json, "write the comparison as JSON");
  app.add_option("--timing-set", o.timing_sets,
                 "KEY=VALUE over the timing configuration, after its check against the RTL's "
                 "parameters (as fxraster render --timing-set)");
  app.add_option("--corrupt-expected", o.corrupt,
                 "X,Y: change the model's depth at pixel (X, Y) by one LSB before the "
                 "comparison (a test of the mismatch report)")
      ->delimiter(',');
  app.add_option("--max-cycle-error", o.max_cycle_error,
                 "fail (exit 1) when |model - RTL| / RTL exceeds PCT percent")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--max-counter-error", o.max_counter_error,
                 "fail (exit 1) when a block's busy or stalled cycles differ from the RTL's "
                 "counter by more than PCT percent of the RTL's frame cycles")
      ->check(CLI::Range(0.0, 1000.0));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "fxraster-cosim: error: %s\n", e.what());
    return 2;
  }
  o.scene = o.size.empty();
  try {
    if (o.scene && o.window) throw InputError("--window: a list only (give --size)");
    return run_frame(o, fifo1);
  } catch (const OutputError& e) {
    std::fprintf(stderr, "fxraster-cosim: error: %s\n", e.what());
    return 1;
  } catch (const InputError& e) {
    std::fprintf(stderr, "fxraster-cosim: error: %s\n", e.what());
    return 2;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "fxraster-cosim: error: %s: %s\n", o.input.c_str(), e.what());
    return 2;
  } catch (const InternalError& e) {
    std::fprintf(stderr, "fxraster-cosim: internal error: %s\n", e.what());
    return kExitInternal;
  } catch (const std::invalid_argument& e) {  // the timing configuration
    std::fprintf(stderr, "fxraster-cosim: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fxraster-cosim: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace fxr::rtl
