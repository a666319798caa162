// units.hpp — the four RTL reference units as lockstep adaptors (lockstep.hpp): transactions,
// the C++ block each one is checked against, port packing for each verilated configuration
// (fxr_rtl_params.hpp), and random transactions built through the model (random triangles ->
// setup_triangle -> edges and depth planes).
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "fxr/common/precision.hpp"
#include "fxr/depth/depth.hpp"
#include "fxr/interp/reciprocal.hpp"
#include "fxr/raster/raster.hpp"
#include "fxr/setup/setup.hpp"
#include "fxr/timing/unit_timing.hpp"
#include "fxr_rtl_params.hpp"
#include "ports.hpp"

namespace fxr::rtl {

// ---------------------------------------------------------------- coverage
struct CoverageIn {
  std::array<EdgeEq, 3> edge{};
  int qx = 0, qy = 0;  // the quad's first pixel
};
struct CoverageOut {
  std::uint8_t mask = 0;  // raster.hpp's order: (x,y), (x+1,y), (x,y+1), (x+1,y+1)
  bool operator==(const CoverageOut&) const = default;
};
std::string str(const CoverageIn&);
std::string str(const CoverageOut&);
// The C++ block: the tile walk's int64 quad datapath, fxr::quad_coverage (fxr/raster/raster.hpp).
inline CoverageOut coverage_model(const CoverageIn& in, int subpixel_bits) {
  return {std::uint8_t(quad_coverage(in.edge, in.qx, in.qy, subpixel_bits))};
}

// The three edges on the ports in_a, in_b, in_c (CW, CW, EW bits each, edge 0 in the low bits)
// and in_bias (bit i: edge i), as the coverage and tile units take them.
template <class Prm, class D>
void drive_edges(D& d, const std::array<EdgeEq, 3>& edge) {
  std::uint8_t bias = 0;
  for (int i = 0; i < 3; ++i) {
    put_bits(d.in_a, i * Prm::CW, Prm::CW, edge[i].a);
    put_bits(d.in_b, i * Prm::CW, Prm::CW, edge[i].b);
    put_bits(d.in_c, i * Prm::EW, Prm::EW, edge[i].c);
    bias |= std::uint8_t((edge[i].bias & 1) << i);
  }
  d.in_bias = bias;
}

template <class D, class Prm>
struct CoverageUnit {
  using Dut = D;
  using In = CoverageIn;
  using Out = CoverageOut;
  static void drive(D& d, const In& in) {
    drive_edges<Prm>(d, in.edge);
    d.in_qx = in.qx;
    d.in_qy = in.qy;
  }
  static Out read(const D& d) { return {std::uint8_t(d.out_mask)}; }
  Out model(const In& in) const { return coverage_model(in, Prm::S); }
  static std::string str(const In& v) { return rtl::str(v); }
  static std::string str(const Out& v) { return rtl::str(v); }
  static timing::UnitTiming timing() { return timing::coverage_quad_timing(); }
};

// ---------------------------------------------------------------- tile
struct TileIn {
  std::array<EdgeEq, 3> edge{};
  int tx = 0, ty = 0;  // the tile's first pixel (a multiple of its size)
  int log2_size = 1;   // the tile is 2^log2_size pixels square
};
struct TileOut {
  std::uint8_t cls = 0;  // TileTest's code: 0 reject, 1 partial, 2 accept (the vectors' `class`)
  bool operator==(const TileOut&) const = default;
};
std::string str(const TileIn&);
std::string str(const TileOut&);
// The C++ block: the tile walk's int64 tile test, fxr::tile_class (fxr/raster/raster.hpp; the
// test of Walker::tile() without the bounding box).
inline TileOut tile_model(const TileIn& in, int subpixel_bits) {
  return {std::uint8_t(tile_class(in.edge, in.tx, in.ty, 1 << in.log2_size, subpixel_bits))};
}

template <class D, class Prm>
struct TileUnit {
  using Dut = D;
  using In = TileIn;
  using Out = TileOut;
  static void drive(D& d, const In& in) {
    drive_edges<Prm>(d, in.edge);
    d.in_tx = in.tx;
    d.in_ty = in.ty;
    d.in_log2_size = in.log2_size;
  }
  static Out read(const D& d) { return {std::uint8_t(d.out_class)}; }
  Out model(const In& in) const { return tile_model(in, Prm::S); }
  static std::string str(const In& v) { return rtl::str(v); }
  static std::string str(const Out& v) { return rtl::str(v); }
  static timing::UnitTiming timing() { return timing::tile_class_timing(); }
};

// ---------------------------------------------------------------- depth
struct DepthIn {
  DepthPlane plane;
  int px = 0, py = 0;
  std::uint32_t stored = 0;
  DepthFunc func = DepthFunc::Less;
  bool write = true;
};
struct DepthOut {
  std::uint32_t z = 0;  // incoming depth, stored encoding
  bool pass = false;
  std::uint32_t value = 0;  // new stored value
  bool operator==(const DepthOut&) const = default;
};
std::string str(const DepthIn&);
std::string str(const DepthOut&);
// The C++ block: the depth unit's 64-bit datapath (depth_at64, exact, 128 bits where it must),
// depth_test and the write mask.
inline DepthOut depth_model(const DepthIn& in, const DepthConfig& cfg, int subpixel_bits) {
  DepthOut out;
  out.z = depth_at64(cfg, in.plane, in.px, in.py, subpixel_bits);
  out.pass = depth_test(in.func, out.z, in.stored);
  out.value = out.pass && in.write ? out.z : in.stored;
  return out;
}

template <class D, class Prm>
struct DepthUnit {
  using Dut = D;
  using In = DepthIn;
  using Out = DepthOut;
  static void drive(D& d, const In& in) {
    put_bits(d.in_z0, 0, Prm::ZW, in.plane.z0);
    put_bits(d.in_dzdx, 0, Prm::DW, in.plane.dzdx);
    put_bits(d.in_dzdy, 0, Prm::DW, in.plane.dzdy);
    put_bits(d.in_x_ref, 0, Prm::XW, in.plane.x_ref);
    put_bits(d.in_y_ref, 0, Prm::XW, in.plane.y_ref);
    put_bits(d.in_zmin, 0, Prm::ZW, in.plane.zmin);
    put_bits(d.in_zmax, 0, Prm::ZW, in.plane.zmax);
    d.in_px = in.px;
    d.in_py = in.py;
    d.in_stored = in.stored;
    d.in_func = std::uint8_t(in.func);
    d.in_write = in.write;
  }
  static Out read(const D& d) { return {d.out_z, bool(d.out_pass), d.out_value}; }
  static DepthFormat format() {
    return Prm::N == 16 ? DepthFormat::D16 : Prm::N == 32 ? DepthFormat::D32F : DepthFormat::D24;
  }
  static fxp::Quant rounding() { return Prm::RNE ? fxp::Quant::RndConv : fxp::Quant::Trn; }
  static PrecisionConfig precision() {
    PrecisionConfig p;
    p.subpixel_bits = Prm::S;
    p.depth_format = format();
    p.depth_rounding = rounding();
    return p;
  }
  Out model(const In& in) const { return depth_model(in, cfg_, Prm::S); }
  static std::string str(const In& v) { return rtl::str(v); }
  static std::string str(const Out& v) { return rtl::str(v); }
  static timing::UnitTiming timing() { return timing::depth_unit_timing(); }
  const DepthConfig cfg_ = make_depth_config(precision());  // built once per unit
};

// ---------------------------------------------------------------- reciprocal
struct RecipIn {
  std::uint64_t m = 0;
};
struct RecipOut {
  std::uint64_t r = 0;
  bool operator==(const RecipOut&) const = default;
};
std::string str(const RecipIn&);
std::string str(const RecipOut&);

template <class D, class Prm>
struct RecipUnit {
  using Dut = D;
  using In = RecipIn;
  using Out = RecipOut;
  static RecipConfig config() { return {Prm::M, Prm::T, Prm::K, Prm::R}; }
  Reciprocal block{config()};  // the C++ block
  static void drive(D& d, const In& in) {
    d.in_m = static_cast<std::remove_reference_t<decltype(d.in_m)>>(in.m);
  }
  static Out read(const D& d) { return {std::uint64_t(d.out_r)}; }
  Out model(const In& in) const { return {block(in.m)}; }
  static std::string str(const In& v) { return rtl::str(v); }
  static std::string str(const Out& v) { return rtl::str(v); }
  static timing::UnitTiming timing() { return timing::reciprocal_timing(Prm::K); }
};

// ---------------------------------------------------------------- random transactions
// Built through the model: random triangles (sizes from a pixel to the guard band, vertices on
// pixel centres for ties, slivers) go through setup_triangle with the viewport [0, 2^V)^2. Half
// the quads lie on an edge of a triangle, the others in and around its bounding box (clamped to
// the viewport); the viewport's first and last quads are included.
std::vector<CoverageIn> random_coverage(std::mt19937_64& rng, std::size_t n,
                                        const PrecisionConfig& p);
// Tile: the edges of such triangles with tiles of every size of p.tile_levels and 2x2 (aligned,
// inside the viewport), in and around the bounding box, on its edges and at its centroid (so that
// all three classes are common); the viewport's first and last tile of each size are included.
std::vector<TileIn> random_tile(std::mt19937_64& rng, std::size_t n, const PrecisionConfig& p);
// Depth: the planes of such triangles, pixels inside and outside them (clamp active), stored
// values below, equal to and above the incoming depth, every function, write on and off.
std::vector<DepthIn> random_depth(std::mt19937_64& rng, std::size_t n, const PrecisionConfig& p);
// Reciprocal: the directed inputs (1.0, the maximum, every table interval's ends) then uniform m.
std::vector<RecipIn> random_recip(std::mt19937_64& rng, std::size_t n, const RecipConfig& c);

// The precision configuration a verilated unit corresponds to (defaults plus its parameters).
PrecisionConfig coverage_precision(int subpixel_bits);
PrecisionConfig depth_precision(int subpixel_bits, int depth_bits, bool rne);

}  // namespace fxr::rtl
