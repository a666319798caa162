// fuzz_raster — libFuzzer target for setup + rasterization + depth (docs/fuzzing.md).
//
// The bytes choose a precision configuration, a small framebuffer (at most 64x64), viewport,
// scissor and up to four window-space triangles whose coordinates are either raw FP32 bit
// patterns (NaN, Inf, denormals, huge values) or values spread over the viewport and a margin
// around it. They are drawn through RasterCore, and these properties are checked (abort on
// failure; ASan/UBSan and uncaught exceptions are crashes too):
//  1. Rotation invariance: drawing every triangle with its vertices rotated (v1 v2 v0, then
//     v2 v0 v1) gives the identical coverage-count and depth buffers (and colour buffer for flat
//     triangles).
//  2. For every triangle setup accepts, depth_at (checked 128-bit evaluation) does not throw at
//     any pixel covers() reports inside the bounding box.
//  3. Drawn alone with DepthFunc::Always, a triangle covers exactly the bounding-box pixels that
//     covers() (the per-pixel oracle) reports, each once, and stores depth_at's value there: the
//     tile walk and the 64-bit stepped depth path agree with the per-pixel reference.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "fxr/common/precision.hpp"
#include "fxr/depth/depth.hpp"
#include "fxr/pipeline/pipeline.hpp"
#include "fxr/raster/raster.hpp"
#include "fxr/setup/setup.hpp"

namespace {

// Reads the input front to back; past the end every read is 0, so short inputs still run.
struct Bytes {
  const std::uint8_t* p;
  std::size_t n;
  std::uint8_t u8() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i)
      v |= std::uint32_t(u8()) << (8 * i);
    return v;
  }
};

float raw_float(std::uint32_t bits) {
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

// A coordinate in [-margin, extent + margin) on a 2^-10 pixel grid (finer than S = 8, so ties
// of the snap rounding occur), or the raw bits as a float.
float coord(bool raw, std::uint32_t bits, int extent) {
  if (raw) return raw_float(bits);
  constexpr int kMargin = 8, kGrid = 1024;
  const std::uint32_t span = std::uint32_t(extent + 2 * kMargin) * kGrid;
  return float(std::int64_t(bits % span) - std::int64_t(kMargin) * kGrid) / float(kGrid);
}

[[noreturn]] void fail(const char* what, int tri, int px, int py) {
  std::fprintf(stderr, "fuzz_raster: %s (triangle %d, pixel %d,%d)\n", what, tri, px, py);
  std::abort();
}

fxr::WindowTriangle rotated(const fxr::WindowTriangle& t, int r) {
  fxr::WindowTriangle o = t;
  for (int i = 0; i < 3; ++i)
    o.v[i] = t.v[(i + r) % 3];
  return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in{data, size};
  fxr::RasterCoreConfig cfg;
  fxr::PrecisionConfig& p = cfg.precision;
  p.subpixel_bits = in.u8() % 17;
  const std::uint8_t modes = in.u8();
  p.tie_rule = fxr::TieRule(modes % 5);
  p.depth_format = fxr::DepthFormat((modes / 5) % 3);
  cfg.cull = fxr::CullMode((modes / 15) % 3);
  cfg.front_ccw = (modes / 45) % 2;
  const std::uint8_t modes2 = in.u8();
  p.snap_rounding = fxp::Quant(modes2 % 7);
  p.depth_rounding = (modes2 / 7) % 2 ? fxp::Quant::Trn : fxp::Quant::RndConv;
  p.interpolation = (modes2 / 14) % 2 ? fxr::InterpMode::Affine : fxr::InterpMode::Perspective;
  cfg.depth_func = fxr::DepthFunc((modes2 / 28) % 8);
  const std::uint8_t bits = in.u8();
  p.max_viewport_bits = 6 + bits % 7;                        // 6..12: covers the 64x64 buffer
  p.guard_band_bits = p.max_viewport_bits + (bits / 7) % 9;  // up to v + 8
  p.depth_vertex_frac_bits = 16 + in.u8() % 17;              // 16..32
  static const std::vector<int> kTiles[] = {{64, 16, 4}, {16, 4, 2}, {8, 2}, {4}, {2}, {32, 8}};
  p.tile_levels = kTiles[in.u8() % 6];

  cfg.width = 1 + in.u8() % 64;
  cfg.height = 1 + in.u8() % 64;
  const int vx0 = in.u8() % cfg.width, vy0 = in.u8() % cfg.height;
  const int vx1 = vx0 + 1 + in.u8() % (cfg.width - vx0);
  const int vy1 = vy0 + 1 + in.u8() % (cfg.height - vy0);
  cfg.viewport = fxr::Rect{vx0, vy0, vx1, vy1};
  if (in.u8() & 1) {
    const int sx0 = in.u8() % cfg.width, sy0 = in.u8() % cfg.height;
    cfg.scissor = fxr::Rect{sx0, sy0, sx0 + in.u8() % 65, sy0 + in.u8() % 65};
  }
  cfg.clear_depth = double(in.u8()) / 255.0;

  std::vector<fxr::WindowTriangle> tris;
  const int count = 1 + in.u8() % 4;
  for (int t = 0; t < count; ++t) {
    fxr::WindowTriangle tri;
    tri.id = std::uint32_t(t);
    const std::uint32_t raw = in.u8() | std::uint32_t(in.u8()) << 8;  // bit per coordinate
    const std::uint8_t attr = in.u8();
    for (int i = 0; i < 3; ++i) {
      fxr::WindowVertex& v = tri.v[i];
      v.x = coord(raw >> (3 * i) & 1, in.u32(), cfg.width);
      v.y = coord(raw >> (3 * i + 1) & 1, in.u32(), cfg.height);
      const std::uint32_t zb = in.u32();
      v.z = raw >> (3 * i + 2) & 1 ? raw_float(zb)
                                   : float(std::int64_t(zb % 1536) - 256) / 1024.0f;  // [-.25,1.25)
      // 1/w in (0, 2], as clip produces for w >= 1/2.
      v.inv_w = float(1 + in.u8()) / 128.0f;
    }
    if (attr & 1) {  // RGBA attributes in [-0.5, 1.5) (or raw bits with bit 1)
      tri.num_attributes = 4;
      for (int i = 0; i < 3; ++i)
        for (int c = 0; c < 4; ++c) {
          const std::uint32_t ab = in.u32();
          tri.v[i].attr[c] = attr & 2 ? raw_float(ab) : float(ab % 2048) / 1024.0f - 0.5f;
        }
    }
    tri.flat_rgba = {in.u8(), in.u8(), in.u8(), 255};
    tris.push_back(tri);
  }

  // 1. Rotation invariance over the whole list.
  std::vector<fxr::Framebuffer> fbs;
  try {
    for (int r = 0; r < 3; ++r) {
      fxr::RasterCore core(cfg);
      for (const fxr::WindowTriangle& t : tris)
        core.draw(rotated(t, r));
      fbs.push_back(core.framebuffer());
    }
  } catch (const fxr::ConfigError&) {
    return 0;  // the configuration was refused (budget, viewport): an expected outcome
  }
  bool any_attr = false;
  for (const auto& t : tris)
    any_attr |= t.num_attributes > 0;
  for (int r = 1; r < 3; ++r) {
    if (fbs[r].coverage != fbs[0].coverage)
      fail("coverage changes under vertex rotation", -1, 0, 0);
    for (int py = 0; py < cfg.height; ++py)
      for (int px = 0; px < cfg.width; ++px)
        if (fbs[r].depth.at(px, py) != fbs[0].depth.at(px, py)) {
          std::fprintf(stderr, "rotation %d: depth %u vs %u\n", r, fbs[r].depth.at(px, py),
                       fbs[0].depth.at(px, py));
          fail("depth changes under vertex rotation", -1, px, py);
        }
    if (!any_attr && fbs[r].color != fbs[0].color)
      fail("flat colour changes under vertex rotation", -1, 0, 0);
  }

  // 2 and 3, per triangle.
  fxr::RasterCoreConfig alone = cfg;
  alone.depth_func = fxr::DepthFunc::Always;
  alone.depth_write = true;
  for (int t = 0; t < count; ++t) {
    fxr::RasterCore core(alone);
    core.draw(tris[t]);
    fxr::SetupStats ss;
    const auto st = fxr::setup_triangle(core.setup_config(), tris[t], ss);
    const fxr::Framebuffer& fb = core.framebuffer();
    for (int py = 0; py < fb.height; ++py)
      for (int px = 0; px < fb.width; ++px) {
        const bool in_box =
            st && px >= st->bbox.x0 && px < st->bbox.x1 && py >= st->bbox.y0 && py < st->bbox.y1;
        const bool cov = in_box && fxr::covers(*st, px, py, p.subpixel_bits);
        const std::uint32_t n = fb.coverage[fb.index(px, py)];
        if (n != (cov ? 1u : 0u)) fail("tile walk coverage differs from covers()", t, px, py);
        if (!cov) continue;
        std::uint32_t z = 0;
        try {
          z = fxr::depth_at(core.depth_config(), st->depth, px, py, p.subpixel_bits);
        } catch (const fxp::OverflowError&) {
          fail("depth_at overflowed at a covered pixel", t, px, py);
        }
        if (z != fb.depth.at(px, py)) fail("stored depth differs from depth_at", t, px, py);
      }
  }
  return 0;
}
