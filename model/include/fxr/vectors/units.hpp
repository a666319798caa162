// fxr/vectors/units.hpp — the units of the golden vector files (vectors/README.md has the field
// tables): setup, coverage, tile, depth, reciprocal. Each unit has a typed transaction (inputs
// and outputs), its field layout for a precision configuration, and the model computation of the
// outputs through the model's own block functions: setup_triangle (model/src/setup), covers
// (model/src/raster), depth_at / depth_test (model/src/depth) and fxr::Reciprocal
// (model/src/interp). A Unit also generates a seeded, deterministic set of vectors: directed hard
// cases first, then random transactions built through the model (random triangles ->
// setup_triangle -> edges and planes).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fxr/common/precision.hpp"
#include "fxr/interp/reciprocal.hpp"
#include "fxr/setup/setup.hpp"
#include "fxr/vectors/format.hpp"

namespace fxr::vectors {

// -- typed transactions ---------------------------------------------------------------------

struct SetupIn {
  std::array<std::int64_t, 3> x{}, y{};  // snapped vertices, internal units (even)
  CullMode cull = CullMode::None;
  bool front_ccw = true;
};
struct SetupOut {
  bool valid = false, zero_area = false, culled = false, outside = false;
  bool front_facing = false, swapped = false;
  std::int64_t area2 = 0;
  std::array<EdgeEq, 3> edge{};
  Rect bbox{};
};

struct CoverageIn {
  std::array<EdgeEq, 3> edge{};
  int qx = 0, qy = 0;  // the quad's first pixel (even)
};

enum class TileClass : std::uint8_t { Reject = 0, Partial = 1, Accept = 2 };
struct TileIn {
  std::array<EdgeEq, 3> edge{};
  int tx = 0, ty = 0;  // the tile's first pixel (a multiple of the size)
  int log2_size = 1;
};

struct DepthIn {
  DepthPlane plane;  // plane.frac is the file's depth_plane_frac
  int px = 0, py = 0;
  std::uint32_t stored = 0;
  DepthFunc func = DepthFunc::Less;
  bool write = true;
};
struct DepthOut {
  std::uint32_t z = 0;
  bool pass = false;
  std::uint32_t new_stored = 0;
};

// -- the model computations (each throws std::invalid_argument for an input outside the unit's
// domain, e.g. a pixel outside [0, 2^V) or a reciprocal input outside [2^M, 2^(M+1))) ----------

SetupOut setup_model(const PrecisionConfig& p, const Budgets& b, const SetupIn& in);
std::uint8_t coverage_model(const PrecisionConfig& p, const CoverageIn& in);
TileClass tile_model(const PrecisionConfig& p, const TileIn& in);
DepthOut depth_model(const PrecisionConfig& p, const Budgets& b, const DepthIn& in);
std::uint64_t reciprocal_model(const Reciprocal& unit, std::uint64_t m);
RecipConfig recip_config(const PrecisionConfig& p);
// Stored depth width N of a format (16, 24, 32).
int depth_stored_bits(DepthFormat f);

// -- units ----------------------------------------------------------------------------------

class Unit {
 public:
  virtual ~Unit() = default;
  const std::string& name() const { return layout_.unit(); }
  const Layout& layout() const { return layout_; }
  const PrecisionConfig& precision() const { return precision_; }
  const Budgets& budgets() const { return budgets_; }

  // The unit's fixed parameters (the sidecar's `parameters`).
  virtual nlohmann::ordered_json parameters() const = 0;
  // Recompute the output fields of `v` from its input fields through the model. Throws
  // std::invalid_argument for inputs outside the unit's domain.
  virtual void evaluate(Values& v) const = 0;
  // The directed hard cases (complete vectors, outputs filled), in a fixed order.
  virtual std::vector<Values> directed() const = 0;

  // `count` vectors: the first min(count, directed().size()) directed cases, then random ones
  // from `seed` (deterministic: same seed, precision and count give the same vectors).
  std::vector<Values> generate(std::uint64_t seed, std::size_t count,
                               std::size_t* num_directed = nullptr) const;

  // The sidecar members of a file this unit generates (parameters, precision, budgets,
  // generator with seed, counts and the canonical command, model_version).
  nlohmann::ordered_json sidecar(std::uint64_t seed, std::size_t count,
                                 std::size_t num_directed) const;

 protected:
  Unit(const PrecisionConfig& p, Layout layout);
  // One random vector (outputs filled) from the generator state.
  virtual Values random_one(std::uint64_t& state) const = 0;

  PrecisionConfig precision_;
  Budgets budgets_;
  Layout layout_;
};

// The unit names: setup, coverage, tile, depth, reciprocal.
const std::vector<std::string>& unit_names();
// Throws ConfigError ("--unit") for an unknown name, or for a precision the unit cannot carry.
std::unique_ptr<Unit> make_unit(const std::string& name, const PrecisionConfig& p);

// The typed views of one vector of a unit's layout.
SetupIn setup_in(const Layout& l, const Values& v);
CoverageIn coverage_in(const Layout& l, const Values& v);
TileIn tile_in(const Layout& l, const Values& v);
DepthIn depth_in(const Layout& l, const Values& v, int plane_frac);

// read_vector_file() plus the unit for the file's precision, with the file's layout checked
// against the unit's (a mismatch is a VectorFileError naming the first differing field).
struct LoadedFile {
  VectorFile file;
  std::unique_ptr<Unit> unit;
};
LoadedFile load_vector_file(const std::string& hex_path);

// Re-evaluate every vector of a loaded file through the model. Returns the index of the first
// vector whose outputs differ (and its recomputed values in *expect), or -1 when all agree.
long long check_vectors(const LoadedFile& f, Values* expect = nullptr);

}  // namespace fxr::vectors
