// Internal to fxr_vectors: the deterministic generator state, random window triangles, and the
// field-by-name helpers the units share.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fxr/setup/setup.hpp"
#include "fxr/vectors/units.hpp"

namespace fxr::vectors::detail {

// splitmix64: the same sequence on every platform and standard library (unlike std::
// distributions), so that a seed names the same vectors everywhere.
inline std::uint64_t next(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
// Uniform integer in [lo, hi] (multiply-shift; the bias of < 2^-32 is irrelevant here).
inline std::int64_t uniform(std::uint64_t& s, std::int64_t lo, std::int64_t hi) {
  const unsigned __int128 range = static_cast<unsigned __int128>(hi - lo) + 1;
  return lo + static_cast<std::int64_t>((static_cast<unsigned __int128>(next(s)) * range) >> 64);
}
inline bool chance(std::uint64_t& s, int percent) {
  return uniform(s, 0, 99) < percent;
}

// Values of a layout addressed by field name.
class Rec {
 public:
  Rec(const Layout& l, Values& v) : l_(l), v_(v) {
    if (v_.size() != l_.size()) v_.assign(l_.size(), 0);
  }
  void set(const std::string& name, Value x) { v_[l_.index(name)] = x; }
  Value get(const std::string& name) const { return v_[l_.index(name)]; }

 private:
  const Layout& l_;
  Values& v_;
};

void set_edges(Rec& r, const std::array<EdgeEq, 3>& e);
std::array<EdgeEq, 3> get_edges(const Rec& r);

// The setup configuration of the vector units: viewport and scissor [0, 2^V)^2, no attributes.
SetupConfig vector_setup_config(const PrecisionConfig& p, const Budgets& b,
                                CullMode cull = CullMode::None, bool front_ccw = true);

// A window vertex from a pixel coordinate given as k * 2^-e (exact where it fits a float).
float pixel_coord(std::int64_t k, int e);

// A random window triangle of one of several shapes (small, viewport-sized, guard band, sliver,
// on pixel centres), with random depths in [0, 1]. Coordinates lie inside the guard band.
WindowTriangle random_triangle(std::uint64_t& s, const PrecisionConfig& p);

// setup_triangle() on a random triangle until one survives (at most a few hundred tries).
SetupTriangle random_setup(std::uint64_t& s, const PrecisionConfig& p, const Budgets& b);

// A window triangle from three pixel-space vertices (x, y) and depths.
WindowTriangle make_triangle(float x0, float y0, float x1, float y1, float x2, float y2,
                             float z0 = 0.5f, float z1 = 0.5f, float z2 = 0.5f);

// The units (one file each).
std::unique_ptr<Unit> make_setup_unit(const PrecisionConfig& p);
std::unique_ptr<Unit> make_coverage_unit(const PrecisionConfig& p);
std::unique_ptr<Unit> make_tile_unit(const PrecisionConfig& p);
std::unique_ptr<Unit> make_depth_unit(const PrecisionConfig& p);
std::unique_ptr<Unit> make_reciprocal_unit(const PrecisionConfig& p);

// Edge fields a{i} b{i} c{i} bias{i} of three edges, appended to a field list.
void add_edge_fields(std::vector<Field>& f, const Budgets& b, Dir dir);

}  // namespace fxr::vectors::detail
